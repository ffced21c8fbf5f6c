// a fixed step longer than the whole run
linkage_macro::linkage! {
    name: step_longer_than_run,
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: theta } }
    simulate { solver: rk4, step: 10.0, t_end: 1.0 }
}

fn main() {}
