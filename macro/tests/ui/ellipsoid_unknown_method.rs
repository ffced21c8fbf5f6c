// an ellipsoid wrap method OpenSim does not have
linkage_macro::linkage! {
    name: ellipsoid_unknown_method,
    gravity: [0.0, 0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: [0.1, 0.1, 0.02], com: [0.0, 0.0, -0.2], points { origin: [0.03, 0.0, -0.1] } surfaces { condyles: ellipsoid { center: [0.0, 0.0, -0.4], radii: [0.03, 0.02, 0.02], method: fan } } }
        shank { mass: 3.0, inertia: [0.05, 0.05, 0.01], com: [0.0, 0.0, -0.2], points { insertion: [0.04, 0.0, -0.07] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, axis: [0.0, 1.0, 0.0], coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, 0.0, -0.4], axis: [0.0, 1.0, 0.0], coordinate: q2 }
    }
    muscles {
        vasti: hill { path: [thigh.origin, thigh.condyles, shank.insertion], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
