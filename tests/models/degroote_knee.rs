//! A spatial knee with De Groote 2016 muscles (SymPy's `MusculotendonDeGroote2016`):
//! an extensor over a via point and a flexor, one pennated and undamped, one with the
//! defaults; `tests/muscle_models.rs` checks the generated elements against the
//! declaration and the runtime's element, and runs it from static equilibrium.
use crate::linkage;

linkage! {
    /// Knee with De Groote 2016 muscles
    name: degroote_knee,
    gravity: [0.0, 0.0, -g],
    parameters { g: 9.81, f_ext: 4500.0 }
    segments {
        thigh { mass: 7.0, inertia: [0.12, 0.12, 0.03], com: [0.0, 0.0, -0.18], points { knee: [0.0, 0.0, -0.42], vas_origin: [0.03, 0.0, -0.15], vas_via: [0.05, 0.0, -0.40], ham_origin: [-0.03, 0.0, -0.05] } }
        shank { mass: 3.5, inertia: [0.05, 0.05, 0.01], com: [0.0, 0.0, -0.17], points { tuberosity: [0.045, 0.0, -0.07], ham_insertion: [-0.03, 0.0, -0.06] } }
    }
    joints {
        hip: weld { parent: ground, child: thigh }
        knee: revolute { parent: thigh, child: shank, at: knee, axis: [0.0, -1.0, 0.0], coordinate: q_k }
    }
    inputs { e_vas, e_ham }
    muscles {
        vasti: degroote { path: [thigh.vas_origin, thigh.vas_via, shank.tuberosity], max_isometric_force: f_ext, optimal_fiber_length: 0.09, tendon_slack_length: 0.22, pennation_angle_at_optimal: 0.05, fiber_damping_coefficient: 0.0, excitation: e_vas }
        hamstrings: degroote { path: [thigh.ham_origin, shank.ham_insertion], max_isometric_force: 2000.0, optimal_fiber_length: 0.11, tendon_slack_length: 0.30, max_contraction_velocity: 12.0, smoothing_rate: 20.0, excitation: e_ham }
    }
    initial { q_k: 0.6 }
    simulate { solver: dopri5, step: 0.001, t_end: 0.3 }
}
