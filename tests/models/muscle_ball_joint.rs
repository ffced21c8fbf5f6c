//! A hip on a ball joint (quaternion coordinates) and a revolute knee, with a one-joint
//! and a biarticular muscle: the moment arms are about the speeds (the thigh's angular
//! velocity components and the knee rate), `-dL'/du`; `tests/muscle_paths.rs` holds them
//! against the geometry and runs the leg.
use crate::linkage;

linkage! {
    /// Leg on a ball-joint hip with path muscles
    name: muscle_ball_joint,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m_p: 8.0, m_t: 7.0, m_s: 3.5, l_t: 0.42,
        f_max: 2000.0, l_opt: 0.09, width: 0.6, strain: 0.04,
    }
    segments {
        pelvis { mass: m_p, inertia: [0.1, 0.08, 0.06], com: [0.0, 0.0, 0.05], points { hip: [0.0, 0.1, -0.05], glute_origin: [-0.08, 0.12, 0.04], ham_origin: [-0.06, 0.08, -0.02] } }
        thigh { mass: m_t, inertia: [0.12, 0.12, 0.03], com: [0.0, 0.0, -0.18], points { knee: [0.0, 0.01, -l_t], glute_insertion: [-0.02, 0.03, -0.08] } }
        shank { mass: m_s, inertia: [0.05, 0.05, 0.01], com: [0.0, 0.0, -0.17], points { ham_insertion: [-0.03, 0.02, -0.06] } }
    }
    joints {
        base: weld { parent: ground, child: pelvis, at: [0.0, 0.0, 1.0] }
        hip: ball { parent: pelvis, child: thigh, at: hip, coordinates: [qw, qx, qy, qz], speeds: [wx, wy, wz] }
        knee: revolute { parent: thigh, child: shank, at: knee, axis: [0.0, 1.0, 0.0], coordinate: q_k }
    }
    muscles {
        glute: hill { path: [pelvis.glute_origin, thigh.glute_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: 0.05, see_strain: strain, eccentric: hyperbola }
        hamstrings: hill { path: [pelvis.ham_origin, shank.ham_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: 0.41, see_strain: strain, eccentric: hyperbola }
    }
    initial { qw: 0.9, qx: 0.3, qy: 0.2, qz: 0.2449489742783178, q_k: 0.5 }
    simulate { solver: rk4, step: 0.0002, t_end: 0.2 }
}
