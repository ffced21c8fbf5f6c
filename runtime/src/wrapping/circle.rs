//! The path from `P` to `S` round a circle of radius `R` centred at the origin of a
//! plane, the core of the cylinder's and the sphere's wraps in a path over several
//! surfaces ([`super::path`]): straight to the tangent point `T1`, along the arc to
//! `T2`, straight to `S`.  The same decisions as the generator's symbolic form
//! (`codegen/src/wrapping/arc.rs`), which a single surface uses; here the tangent
//! points are wanted too, since the next surface's piece starts or ends at them.
//!
//! With `rho = |P|` the tangent's length is `a = sqrt(rho^2 - R^2)` and `T1` lies
//! `beta = acos(R / rho)` from `P`'s direction towards the sense of travel; the arc's
//! angle is the angle from `P` to `S` in that sense less `beta_P + beta_S`.  With a
//! side (the plane's `+x`, OpenSim's quadrant) the sense is counterclockwise where `S`
//! is above `P`; a line passing the centre on the other side then goes the long way
//! round (OpenSim's `wrapped`, where a cut is its `mandatoryWrap`).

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

/// The path from `p` to `s` round the circle of radius `r` (passing `+x` if `sided`).
pub fn round<T: Jet>(p: [T; 2], s: [T; 2], r: T, sided: bool) -> Round<T> {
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
    // the sense of travel: counterclockwise (+1) or not
    let sense = if sided {
        // (as `f64::signum`, which the generated code uses: +0 is positive)
        (s[1] - p[1]).re().signum()
    } else {
        cross.re().signum()
    };
    let sense_cross = cross * sense;
    let phi = sense_cross.atan2(dot);
    let theta0 = phi - beta_p - beta_s;
    let (theta, verdict) = if theta0.re() > 0.0 {
        (theta0, Verdict::Cuts)
    } else if sided && sense_cross.re() < 0.0 {
        // the closest approach's place along the piece, 0 at P and 1 at S: between
        // the points, the long way round
        let t = ((rho2_p - dot) / (rho2_p + rho2_s - dot * 2.0)).re();
        let between = if t > 0.0 { 1.0 - t } else { t };
        let verdict = if between > 0.0 {
            Verdict::LongWay
        } else {
            Verdict::Misses
        };
        (theta0 + std::f64::consts::TAU, verdict)
    } else {
        (theta0, Verdict::Misses)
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
        let cases: [([f64; 2], [f64; 2], bool); 4] = [
            ([2.0, 0.3], [-1.5, 0.4], false),
            ([2.0, -0.3], [-1.5, -0.4], false),
            ([0.3, -2.0], [0.2, 2.0], true),
            // the centre on the far side: the long way round
            ([-1.0, -2.0], [-1.2, 2.0], true),
        ];
        for (p, s, sided) in cases {
            let w = round(p, s, r, sided);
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
            let sense = if sided {
                (s[1] - p[1]).signum()
            } else {
                (p[0] * s[1] - p[1] * s[0]).signum()
            };
            let swept = (sense * (a2 - a1)).rem_euclid(std::f64::consts::TAU);
            let want = w.theta.rem_euclid(std::f64::consts::TAU);
            assert!((swept - want).abs() < 1e-12, "{swept} {want}");
        }
        assert_eq!(
            round([2.0, 0.0], [0.0, 2.0], r, false).verdict,
            Verdict::Misses
        );
        assert_eq!(
            round([0.3, 0.0], [0.0, 2.0], r, false).verdict,
            Verdict::Inside
        );
        assert_eq!(
            round([-1.0, 2.0], [-1.2, 2.5], r, true).verdict,
            Verdict::Misses
        );
    }
}
