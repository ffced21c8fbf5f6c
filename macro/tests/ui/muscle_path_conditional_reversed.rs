// a conditional via point whose range is reversed (never on the path)
linkage_macro::linkage! {
    name: muscle_path_conditional_reversed,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { origin: [0.03, -0.1], via: [0.05, -0.38] } }
        shank { mass: 3.0, inertia: 0.05, com: [0.0, -0.2], points { insertion: [0.04, -0.07] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4], coordinate: q2 }
    }
    muscles {
        vasti: hill { path: [thigh.origin, conditional(thigh.via, q2, 1.0, -1.0), shank.insertion], f_max: 3000.0, l_ce_opt: 0.09, width: 0.6, l_slack: 0.2, see_strain: 0.04 }
    }
}

fn main() {}
