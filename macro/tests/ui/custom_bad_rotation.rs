// a custom joint rotation written as a bare vector instead of axis_angle(AXIS, ANGLE)
linkage_macro::linkage! {
    name: custom_bad_rotation,
    gravity: [0.0, -9.81, 0.0],
    segments {
        thigh { mass: 7.0, inertia: [0.1, 0.02, 0.1], com: [0.0, -0.2, 0.0], points { a: [0.03, -0.1, 0.0] } }
        shank { mass: 3.0, inertia: [0.05, 0.01, 0.05], com: [0.0, -0.2, 0.0], points { b: [0.04, -0.07, 0.0] } }
    }
    joints {
        hip: custom { parent: ground, child: thigh, coordinates: [q1], rotations: [[0.0, 0.0, 1.0]], translation: [0.0, q1, 0.0] }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4, 0.0], coordinate: q2 }
    }
}

fn main() {}
