//! The cyclist coasting downhill of the chapter's Listing 1 (Model 1): the rider
//! as a point mass on a slider along a slope of angle `theta`, gravity, and air
//! drag `-k v|v|` along the slider (eq. 2 with the sign of the velocity).
//!
//! The listing integrates with forward Euler at h = 20 s, the printed step; the
//! text says h = 0.01 s was chosen first (`biomotion experiment cyclist-step-size`
//! compares them with the exact tanh solution).  `k` is printed with the unit
//! "N s/m"; with `F = k v^2` it must be N s^2/m^2.  The input `F_pedal` is the
//! constant propulsive force of exercise 2a (zero by default).

use crate::linkage;

linkage! {
    /// Cyclist coasting downhill (chapter Listing 1)
    name: cyclist,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        /// rider and bicycle
        m: 75.0 [kg],
        /// air-drag coefficient of F = k v^2 (0.135 at 1000 m altitude)
        k: 0.15 [N s^2/m^2],
        /// slope angle (10 degrees)
        theta: 10.0 * pi / 180.0 [rad],
    }

    segments {
        // a point mass: the slider does not rotate, so no inertia enters
        rider { mass: m, inertia: 0.0 }
    }

    joints {
        // x is the distance travelled down the slope
        road: prismatic { parent: ground, child: rider, direction: [cos(theta), -sin(theta)], coordinate: x }
    }

    inputs {
        /// propulsive force along the road (exercise 2a)
        F_pedal [N],
    }

    loads {
        air_drag: joint_force(road, -k * x_dot * abs(x_dot)),
        pedalling: joint_force(road, F_pedal),
    }

    initial { x: 0.0, x_dot: 0.0 }

    simulate { solver: euler, step: 20.0, t_end: 120.0 }
}
