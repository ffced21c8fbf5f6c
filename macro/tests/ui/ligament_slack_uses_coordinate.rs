// a ligament whose slack length uses a coordinate (slack and stiffness are parameters)
linkage_macro::linkage! {
    name: ligament_slack_uses_coordinate,
    gravity: [0.0, -9.81],
    segments {
        thigh { mass: 7.0, inertia: 0.1, com: [0.0, -0.2], points { a: [0.03, -0.1] } }
        shank { mass: 3.0, inertia: 0.05, com: [0.0, -0.2], points { b: [0.04, -0.07] } }
    }
    joints {
        hip: revolute { parent: ground, child: thigh, coordinate: q1 }
        knee: revolute { parent: thigh, child: shank, at: [0.0, -0.4], coordinate: q2 }
    }
    loads {
        acl: ligament([thigh.a, shank.b], 0.3 + q2, 2000.0),
    }
}

fn main() {}
