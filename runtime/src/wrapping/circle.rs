//! The path from `P` to `S` round a circle of radius `R` centred at the origin of a
//! plane, the core of the cylinder's and the sphere's wraps in a path over several
//! surfaces ([`super::path`]): straight to the tangent point `T1`, along the arc to
//! `T2`, straight to `S`.  The same decisions as the generator's symbolic form
//! (`codegen/src/wrapping/arc.rs`), which a single surface uses; here the tangent
//! points are wanted too, since the next surface's piece starts or ends at them.
//!
//! With `rho = |P|` the tangent's length is `a = sqrt(rho^2 - R^2)` and `T1` lies
//! `beta = acos(R / rho)` from `P`'s direction towards the sense of travel; the arc's
//! angle is the angle from `P` to `S` in that sense (the shorter way round) less
//! `beta_P + beta_S`.  A side's rules (which sense, the long way round) are the
//! cylinder's own (`cylinder.rs`, OpenSim's `WrapCylinder`); a sphere has none.

use super::Jet;

/// What a piece does over a surface (OpenSim's `WrapAction`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// an end is inside the surface (`insideRadius`): the piece stays straight
    Inside,
    /// the straight line clears the surface (`noWrap`)
    Misses,
    /// a side makes the piece go round the long way (`wrapped`): one candidate among
    /// the path's pieces, the one that lengthens the path least is taken
    LongWay,
    /// the straight line cuts the surface (`mandatoryWrap`): this piece wraps
    Cuts,
}

impl Verdict {
    pub fn wraps(self) -> bool {
        matches!(self, Verdict::LongWay | Verdict::Cuts)
    }
}

/// The path round the circle: its straight pieces' lengths in the plane, the arc's
/// angle, the tangent points, and the verdict (`Inside`, `Misses`, `LongWay` or `Cuts`).
pub struct Round<T> {
    pub a_p: T,
    pub a_s: T,
    pub theta: T,
    pub t1: [T; 2],
    pub t2: [T; 2],
    pub verdict: Verdict,
}

/// The path from `p` to `s` round the circle of radius `r`, the shorter way.
pub fn round<T: Jet>(p: [T; 2], s: [T; 2], r: T) -> Round<T> {
    let rho2_p = p[0] * p[0] + p[1] * p[1];
    let rho2_s = s[0] * s[0] + s[1] * s[1];
    let r2 = r * r;
    let zero = T::from(0.0);
    let outside = (rho2_p - r2).re() > 0.0 && (rho2_s - r2).re() > 0.0;
    if !outside {
        return Round {
            a_p: zero,
            a_s: zero,
            theta: zero,
            t1: p,
            t2: s,
            verdict: Verdict::Inside,
        };
    }
    let a_p = (rho2_p - r2).sqrt();
    let a_s = (rho2_s - r2).sqrt();
    let beta_p = a_p.atan2(r);
    let beta_s = a_s.atan2(r);
    let cross = p[0] * s[1] - p[1] * s[0];
    let dot = p[0] * s[0] + p[1] * s[1];
    // the sense of travel: counterclockwise (+1) or not (as `f64::signum`, which the
    // generated code uses: +0 is positive)
    let sense = cross.re().signum();
    let phi = (cross * sense).atan2(dot);
    let theta = phi - beta_p - beta_s;
    let verdict = if theta.re() > 0.0 {
        Verdict::Cuts
    } else {
        Verdict::Misses
    };
    let at = |x: [T; 2], turn: T| {
        let angle = x[1].atan2(x[0]) + turn;
        let (sn, cs) = angle.sin_cos();
        [cs * r, sn * r]
    };
    Round {
        t1: at(p, beta_p * sense),
        t2: at(s, -(beta_s * sense)),
        a_p,
        a_s,
        theta,
        verdict,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_points_are_tangent_and_the_arc_joins_them() {
        let r = 0.5_f64;
        let cases: [([f64; 2], [f64; 2]); 4] = [
            ([2.0, 0.3], [-1.5, 0.4]),
            ([2.0, -0.3], [-1.5, -0.4]),
            ([0.3, -2.0], [0.2, 2.0]),
            ([-0.2, -2.0], [0.1, 2.0]),
        ];
        for (p, s) in cases {
            let w = round(p, s, r);
            assert!(w.verdict.wraps(), "{p:?} {s:?}");
            for (x, t) in [(p, w.t1), (s, w.t2)] {
                // on the circle, and the piece to it perpendicular to the radius
                let rt = (t[0] * t[0] + t[1] * t[1]).sqrt();
                let dot = (x[0] - t[0]) * t[0] + (x[1] - t[1]) * t[1];
                assert!((rt - r).abs() < 1e-14 && dot.abs() < 1e-14, "{x:?} {t:?}");
            }
            // the arc's angle takes T1 to T2 in the sense of travel
            let a1 = w.t1[1].atan2(w.t1[0]);
            let a2 = w.t2[1].atan2(w.t2[0]);
            let sense = (p[0] * s[1] - p[1] * s[0]).signum();
            let swept = (sense * (a2 - a1)).rem_euclid(std::f64::consts::TAU);
            let want = w.theta.rem_euclid(std::f64::consts::TAU);
            assert!((swept - want).abs() < 1e-12, "{swept} {want}");
        }
        assert_eq!(round([2.0, 0.0], [0.0, 2.0], r).verdict, Verdict::Misses);
        assert_eq!(round([0.3, 0.0], [0.0, 2.0], r).verdict, Verdict::Inside);
    }
}
