// a muscle length that reads a point's velocity
linkage_macro::linkage! {
    name: muscle_length_uses_point_velocity,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { origin: [0.03, -0.1] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q }
    }
    muscles {
        vasti: hill { length: 0.3 + 0.01 * thigh.origin.vx, f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
