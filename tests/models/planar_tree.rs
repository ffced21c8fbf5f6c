//! A branched planar tree of relative revolute joints and a prismatic joint with a
//! fixed angle, one joint declared before its parent's, with a damper: its Jacobian
//! comes from the analytical derivatives on the model lifted to three dimensions
//! (`codegen/src/embed.rs`), held against finite differences in `tests/declarations.rs`.
use crate::linkage;

linkage! {
    /// Branched planar tree with a slider
    name: planar_tree,
    gravity: [0.0, -g],
    parameters { g: 9.81, m1: 1.0, m2: 0.7, m3: 0.5, m4: 0.4, m5: 0.3, m6: 0.6, m7: 0.2, c: 0.2 }
    segments {
        base { mass: m1, inertia: 0.05, com: [0.1, 0.0], points { a: [0.3, 0.1], b: [0.3, -0.1], t: [-0.2, 0.0] } }
        arm_a { mass: m2, inertia: 0.02, com: [0.2, 0.0], points { end: [0.4, 0.0] } }
        sleeve { mass: m4, inertia: 0.003, com: [0.05, 0.02] }
        arm_b { mass: m3, inertia: 0.01, com: [0.15, 0.05], points { end: [0.3, 0.0] } }
        hand_b { mass: m5, inertia: 0.004, com: [0.1, -0.02] }
        tail { mass: m6, inertia: 0.03, com: [-0.2, 0.0], points { end: [-0.4, 0.0] } }
        tip { mass: m7, inertia: 0.001, com: [-0.05, 0.0] }
    }
    joints {
        slide: prismatic { parent: arm_a, child: sleeve, at: end, direction: [1.0, 1.0], angle: 0.3, coordinate: s }
        hip: revolute { parent: ground, child: base, coordinate: q0 }
        ja: revolute { parent: base, child: arm_a, at: a, coordinate: qa }
        jb: revolute { parent: base, child: arm_b, at: b, coordinate: qb }
        jb2: revolute { parent: arm_b, child: hand_b, at: end, coordinate: qh }
        jt: revolute { parent: base, child: tail, at: t, coordinate: qt }
        jt2: revolute { parent: tail, child: tip, at: end, coordinate: qe }
    }
    inputs { T [N m] }
    loads {
        drive: joint_torque(hip, T),
        damp: joint_torque(ja, -c * qa_dot),
    }
}
