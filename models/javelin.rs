//! The javelin of the chapter (Model 5, after Hubbard & Rust 1984): a rigid body
//! in free planar flight (x, y, theta) with the chapter's lift, drag and pitching
//! moment, regressions on the angle of attack `alpha = theta - gamma`, `gamma` the
//! direction of the velocity:
//!   lift `Lf = c_L sin(2 alpha) v^2` (perpendicular to the velocity),
//!   drag `Dr = c_D sin(alpha)^2 v^2`, moment `M = -c_M alpha v^2`.
//! With `cos(gamma) = x'/v`, `sin(gamma) = y'/v` the listing's
//! `Fx = -Dr cos(gamma) - Lf sin(gamma)`, `Fy = -Dr sin(gamma) + Lf cos(gamma)`
//! become the expressions below; `alpha` is wrapped to (-pi, pi] by atan2.
//!
//! The initial state is the release `[0.5, 0, 0.1]` of the chapter's first throw
//! (theta0 = 0.5 rad, theta0' = 0, alpha0 = 0.1 rad, speed 30 m/s at (0, 1.5 m));
//! `biomotion javelin --release THETA0,THETA0_DOT,ALPHA0` sets any release.  The run
//! stops at the first step with y <= 0, as the listing does.

use crate::linkage;

linkage! {
    /// Javelin flight with lift, drag and pitching moment (chapter Model 5)
    name: javelin,
    method: kane,
    gravity: [0.0, -g],

    parameters {
        g: 9.81 [m/s^2],
        m: 0.8 [kg],
        /// moment of inertia about the centre of mass
        I: 0.4 [kg m^2],
        /// lift coefficient of Lf = c_L sin(2 alpha) v^2
        c_L: 0.15 [kg/m],
        /// drag coefficient of Dr = c_D sin(alpha)^2 v^2
        c_D: 0.5 [kg/m],
        /// pitching-moment coefficient of M = -c_M alpha v^2
        c_M: 0.01 [kg],
    }

    segments {
        javelin { mass: m, inertia: I, com: [0.0, 0.0] }
    }

    joints {
        flight: planar { parent: ground, child: javelin, coordinates: [x, y, theta] }
    }

    loads {
        aerodynamic_force: force(javelin.com, [
            -sqrt(x_dot * x_dot + y_dot * y_dot) * (
                c_D * sin(theta - atan2(y_dot, x_dot)) * sin(theta - atan2(y_dot, x_dot)) * x_dot
                + c_L * sin(2.0 * (theta - atan2(y_dot, x_dot))) * y_dot),
            sqrt(x_dot * x_dot + y_dot * y_dot) * (
                c_L * sin(2.0 * (theta - atan2(y_dot, x_dot))) * x_dot
                - c_D * sin(theta - atan2(y_dot, x_dot)) * sin(theta - atan2(y_dot, x_dot)) * y_dot),
        ], ground),
        pitching_moment: torque(javelin,
            -c_M * atan2(sin(theta - atan2(y_dot, x_dot)), cos(theta - atan2(y_dot, x_dot)))
                * (x_dot * x_dot + y_dot * y_dot)),
    }

    initial {
        y: 1.5,
        theta: 0.5,
        theta_dot: 0.0,
        x_dot: 30.0 * cos(0.5 - 0.1),
        y_dot: 30.0 * sin(0.5 - 0.1),
    }

    stop { landed: -y }

    simulate { solver: semi_implicit_euler, step: 0.01, t_end: 20.0 }
}
