// a centre of mass that moves with a coordinate (only named points may)
linkage_macro::linkage! {
    name: com_uses_coordinate,
    parameters { m1: 1.0 [kg], m2: 1.0 [kg], I: 0.01 [kg m^2], length: 0.3 [m] }
    segments {
        upper_arm { mass: m1, inertia: I, com: [length / 2.0 * phi2, 0.0], points { elbow: [length, 0.0] } }
        forearm { mass: m2, inertia: I, com: [length / 2.0, 0.0] }
    }
    joints {
        shoulder: revolute { parent: ground, child: upper_arm, coordinate: phi1 }
        elbow: revolute { parent: upper_arm, child: forearm, at: elbow, coordinate: phi2 }
    }
    inputs { M_shoulder [N m], M_elbow [N m] }
    loads { shoulder_torque: joint_torque(shoulder, M_shoulder), elbow_torque: joint_torque(elbow, M_elbow) }
    simulate { solver: rk4, step: 0.001, t_end: 1.0 }
}

fn main() {}
