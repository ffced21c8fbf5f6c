//! A branched spatial tree of revolute and prismatic joints, one joint declared before
//! its parent's (so its speed comes before its ancestors'), with a damper and a spring
//! among the loads, and a welded tool between the hand and a finger (its inertia moves
//! with the hand, the finger's parent speed is the wrist's): the analytical
//! derivatives' tree bookkeeping and the loads' own partials, held against finite
//! differences in `tests/declarations.rs`.
use crate::linkage;

linkage! {
    /// Branched spatial tree, joints declared out of order
    name: branched_tree,
    gravity: [0.0, 0.0, -g],
    parameters { g: 9.81, m0: 2.0, m1: 0.8, m2: 0.6, m3: 0.7, m4: 0.5, m5: 0.3, m6: 0.9, m7: 0.25, m8: 0.1, c: 0.3, k: 4.0 }
    segments {
        trunk { mass: m0, inertia: [0.05, 0.06, 0.04], com: [0.0, 0.0, 0.3], points { left: [0.0, 0.2, 0.5], right: [0.0, -0.2, 0.5], top: [0.0, 0.0, 0.6] } }
        left_upper { mass: m1, inertia: [0.01, 0.012, 0.004], com: [0.0, 0.1, 0.0], points { tip: [0.0, 0.25, 0.05] } }
        left_lower { mass: m2, inertia: [0.008, 0.009, 0.003], com: [0.1, 0.0, 0.0], points { tip: [0.2, 0.0, 0.0] } }
        hand { mass: m5, inertia: [0.001, 0.002, 0.0015], com: [0.05, 0.01, 0.0] }
        tool { mass: m7, inertia: [0.002, 0.001, 0.0015], com: [0.04, 0.0, 0.02] }
        finger { mass: m8, inertia: [0.0004, 0.0003, 0.0002], com: [0.03, 0.0, 0.0] }
        right_upper { mass: m3, inertia: [0.01, 0.011, 0.005], com: [0.0, -0.12, 0.0] }
        slider { mass: m4, inertia: [0.002, 0.002, 0.002], com: [0.0, 0.0, 0.0] }
        head { mass: m6, inertia: [0.02, 0.02, 0.015], com: [0.0, 0.0, 0.1] }
    }
    joints {
        elbow: revolute { parent: left_upper, child: left_lower, at: tip, axis: [1.0, 0.0, 0.0], coordinate: e }
        waist: revolute { parent: ground, child: trunk, axis: [0.0, 0.0, 1.0], coordinate: w }
        left_shoulder: revolute { parent: trunk, child: left_upper, at: left, axis: [0.0, 1.0, 0.0], coordinate: ls }
        wrist: revolute { parent: left_lower, child: hand, at: tip, axis: [0.0, 1.0, 1.0], coordinate: h }
        right_shoulder: revolute { parent: trunk, child: right_upper, at: right, axis: [1.0, 0.0, 1.0], coordinate: rs }
        rail: prismatic { parent: right_upper, child: slider, direction: [0.0, -1.0, 0.2], coordinate: s }
        neck: revolute { parent: trunk, child: head, at: top, axis: [1.0, 0.0, 0.0], coordinate: n }
        grip: weld { parent: hand, child: tool, at: [0.08, 0.0, 0.0], orientation: [0.3, -0.2, 0.1] }
        knuckle: revolute { parent: tool, child: finger, at: [0.06, 0.0, 0.03], axis: [0.0, 0.0, 1.0], coordinate: f }
    }
    inputs { T [N m] }
    loads {
        drive: joint_torque(waist, T),
        damper: joint_torque(elbow, -c * e_dot),
        spring: joint_force(rail, -k * s),
    }
}
