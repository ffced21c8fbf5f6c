//! The chapter's ballistic knee extension (Listing 4) with the vasti on a path instead
//! of the listing's constant moment arm `R_f`: origin on the thigh, insertion at the
//! tibial tuberosity, over a cylinder about the knee (the femoral condyles and the
//! patella together, centred 5 mm anterior and distal of the knee's axis) that the
//! tendon passes on its front (`side`, between distal and anterior).  Its moment arm
//! `-dL/dphi` then varies with the angle (3.50 cm at 90 degrees of flexion, 3.71 cm at
//! 45, 3.50 cm at full extension), against the listing's constant 3.3 cm.  The origin is placed so that the muscle-tendon
//! length at 90 degrees is the listing's `L_90 = 0.31 m`; everything else (muscle,
//! segment, the listing's gravity moment and inertia about the knee, the initial state,
//! the solver) is Listing 4's, so the two runs differ by the path alone
//! (`docs/chapter.md`).  Built on the spatial representation: the thigh is welded to the
//! ground, the knee turns about `z`, and every point lies in the `z = 0` plane.

use crate::linkage;

linkage! {
    /// Ballistic knee extension with the vasti on a wrapping path (Listing 4, issue 11)
    name: knee_extension_path,
    method: kane,
    gravity: [0.0, 0.0, 0.0],

    parameters {
        g: 9.81 [m/s^2],
        /// shank and foot
        m: 10.0 [kg],
        /// knee to centre of mass
        R_cm: 0.264 [m],
        /// inertia about the knee, as the listing uses it
        I_knee: 0.1832 [kg m^2],
        /// radius of the cylinder the tendon wraps (condyles and patella)
        r_knee: 0.03 [m],
        L_slack: 0.223 [m],
        Umax: 0.04,
        L_CEopt: 0.093 [m],
        W: 0.63,
        Fmax: 7400.0 [N],
        a_rel: 0.25,
        b_rel: 2.5 [1/s],
    }

    segments {
        // fixed; its mass plays no part
        thigh {
            mass: 7.0, inertia: [0.1, 0.1, 0.02], com: [-0.2, 0.0, 0.0],
            points { vasti_origin: [-0.1828, 0.03, 0.0] }
            surfaces { knee_front: cylinder { center: [0.005, 0.005, 0.0], radius: r_knee, side: [1.0, 1.0, 0.0] } }
        }
        shank {
            mass: m, inertia: [I_knee, I_knee, I_knee], com: [0.0, 0.0, 0.0],
            points { tuberosity: [-0.07, -0.035, 0.0], foot: [-2.0 * R_cm, 0.0, 0.0] }
        }
    }

    joints {
        hip: weld { parent: ground, child: thigh }
        knee: revolute { parent: thigh, child: shank, axis: [0.0, 0.0, 1.0], coordinate: phi }
    }

    loads {
        // the listing's gravity moment about the knee
        gravity_moment: joint_torque(knee, -m * g * R_cm * sin(phi - pi / 2.0)),
    }

    muscles {
        vastus: hill {
            path: [thigh.vasti_origin, thigh.knee_front, shank.tuberosity],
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
