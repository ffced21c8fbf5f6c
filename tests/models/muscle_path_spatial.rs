//! A spatial leg (pelvis on a revolute joint about the vertical at the ground, thigh on
//! a revolute hip about an oblique axis, shank on a revolute knee about another) with
//! muscles along paths of points in three dimensions: one over a via point (and the same
//! over it only while the knee is flexed: a conditional via point; one to a point that
//! moves on the shank with the knee angle), a biarticular one; `tests/muscle_paths.rs` holds their moment arms against the
//! geometry and runs it.
use crate::linkage;

linkage! {
    /// Spatial leg with path muscles
    name: muscle_path_spatial,
    gravity: [0.0, 0.0, -g],
    parameters {
        g: 9.81, m_p: 8.0, m_t: 7.0, m_s: 3.5, l_t: 0.42,
        f_max: 3000.0, l_opt: 0.09, width: 0.6, slack_v: 0.22, slack_h: 0.41, strain: 0.04,
    }
    segments {
        pelvis { mass: m_p, inertia: [0.1, 0.08, 0.06], com: [0.0, 0.0, 0.05], points { hip: [0.0, 0.1, -0.05], ham_origin: [-0.06, 0.08, -0.02] } }
        thigh { mass: m_t, inertia: [0.12, 0.12, 0.03], com: [0.0, 0.0, -0.18], points { knee: [0.0, 0.01, -l_t], vas_origin: [0.03, 0.01, -0.15], vas_via: [0.05, -0.01, -0.38] } }
        shank { mass: m_s, inertia: [0.05, 0.05, 0.01], com: [0.0, 0.0, -0.17], points {
            tuberosity: [0.045, 0.005, -0.07], ham_insertion: [-0.03, 0.02, -0.06],
            // moves with the knee angle (OpenSim's MovingPathPoint)
            moving_tuberosity: [spline(q_k, [0.0, 0.8, 1.6], [0.045, 0.05, 0.058]), spline(q_k, [0.0, 0.8, 1.6], [0.005, 0.0, -0.006]), -0.07],
        } }
    }
    joints {
        base: revolute { parent: ground, child: pelvis, axis: [0.0, 0.0, 1.0], coordinate: q_p }
        hip: revolute { parent: pelvis, child: thigh, at: hip, axis: [0.0, 1.0, 0.2], coordinate: q_h }
        knee: revolute { parent: thigh, child: shank, at: knee, axis: [0.1, -1.0, 0.0], coordinate: q_k }
    }
    muscles {
        vasti: hill { path: [thigh.vas_origin, thigh.vas_via, shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, activation: he(0.02, 0.06), excitation: 0.5, eccentric: hyperbola }
        hamstrings: hill { path: [pelvis.ham_origin, shank.ham_insertion], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_h, see_strain: strain, activation: he(0.02, 0.06), excitation: 0.3, eccentric: hyperbola }
        // to a point that moves on the shank with the knee angle
        patellar: hill { path: [thigh.vas_origin, thigh.vas_via, shank.moving_tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
        // over the via point only while the knee is flexed beyond 0.2 rad
        vasti_flexed: hill { path: [thigh.vas_origin, conditional(thigh.vas_via, q_k, 0.2, 1.5), shank.tuberosity], f_max: f_max, l_ce_opt: l_opt, width: width, l_slack: slack_v, see_strain: strain, eccentric: hyperbola }
    }
    initial { q_h: 0.3, q_k: 0.6 }
    simulate { solver: rk4, step: 0.0002, t_end: 0.2 }
}
