// an inertia tensor with a negative principal moment (products too large)
linkage_macro::linkage! {
    name: spatial_not_positive,
    gravity: [0.0, 0.0, -9.81],
    segments { rod { mass: 1.0, inertia: [0.02, 0.02, 0.02, 0.03, 0.0, 0.0], com: [0.0, 0.0, -0.5] } }
    joints { hinge: revolute { parent: ground, child: rod, axis: [1.0, 0.0, 0.0], coordinate: q } }
}

fn main() {}
