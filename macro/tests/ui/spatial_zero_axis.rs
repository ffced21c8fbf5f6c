// a revolute joint of a spatial model about a zero axis
linkage_macro::linkage! {
    name: spatial_zero_axis,
    gravity: [0.0, 0.0, -9.81],
    segments { rod { mass: 1.0, inertia: [0.01, 0.01, 0.001], com: [0.0, 0.0, -0.5] } }
    joints { hinge: revolute { parent: ground, child: rod, axis: [0.0, 0.0, 0.0], coordinate: q } }
}

fn main() {}
