// a ball joint's torque given as one number instead of its three components
linkage_macro::linkage! {
    name: ball_scalar_torque,
    gravity: [0.0, 0.0, -9.81],
    segments { top { mass: 1.0, inertia: [0.004, 0.004, 0.006], com: [0.0, 0.0, 0.1] } }
    joints { pivot: ball { parent: ground, child: top, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] } }
    inputs { T [N m] }
    loads { drive: joint_torque(pivot, T) }
}

fn main() {}
