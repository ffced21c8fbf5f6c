// `axis` in a planar model, whose joints turn about the plane's normal
linkage_macro::linkage! {
    name: planar_axis,
    gravity: [0.0, -9.81],
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { hinge: revolute { parent: ground, child: rod, axis: [1.0, 0.0], coordinate: q } }
}

fn main() {}
