// a parameter is used, but the model declares none
linkage_macro::linkage! {
    name: missing_parameter,
    segments { rod { mass: m, inertia: 0.01, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
    gravity: [0.0, -9.81],
}

fn main() {}
