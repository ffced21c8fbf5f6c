// a muscle given both a length and a path
linkage_macro::linkage! {
    name: muscle_length_and_path,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { origin: [0.03, -0.1], via: [0.05, -0.38] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q }
    }
    muscles {
        vasti: hill { length: 0.3, path: [thigh.origin, thigh.via], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
