// a misspelt muscle property
linkage_macro::linkage! {
    name: muscle_unknown_field,
    parameters { m: 10.0 [kg], I: 0.2 [kg m^2], R_f: 0.033 [m] }
    segments { shank { mass: m, inertia: I } }
    joints { knee: revolute { parent: ground, child: shank, coordinate: phi } }
    muscles {
        vastus: hill {
            length: 0.31 - phi * R_f,
            f_max: 7400.0, l_ce_opt: 0.093, widht: 0.63, l_slack: 0.223, see_strain: 0.04,
        }
    }
}

fn main() {}
