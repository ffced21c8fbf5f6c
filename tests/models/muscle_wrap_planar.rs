//! The planar leg of `muscle_path_planar.rs` with wrapping surfaces on the thigh: a
//! cylinder centred on the knee's axis (the femoral condyles), one offset from it, one
//! the path must pass on its front (`side`), and a sphere; a biarticular muscle wraps the
//! condyles from behind.  `tests/wrapping.rs` holds their moment arms against finite
//! differences, the radius (the cylinder on the axis) and OpenSim
//! (`scripts/fixtures/muscle_paths_opensim.py`).
use crate::linkage;

linkage! {
    /// Planar leg with wrapping muscles
    name: muscle_wrap_planar,
    gravity: [0.0, -g],
    parameters {
        g: 9.81, m_p: 8.0, m_t: 7.0, m_s: 3.5, l_t: 0.42, r_c: 0.035,
        f_max: 3000.0, l_opt: 0.09, width: 0.6, l_slack: 0.2, strain: 0.04,
    }
    segments {
        pelvis { mass: m_p, inertia: 0.1, com: [0.0, 0.05], points { hip: [0.0, -0.05], ham_origin: [-0.06, -0.02] } }
        thigh {
            mass: m_t, inertia: 0.12, com: [0.0, -0.18],
            points { knee: [0.0, -l_t], vas_origin: [0.03, -0.15] }
            surfaces {
                condyles: cylinder { center: [0.0, -l_t], radius: r_c },
                patella: cylinder { center: [0.025, -0.40], radius: 0.02 },
                front: cylinder { center: [0.02, -0.41], radius: 0.025, side: [1.0, 0.0] },
                ball: sphere { center: [0.01, -0.39], radius: 0.03 },
            }
        }
        shank { mass: m_s, inertia: 0.05, com: [0.0, -0.17], points { tuberosity: [0.045, -0.07], ham_insertion: [-0.03, -0.06] } }
    }
    joints {
        base: revolute { parent: ground, child: pelvis, coordinate: q_p }
        hip: revolute { parent: pelvis, child: thigh, at: hip, coordinate: q_h }
        knee: revolute { parent: thigh, child: shank, at: knee, coordinate: q_k }
    }
    muscles {
        pulley: hill { path: [thigh.vas_origin, thigh.condyles, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        offset: hill { path: [thigh.vas_origin, thigh.patella, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        sided: hill { path: [thigh.vas_origin, thigh.front, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        ball: hill { path: [thigh.vas_origin, thigh.ball, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        // biarticular: from the pelvis behind the condyles to the shank
        hamstrings: hill { path: [pelvis.ham_origin, thigh.condyles, shank.ham_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: 0.25, see_strain: strain }
    }
    initial { q_h: 0.3, q_k: -0.6 }
    simulate { solver: rk4, step: 0.0002, t_end: 0.2 }
}
