//! Exercise 9: the knee extension of Listing 4 with activation dynamics, eq. (22)
//! of He et al. (1991) (eq. 21 when T_act = T_deact), from A(0) = 0 with a step
//! excitation u = 1.  Low activation at the start lets the tendon stretch the CE,
//! so the muscle has the eccentric branch instead of the listing's abort.  Same
//! inertia treatment as `knee_extension` (see there).

use crate::linkage;

linkage! {
    /// Ballistic knee extension with activation dynamics from rest (exercise 9)
    name: knee_activation,
    method: kane,
    gravity: [0.0, 0.0],

    parameters {
        g: 9.81 [m/s^2],
        /// shank and foot
        m: 10.0 [kg],
        /// knee to centre of mass
        R_cm: 0.264 [m],
        /// inertia about the knee, as the listing uses it
        I_knee: 0.1832 [kg m^2],
        /// moment arm of the knee extensors (0.066 for the chapter's second curve)
        R_f: 0.033 [m],
        /// muscle-tendon length at 90 degrees of flexion
        L_90: 0.31 [m],
        L_slack: 0.223 [m],
        Umax: 0.04,
        L_CEopt: 0.093 [m],
        W: 0.63,
        Fmax: 7400.0 [N],
        a_rel: 0.25,
        b_rel: 2.5 [1/s],
        /// neural excitation (a step to 1 at t = 0)
        u_exc: 1.0,
        /// activation and deactivation time constants (equal: eq. 21)
        T_act: 0.01 [s],
        T_deact: 0.04 [s],
    }

    segments {
        shank { mass: m, inertia: I_knee, com: [0.0, 0.0], points { foot: [-2.0 * R_cm, 0.0] } }
    }

    joints {
        knee: revolute { parent: ground, child: shank, coordinate: phi, angle: absolute }
    }

    loads {
        // the listing's gravity moment about the knee
        gravity_moment: joint_torque(knee, -m * g * R_cm * sin(phi - pi / 2.0)),
    }

    muscles {
        vastus: hill {
            // the moment arm -dL/dphi = R_f is derived from this length
            length: L_90 - (phi - pi / 2.0) * R_f,
            f_max: Fmax,
            l_ce_opt: L_CEopt,
            width: W,
            l_slack: L_slack,
            see_strain: Umax,
            a_rel: a_rel,
            b_rel: b_rel,
            eccentric: hyperbola(1.5, 2.0),
            excitation: u_exc,
            activation: he(T_act, T_deact),
        }
    }

    initial { phi: pi / 2.0, L_CE: 0.087, A: 0.0 }

    stop { full_extension: phi - pi }

    simulate { solver: semi_implicit_euler, step: 0.0005, t_end: 3.0 }
}
