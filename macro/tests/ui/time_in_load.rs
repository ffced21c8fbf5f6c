// time may drive muscle lengths and excitations, not loads
linkage_macro::linkage! {
    name: time_in_load,
    parameters { m: 1.0 [kg], I: 0.1 [kg m^2] }
    segments { link { mass: m, inertia: I, com: [0.5, 0.0] } }
    joints { pin: revolute { parent: ground, child: link, coordinate: q } }
    loads { drive: joint_torque(pin, sin(t)) }
}

fn main() {}
