// a valid range's bounds are constants (the range a regression was fitted over)
linkage_macro::linkage! {
    name: muscle_valid_parameter_bound,
    gravity: [0.0, -9.81],
    parameters { k: 1.0 }
    segments {
        shank { mass: 3.5, inertia: 0.05, com: [0.0, -0.2], points { ankle: [0.0, -0.43] } }
        foot { mass: 1.0, inertia: 0.004, com: [0.05, -0.03] }
    }
    joints {
        knee: revolute { parent: ground, child: shank, coordinate: knee }
        ankle: revolute { parent: shank, child: foot, at: ankle, coordinate: ankle }
    }
    muscles {
        defaults: hill { l_ce_opt: 0.055, width: 0.56, see_strain: 0.04 }
        gastrocnemius: hill { length: 0.45 + 0.03 * knee - 0.04 * ankle, valid: [range(knee, -2.0 * k, 0.1)], f_max: 1500.0, l_slack: 0.39 }
    }
}

fn main() {}
