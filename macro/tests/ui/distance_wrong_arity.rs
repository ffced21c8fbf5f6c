// `distance` of one point
linkage_macro::linkage! {
    name: distance_wrong_arity,
    gravity: [0.0, -9.81],
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0], points { tip: [1.0, 0.0] } } }
    joints { pivot: revolute { parent: ground, child: rod, coordinate: q } }
    stop { far: distance(rod.tip) - 1.0 }
}

fn main() {}
