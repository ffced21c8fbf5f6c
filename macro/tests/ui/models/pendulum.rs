// a model file under `models/` whose declared name is not its file stem
linkage_macro::linkage! {
    name: pendulum_two,
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
}

fn main() {}
