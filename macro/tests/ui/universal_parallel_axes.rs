// a universal joint whose two axes are parallel (one degree of freedom, not two)
linkage_macro::linkage! {
    name: universal_parallel_axes,
    gravity: [0.0, 0.0, -9.81],
    segments { rod { mass: 1.0, inertia: [0.01, 0.01, 0.001], com: [0.0, 0.0, -0.5] } }
    joints { cross: universal { parent: ground, child: rod, axes: [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]], coordinates: [a, b] } }
}

fn main() {}
