// a joint load on a custom joint driven only by another joint coordinate
linkage_macro::linkage! {
    name: custom_load_without_coordinates,
    gravity: [0.0, -9.81, 0.0],
    segments {
        thigh { mass: 7.0, inertia: [0.1, 0.02, 0.1], com: [0.0, -0.2, 0.0], points { a: [0.03, -0.1, 0.0] } }
        shank { mass: 3.0, inertia: [0.05, 0.01, 0.05], com: [0.0, -0.2, 0.0], points { b: [0.04, -0.07, 0.0] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, axis: [0.0, 0.0, 1.0], coordinate: q1 }
        knee: custom { parent: thigh, child: shank, at: [0.0, -0.4, 0.0], coordinates: [], rotations: [axis_angle([0.0, 0.0, 1.0], 0.5 * q1)] }
    }
    loads {
        t: joint_torque(knee, [1.0]),
    }
}

fn main() {}
