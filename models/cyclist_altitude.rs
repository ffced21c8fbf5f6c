//! Exercise 3: the cyclist of Listing 1 with distance `x` and air drag that
//! depends on altitude along the slope, `k = k0 exp(-z / H)`, `z = z0 - x sin(theta)`.
//! `H = 1000 / ln(1 / 0.9)` makes the air density 10% lower at 1000 m, the
//! chapter's figure for k = 0.135 at 1000 m.

use crate::linkage;

linkage! {
    /// Cyclist downhill with altitude-dependent air drag (exercise 3)
    name: cyclist_altitude,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        m: 75.0 [kg],
        /// drag coefficient at sea level
        k0: 0.15 [N s^2/m^2],
        theta: 10.0 * pi / 180.0 [rad],
        /// altitude at the start of the descent
        z0: 1000.0 [m],
        /// density scale height (10% lower density per 1000 m)
        H: 1000.0 / ln(1.0 / 0.9) [m],
    }

    segments {
        rider { mass: m, inertia: 0.0 }
    }

    joints {
        road: prismatic { parent: ground, child: rider, direction: [cos(theta), -sin(theta)], coordinate: x }
    }

    loads {
        air_drag: joint_force(road, -k0 * exp(-(z0 - x * sin(theta)) / H) * x_dot * abs(x_dot)),
    }

    initial { x: 0.0, x_dot: 0.0 }

    simulate { solver: rk4, step: 0.01, t_end: 120.0 }
}
