// a parameter named like the generated code's own locals (`__p` holds the parameters)
linkage_macro::linkage! {
    name: generated_name,
    parameters { __p: 1.0 [kg], I: 0.01 }
    segments { rod { mass: __p, inertia: I, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
}

fn main() {}
