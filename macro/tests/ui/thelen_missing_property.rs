// a thelen muscle without its tendon slack length
linkage_macro::linkage! {
    name: thelen_missing_property,
    gravity: [0.0, -9.81, 0.0],
    segments {
        thigh { mass: 7.0, inertia: [0.1, 0.02, 0.1], com: [0.0, -0.2, 0.0], points { a: [0.03, -0.1, 0.0] } }
        shank { mass: 3.0, inertia: [0.05, 0.01, 0.05], com: [0.0, -0.2, 0.0], points { b: [0.04, -0.07, 0.0] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, axis: [0.0, 0.0, 1.0], coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4, 0.0], axis: [0.0, 0.0, 1.0], coordinate: q2 }
    }
    muscles {
        vasti: thelen { path: [thigh.a, shank.b], max_isometric_force: 4530.0, optimal_fiber_length: 0.126 }
    }
}

fn main() {}
