// a ball joint's initial quaternion that is not of unit length
linkage_macro::linkage! {
    name: ball_non_unit_initial,
    gravity: [0.0, 0.0, -9.81],
    segments { top { mass: 1.0, inertia: [0.004, 0.004, 0.006], com: [0.0, 0.0, 0.1] } }
    joints { pivot: ball { parent: ground, child: top, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] } }
    initial { qw: 0.99, qx: 0.1 }
}

fn main() {}
