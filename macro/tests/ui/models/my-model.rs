// a model file whose stem is not a Rust identifier
linkage_macro::linkage! {
    name: my_model,
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
}

fn main() {}
