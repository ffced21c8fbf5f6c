// a model name that is a Rust keyword cannot name the model's module
linkage_macro::linkage! {
    name: type,
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
}

fn main() {}
