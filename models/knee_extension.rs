//! Maximal-effort ballistic knee extension, the chapter's Listing 4 (Model 4): the
//! muscle of Listing 3 drives one shank-foot segment about the knee through a
//! constant moment arm `R_f`, against gravity.  `phi = pi/2` is 90 degrees of
//! flexion (shank hanging), `phi = pi` full extension, where the run stops; the
//! listing's other stop, force above the isometric force, is the muscle's
//! `eccentric: abort`.
//!
//! The listing uses `I = 0.1832 kg m^2` as the inertia about the knee, which is
//! smaller than `m R_cm^2 = 0.697 kg m^2` for its own mass and centre of mass: no
//! rigid body has those three values.  To reproduce the listing the segment
//! carries its mass at the knee with inertia `I`, and gravity acts as the
//! listing's moment `-m g R_cm sin(phi - pi/2)` (so the potential energy output
//! is zero; see docs/chapter.md).  Semi-implicit Euler at h = 0.5 ms as printed.

use crate::linkage;

linkage! {
    /// Ballistic knee extension driven by a Hill muscle (chapter Listing 4)
    name: knee_extension,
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
            eccentric: abort,
            excitation: 1.0,
        }
    }

    initial { phi: pi / 2.0, L_CE: 0.087 }

    stop { full_extension: phi - pi }

    simulate { solver: semi_implicit_euler, step: 0.0005, t_end: 3.0 }
}
