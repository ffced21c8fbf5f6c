// a ball joint in a planar model
linkage_macro::linkage! {
    name: ball_in_planar_model,
    gravity: [0.0, -9.81],
    segments { rod { mass: 1.0, inertia: 0.01, com: [0.0, -0.5] } }
    joints { pivot: ball { parent: ground, child: rod, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] } }
}

fn main() {}
