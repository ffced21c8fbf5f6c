//! `distance` and `distance_rate` of two named points in loads and stop conditions: a
//! double pendulum with a linear spring from the middle of the upper link to the tip
//! of the lower one (its force along the line between them, on both), and stops on
//! the spring's length and rate.
use crate::linkage;

linkage! {
    /// Double pendulum with a spring between two of its points
    name: point_distance,
    gravity: [0.0, -g],
    parameters { g: 9.81, m1: 1.0, m2: 0.8, I1: 0.02, I2: 0.015, l1: 0.6, l2: 0.5, k: 40.0, L0: 0.3, dmax: 1.0 }
    segments {
        upper { mass: m1, inertia: I1, com: [l1 / 2.0, 0.0], points { mid: [l1 / 2.0, 0.0], end: [l1, 0.0] } }
        lower { mass: m2, inertia: I2, com: [l2 / 2.0, 0.0], points { tip: [l2, 0.0] } }
    }
    joints {
        shoulder: revolute { parent: ground, child: upper, coordinate: a }
        elbow: revolute { parent: upper, child: lower, at: end, coordinate: b }
    }
    loads {
        // tension T = k (d - L0) along the unit vector from mid to tip, pulling the tip
        // back and the middle forward
        on_tip: force(lower.tip, [
            -k * (distance(upper.mid, lower.tip) - L0) * (lower.tip.x - upper.mid.x) / distance(upper.mid, lower.tip),
            -k * (distance(upper.mid, lower.tip) - L0) * (lower.tip.y - upper.mid.y) / distance(upper.mid, lower.tip),
        ], ground),
        on_mid: force(upper.mid, [
            k * (distance(upper.mid, lower.tip) - L0) * (lower.tip.x - upper.mid.x) / distance(upper.mid, lower.tip),
            k * (distance(upper.mid, lower.tip) - L0) * (lower.tip.y - upper.mid.y) / distance(upper.mid, lower.tip),
        ], ground),
    }
    stop {
        overstretched: distance(upper.mid, lower.tip) - dmax,
        closing_fast: -distance_rate(upper.mid, lower.tip) - 10.0,
    }
    initial { a: -0.5, b: 1.2 }
    simulate { solver: rk4, step: 0.0005, t_end: 3.0 }
}
