//! A free planar body (x, y, angle) under gravity with a force applied at a point
//! off its centre of mass: the check of planar joints and point forces.

use crate::linkage;

linkage! {
    /// Free planar body with a force at its tip
    name: free_body,
    method: lagrange,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        m: 0.8 [kg],
        I: 0.4 [kg m^2],
        /// centre of mass to the tip where the force acts
        a: 1.2 [m],
    }

    segments {
        body { mass: m, inertia: I, com: [0.0, 0.0], points { tip: [a, 0.0] } }
    }

    joints {
        flight: planar { parent: ground, child: body, coordinates: [x, y, theta] }
    }

    inputs {
        Fx [N],
        Fy [N],
    }

    loads {
        tip_force: force(body.tip, [Fx, Fy], ground),
    }

    initial { y: 1.5, x_dot: 25.0, y_dot: 15.0, theta_dot: 1.0 }

    simulate { solver: semi_implicit_euler, step: 0.01, t_end: 3.0 }
}
