//! Exercise 2b: the cyclist of Listing 1 pedalling at constant power `P`, so the
//! propulsive force is `P / v`, capped at `F_cap` at low speed (at v = 0 the
//! force would be infinite).  The cap takes over below `v = P / F_cap`.

use crate::linkage;

linkage! {
    /// Cyclist pedalling at constant power with a force cap (exercise 2b)
    name: cyclist_power,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        m: 75.0 [kg],
        k: 0.15 [N s^2/m^2],
        theta: 10.0 * pi / 180.0 [rad],
        /// pedalling power
        P: 200.0 [W],
        /// largest propulsive force (low speeds)
        F_cap: 100.0 [N],
    }

    segments {
        rider { mass: m, inertia: 0.0 }
    }

    joints {
        road: prismatic { parent: ground, child: rider, direction: [cos(theta), -sin(theta)], coordinate: x }
    }

    loads {
        air_drag: joint_force(road, -k * x_dot * abs(x_dot)),
        // min(F_cap, P / v) written so that P = 0 gives 0 rather than 0 / 0
        pedalling: joint_force(road, P * F_cap / max(max(F_cap * x_dot, P), 1e-9)),
    }

    initial { x: 0.0, x_dot: 0.0 }

    simulate { solver: rk4, step: 0.01, t_end: 120.0 }
}
