// a muscle without its tendon's slack length
linkage_macro::linkage! {
    name: muscle_missing_field,
    muscles {
        vastus: hill { length: 0.31, f_max: 7400.0, l_ce_opt: 0.093, width: 0.63, see_strain: 0.04 }
    }
}

fn main() {}
