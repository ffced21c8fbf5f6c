// a muscle length is a function of the coordinates, not of their speeds
linkage_macro::linkage! {
    name: muscle_length_uses_speed,
    parameters { m: 10.0 [kg], I: 0.2 [kg m^2] }
    segments { shank { mass: m, inertia: I } }
    joints { knee: revolute { parent: ground, child: shank, coordinate: phi } }
    muscles {
        vastus: hill {
            length: 0.31 - 0.033 * phi_dot,
            f_max: 7400.0, l_ce_opt: 0.093, width: 0.63, l_slack: 0.223, see_strain: 0.04,
        }
    }
}

fn main() {}
