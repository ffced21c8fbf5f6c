//! Exercise 6: the muscle of Listing 3 with an eccentric force-velocity branch
//! (a Katz-type hyperbola, continuous at zero velocity with twice the concentric
//! slope there, approaching 1.5 times the isometric force), so that lengthening
//! runs instead of aborting.  The protocol is the listing's with the ramp
//! reversed: isometric at 0.31 m, lengthening at 0.04 m/s from 1 s to 2 s, then
//! isometric at 0.35 m.

use crate::linkage;

linkage! {
    /// Muscle with the eccentric force-velocity branch in an isokinetic lengthening ramp (exercise 6)
    name: muscle_eccentric,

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
        v_ramp: -0.04 [m/s],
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
            eccentric: hyperbola(1.5, 2.0),
            excitation: 1.0,
        }
    }

    simulate { solver: euler, step: 0.001, t_end: 2.99 }
}
