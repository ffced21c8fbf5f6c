// two defaults blocks for one kind
linkage_macro::linkage! {
    name: muscle_defaults_twice,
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
        defaults: hill { a_rel: 0.3 }
        gastrocnemius: hill { length: 0.45 + 0.03 * knee - 0.04 * ankle, f_max: 1500.0, l_slack: 0.39 }
        soleus: hill { length: 0.30 - 0.04 * ankle, f_max: 3000.0, l_slack: 0.245 }
    }
}

fn main() {}
