//! Joint limits on the coordinates of other joint kinds: a custom joint whose one
//! coordinate turns it (and slides it a little: its limits are still angles) with the
//! properties of `scripts/fixtures/joint_limit_opensim.py`'s first case, and a slider
//! (a length: metres, N/m) with its third; `tests/joint_limit.rs` compares the
//! generalized forces with OpenSim's.
use crate::linkage;

linkage! {
    /// Joint limits on a custom joint's coordinate and on a slider
    name: joint_limit_spatial,
    gravity: [0.0, 0.0, -g],
    parameters { g: 9.81, k_up: 2.0, k_slide: 2000.0 }
    segments {
        a { mass: 1.0, inertia: [0.1, 0.1, 0.1], com: [0.3, 0.0, 0.0] }
        b { mass: 1.0, inertia: [0.1, 0.1, 0.1], com: [0.0, 0.0, 0.0] }
    }
    joints {
        turn: custom { parent: ground, child: a, coordinates: [qc],
            rotations: [axis_angle([0.0, 0.0, 1.0], qc)], translation: [0.01 * qc, 0.0, 0.0] }
        slide: prismatic { parent: ground, child: b, direction: [1.0, 0.0, 0.0], coordinate: qs }
    }
    loads {
        limit_c: joint_limit(turn, 30.0, k_up, -20.0, 3.0, 0.05, 5.0),
        limit_s: joint_limit(slide, 0.05, k_slide, -0.03, 3000.0, 20.0, 0.01),
    }
    simulate { solver: radau5, step: 0.001, t_end: 1.0 }
}
