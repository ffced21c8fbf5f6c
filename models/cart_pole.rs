//! A pole on a cart: a prismatic joint (the cart on a horizontal rail) carrying a
//! revolute joint (the pole), gravity along -y.  The classic check of sliders,
//! joint forces and joint torques; `tests/joints.rs` holds its hand derivation.

use crate::linkage;

linkage! {
    /// Pole on a cart (prismatic + revolute)
    name: cart_pole,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        /// cart mass
        mc: 2.0 [kg],
        /// pole mass
        mp: 0.5 [kg],
        /// pivot to pole centre of mass
        lc: 0.4 [m],
        /// pole inertia about its centre of mass
        Ip: 0.027 [kg m^2],
    }

    segments {
        cart { mass: mc, inertia: 0.1, com: [0.0, 0.0] }
        pole { mass: mp, inertia: Ip, com: [lc, 0.0], points { tip: [2.0 * lc, 0.0] } }
    }

    joints {
        rail: prismatic { parent: ground, child: cart, direction: [1.0, 0.0], coordinate: x }
        pivot: revolute { parent: cart, child: pole, coordinate: theta, angle: relative }
    }

    inputs {
        /// horizontal force on the cart
        F [N],
        /// torque at the pivot, on the pole
        T [N m],
    }

    loads {
        push: joint_force(rail, F),
        motor: joint_torque(pivot, T),
    }

    initial { theta: 1.2 }

    simulate { solver: rk4, step: 0.001, t_end: 5.0 }
}
