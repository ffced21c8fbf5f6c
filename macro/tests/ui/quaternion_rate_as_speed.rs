// a quaternion coordinate's rate used as if it were a speed
linkage_macro::linkage! {
    name: quaternion_rate_as_speed,
    gravity: [0.0, 0.0, -9.81],
    segments { top { mass: 1.0, inertia: [0.004, 0.004, 0.006], com: [0.0, 0.0, 0.1] } }
    joints { pivot: ball { parent: ground, child: top, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] } }
    loads { damping: torque(top, [-0.1 * qx_dot, 0.0, 0.0]) }
}

fn main() {}
