//! The spatial leg of `muscle_path_spatial.rs` with wrapping surfaces on the thigh: a
//! cylinder on the knee's axis, a tilted one the path must pass on its front (`side`),
//! both of finite length, a sphere, and a turned ellipsoid (whole and kept to one half
//! by OpenSim's hybrid method, whole by its midpoint method, halved by its axial one); the points lie off the cylinders' cross sections, so the wrapped pieces are
//! helices.  `tests/wrapping.rs` holds the moment
//! arms against finite differences and OpenSim.
use crate::linkage;

linkage! {
    /// Spatial leg with wrapping muscles
    name: muscle_wrap_spatial,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m_p: 8.0, m_t: 7.0, m_s: 3.5, l_t: 0.42,
        f_max: 3000.0, l_opt: 0.09, width: 0.6, slack_v: 0.22, slack_h: 0.41, strain: 0.04,
    }
    segments {
        pelvis { mass: m_p, inertia: [0.1, 0.08, 0.06], com: [0.0, 0.0, 0.05], points { hip: [0.0, 0.1, -0.05], ham_origin: [-0.06, 0.08, -0.02] } }
        thigh {
            mass: m_t, inertia: [0.12, 0.12, 0.03], com: [0.0, 0.0, -0.18],
            points { knee: [0.0, 0.01, -l_t], vas_origin: [0.03, 0.01, -0.15] }
            surfaces {
                condyles: cylinder { center: [0.0, 0.01, -l_t], radius: 0.035, axis: [0.1, -1.0, 0.0], length: 0.2 },
                front: cylinder { center: [0.02, 0.0, -0.40], radius: 0.02, axis: [0.0, 1.0, 0.3], side: [1.0, 0.0, 0.0], length: 0.2 },
                ball: sphere { center: [0.01, 0.0, -0.39], radius: 0.03 },
                hood: ellipsoid { center: [0.01, 0.0, -0.38], radii: [0.045, 0.03, 0.025], orientation: [0.2, -0.3, 0.5] },
                half: ellipsoid { center: [0.01, 0.0, -0.38], radii: [0.045, 0.03, 0.025], orientation: [0.2, -0.3, 0.5], side: [-0.83838664, -0.41834537, -0.34942093] },
                hood_mid: ellipsoid { center: [0.01, 0.0, -0.38], radii: [0.045, 0.03, 0.025], orientation: [0.2, -0.3, 0.5], method: midpoint },
                half_axial: ellipsoid { center: [0.01, 0.0, -0.38], radii: [0.045, 0.03, 0.025], orientation: [0.2, -0.3, 0.5], side: [-0.83838664, -0.41834537, -0.34942093], method: axial },
            }
        }
        shank { mass: m_s, inertia: [0.05, 0.05, 0.01], com: [0.0, 0.0, -0.17], points { tuberosity: [0.045, 0.005, -0.07], ham_insertion: [-0.03, 0.02, -0.06] } }
    }
    joints {
        base: revolute { parent: ground, child: pelvis, axis: [0.0, 0.0, 1.0], coordinate: q_p }
        hip: revolute { parent: pelvis, child: thigh, at: hip, axis: [0.0, 1.0, 0.2], coordinate: q_h }
        knee: revolute { parent: thigh, child: shank, at: knee, axis: [0.1, -1.0, 0.0], coordinate: q_k }
    }
    muscles {
        pulley: hill { path: [thigh.vas_origin, thigh.condyles, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        sided: hill { path: [thigh.vas_origin, thigh.front, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        ball: hill { path: [thigh.vas_origin, thigh.ball, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        capsule: hill { path: [thigh.vas_origin, thigh.hood, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        capsule_half: hill { path: [thigh.vas_origin, thigh.half, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        capsule_mid: hill { path: [thigh.vas_origin, thigh.hood_mid, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        capsule_axial: hill { path: [thigh.vas_origin, thigh.half_axial, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        hamstrings: hill { path: [pelvis.ham_origin, thigh.condyles, shank.ham_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_h, see_strain: strain, eccentric: hyperbola }
    }
    initial { q_h: 0.3, q_k: 0.6 }
    simulate { solver: rk4, step: 0.0002, t_end: 0.2 }
}
