// a universal joint in a planar model
linkage_macro::linkage! {
    name: universal_in_planar,
    gravity: [0.0, -9.81],
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.5, 0.0] } }
    joints { cross: universal { parent: ground, child: rod, coordinates: [a, b] } }
}

fn main() {}
