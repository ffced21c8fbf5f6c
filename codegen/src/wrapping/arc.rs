//! The path from `P` to `S` round a circle of radius `R` centred at the origin of a
//! plane, the core of every wrap: straight to the tangent point `T1`, along the arc
//! to `T2`, straight to `S`.
//!
//! With `rho = |P|`, the tangent's length is `a = sqrt(rho^2 - R^2)` and the tangent
//! point lies `beta = acos(R / rho)` from `P`'s direction, towards the sense of travel;
//! the arc's angle is the angle from `P` to `S` in that sense less `beta_P + beta_S`.
//! The path wraps where that angle is positive, which is exactly where the straight
//! line cuts the circle; at lift-off the angle is zero and the wrapped length meets the
//! straight one with the same slope.
//!
//! (A cylinder with a side follows OpenSim's sign rules, which are computed at run time:
//! `biomotion_runtime::wrapping::cylinder`.)

use crate::tape::Tape;
use symbolica::atom::{Atom, AtomCore};

pub(super) struct Arc {
    /// the two straight pieces' lengths in the plane
    pub a_p: Atom,
    pub a_s: Atom,
    /// the arc's angle (valid where `wraps > 0`)
    pub theta: Atom,
    /// positive where the path wraps (the points outside the circle)
    pub wraps: Atom,
    /// positive while both points are outside the circle
    pub outside: Atom,
    /// positive where the straight line cuts the circle between the points, OpenSim's
    /// `mandatoryWrap`
    pub cuts: Atom,
}

pub(super) fn arc(name: &str, p: [Atom; 2], s: [Atom; 2], r: &Atom, tape: &mut Tape) -> Arc {
    let half = Atom::num(1) / Atom::num(2);
    let rho2_p = tape.define(
        &format!("{name}_rho2_p"),
        p[0].clone() * p[0].clone() + p[1].clone() * p[1].clone(),
    );
    let rho2_s = tape.define(
        &format!("{name}_rho2_s"),
        s[0].clone() * s[0].clone() + s[1].clone() * s[1].clone(),
    );
    let r2 = r.clone() * r.clone();
    let a_p = tape.define(
        &format!("{name}_a_p"),
        (rho2_p.clone() - r2.clone()).pow(half.clone()),
    );
    let a_s = tape.define(
        &format!("{name}_a_s"),
        (rho2_s.clone() - r2.clone()).pow(half.clone()),
    );
    let beta_p = tape.atan2(a_p.clone(), r.clone());
    let beta_s = tape.atan2(a_s.clone(), r.clone());
    let cross = tape.define(
        &format!("{name}_cross"),
        p[0].clone() * s[1].clone() - p[1].clone() * s[0].clone(),
    );
    let dot = tape.define(
        &format!("{name}_dot"),
        p[0].clone() * s[0].clone() + p[1].clone() * s[1].clone(),
    );
    // the sense's cross product: the centre lies to the left of the path (P x S > 0)
    // going counterclockwise, whichever way is shorter
    let sense_cross = tape.abs(cross);
    let phi = tape.atan2(sense_cross, dot);
    let theta0 = tape.define(&format!("{name}_theta0"), phi - beta_p - beta_s);
    let (theta, wraps) = (theta0.clone(), theta0.clone());
    let outside = {
        let rp = rho2_p - r2.clone();
        let rs = rho2_s - r2;
        let o = tape.select(rp.clone(), rs, rp);
        tape.define(&format!("{name}_outside"), o)
    };
    Arc {
        a_p,
        a_s,
        theta,
        wraps,
        outside,
        cuts: theta0,
    }
}
