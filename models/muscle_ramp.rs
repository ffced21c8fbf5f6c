//! The muscle of the chapter's Listing 3 (Model 3, "human vastus group") with an
//! imposed muscle-tendon length: isometric at 0.31 m until 1 s, shortening at
//! 0.04 m/s until 2 s, then isometric at 0.27 m (the printed listing assigns no
//! length after 2 s, so the last one is kept).  Maximal activation, no PEE, and
//! the listing's abort when the force exceeds the isometric force ("cannot do
//! eccentric").  Forward Euler at h = 1 ms as printed.  The state is `L_CE`; it
//! starts with the series elastic element just slack, `L_CE = 0.31 - L_slack`.

use crate::linkage;

linkage! {
    /// Muscle in an isokinetic shortening ramp (chapter Listing 3)
    name: muscle_ramp,

    parameters {
        /// series elastic slack length
        L_slack: 0.223 [m],
        /// series elastic strain at Fmax
        Umax: 0.04,
        /// optimal contractile-element length
        L_CEopt: 0.093 [m],
        /// width of the force-length parabola, relative to L_CEopt
        W: 0.63,
        /// maximal isometric force
        Fmax: 7400.0 [N],
        /// Hill's a / Fmax
        a_rel: 0.25,
        /// Hill's b / L_CEopt (maximal shortening velocity 10 L_CEopt/s with a_rel = 0.25)
        b_rel: 2.5 [1/s],
        /// muscle-tendon length before the ramp
        L_start: 0.31 [m],
        /// shortening speed of the ramp (negative: lengthening)
        v_ramp: 0.04 [m/s],
        t_ramp_start: 1.0 [s],
        t_ramp_end: 2.0 [s],
    }

    muscles {
        vastus: hill {
            length: L_start - v_ramp * min(max(t - t_ramp_start, 0.0), t_ramp_end - t_ramp_start),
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

    simulate { solver: euler, step: 0.001, t_end: 2.99 }
}
