// Lagrange's equations asked of a model with a quaternion
linkage_macro::linkage! {
    name: ball_lagrange,
    method: lagrange,
    gravity: [0.0, 0.0, -9.81],
    segments { top { mass: 1.0, inertia: [0.004, 0.004, 0.006], com: [0.0, 0.0, 0.1] } }
    joints { pivot: ball { parent: ground, child: top, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] } }
}

fn main() {}
