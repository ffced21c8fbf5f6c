// a spline with more values than abscissae
linkage_macro::linkage! {
    name: spline_lengths_differ,
    gravity: [0.0, -9.81],
    segments {
        rod { mass: 1.0, inertia: 0.01, com: [0.2, 0.0] }
    }
    joints {
        pin: revolute { parent: ground, child: rod, coordinate: q }
    }
    loads {
        spring: joint_torque(pin, spline(q, [-1.0, 1.0], [0.0, 1.0, 2.0])),
    }
}

fn main() {}
