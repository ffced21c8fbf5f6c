// a ball joint that does not name its speeds
linkage_macro::linkage! {
    name: ball_without_speeds,
    gravity: [0.0, 0.0, -9.81],
    segments { top { mass: 1.0, inertia: [0.004, 0.004, 0.006], com: [0.0, 0.0, 0.1] } }
    joints { pivot: ball { parent: ground, child: top, coordinates: [qw, qx, qy, qz] } }
}

fn main() {}
