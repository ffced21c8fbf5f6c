// a planar joint in a spatial model
linkage_macro::linkage! {
    name: spatial_planar_joint,
    gravity: [0.0, 0.0, -9.81],
    segments { rod { mass: 1.0, inertia: [0.01, 0.01, 0.001] } }
    joints { slide: planar { parent: ground, child: rod, coordinates: [x, y, theta] } }
}

fn main() {}
