//! A planar leg (pelvis on a revolute joint at the ground, thigh, shank) with muscles
//! along paths of points: a one-joint muscle straight from the thigh to the shank, one
//! over a via point on the thigh (and the same over it only while the knee is flexed: a
//! conditional via point), and a biarticular one from the pelvis to the shank;
//! `tests/muscle_paths.rs` holds their moment arms against the geometry.
use crate::linkage;

linkage! {
    /// Planar leg with path muscles
    name: muscle_path_planar,
    gravity: [0.0, -g],
    parameters {
        g: 9.81, m_p: 8.0, m_t: 7.0, m_s: 3.5, l_t: 0.42, l_s: 0.40,
        f_max: 3000.0, l_opt: 0.09, width: 0.6, l_slack: 0.2, strain: 0.04,
    }
    segments {
        pelvis { mass: m_p, inertia: 0.1, com: [0.0, 0.05], points { hip: [0.0, -0.05], ham_origin: [-0.06, -0.02] } }
        thigh { mass: m_t, inertia: 0.12, com: [0.0, -0.18], points { knee: [0.0, -l_t], vas_origin: [0.03, -0.15], vas_via: [0.05, -0.38], front: [0.02, -0.3] } }
        shank { mass: m_s, inertia: 0.05, com: [0.0, -0.17], points { tuberosity: [0.045, -0.07], ham_insertion: [-0.03, -0.06] } }
    }
    joints {
        base: revolute { parent: ground, child: pelvis, coordinate: q_p }
        hip: revolute { parent: pelvis, child: thigh, at: hip, coordinate: q_h }
        knee: revolute { parent: thigh, child: shank, at: knee, coordinate: q_k }
    }
    muscles {
        straight: hill { path: [thigh.front, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        vasti: hill { path: [thigh.vas_origin, thigh.vas_via, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain, activation: he(0.02, 0.06), excitation: 0.5 }
        hamstrings: hill { path: [pelvis.ham_origin, shank.ham_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: 0.25, see_strain: strain }
        // the straight muscle again, as an expression of a distance and a point's height
        straight_expr: hill { length: distance(thigh.front, shank.tuberosity) + 0.0 * shank.tuberosity.y, f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
        // over the via point only while the knee is flexed beyond -0.2 rad
        vasti_flexed: hill { path: [thigh.vas_origin, conditional(thigh.vas_via, q_k, -1.5, -0.2), shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: l_slack, see_strain: strain }
    }
    initial { q_h: 0.3, q_k: -0.6 }
    simulate { solver: rk4, step: 0.0002, t_end: 0.2 }
}
