// a joint limit on a ball joint (three speeds, no one coordinate to limit)
linkage_macro::linkage! {
    name: joint_limit_ball,
    gravity: [0.0, 0.0, -9.81],
    segments {
        a { mass: 1.0, inertia: [0.1, 0.1, 0.1], com: [0.3, 0.0, 0.0] }
    }
    joints {
        shoulder: ball { parent: ground, child: a, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] }
    }
    loads {
        limit: joint_limit(shoulder, 30.0, 2.0, -20.0, 3.0, 0.05, 5.0),
    }
}

fn main() {}
