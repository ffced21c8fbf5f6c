//! The length over an ellipsoid between two tangent points as OpenSim's
//! `WrapEllipsoid::CalcDistanceOnEllipsoid` walks it: a polyline of pieces of about
//! 1 mm (at most 499), whose inner points are rays in the path's plane, at even steps
//! of angle from a centre on the plane, pushed out to the surface.  Points closer than
//! 1 mm give the chord.  The polyline falls short of the plane's arc by about
//! `L dphi^2 / 24` (a few 1e-6 m on arm26); OpenSim's lengths include that shortfall,
//! so it is kept.  The number of pieces is decided on the values: where it changes
//! the length jumps (by the change in shortfall, about 1e-7 m or less).

use super::vec3::{add, cross, dot, norm, scale, sub, unit_or_zero, V};
use super::Jet;

/// OpenSim's piece length (`desiredSegLength`, m) and its most pieces.
const PIECE: f64 = 0.001;
const MAX_PIECES: usize = 499;

/// A walk from `r1` to `r2`: its length, and its first and last inner points (where
/// it has any: OpenSim's test for a half-ellipsoid's wrong-way wrap reads them).
pub struct Walk<T> {
    pub length: T,
    pub inner: Option<(V<T>, V<T>)>,
}

/// The walk from `r1` to `r2` over the ellipsoid of radii `a` (scaled by `factor`,
/// OpenSim's `3 / sum of radii`, which sets the pieces in metres) in the plane
/// `vs.x + vs4 = 0`; `far` goes the long way round the plane's section.
pub fn walk<T: Jet>(
    r1: V<T>,
    r2: V<T>,
    a: [f64; 3],
    factor: f64,
    vs: V<T>,
    vs4: T,
    far: bool,
) -> Walk<T> {
    let chord = norm(sub(r1, r2));
    let metres = chord.re() / factor;
    if metres < PIECE {
        return Walk {
            length: chord,
            inner: None,
        };
    }
    let pieces = ((metres / PIECE) as usize).clamp(1, MAX_PIECES);
    // the rays' centre: where the plane crosses the axis it is most nearly across
    let mut k = 0;
    for i in 1..3 {
        if vs[i].re().abs() > vs[k].re().abs() {
            k = i;
        }
    }
    let mut a0 = [T::from(0.0); 3];
    a0[k] = -vs4 / vs[k];
    let (ar1, ar2) = (unit_or_zero(sub(r1, a0)), unit_or_zero(sub(r2, a0)));
    let phi0 = dot(ar1, ar2).acos();
    let dphi = if far {
        (phi0 - std::f64::consts::TAU) / pieces as f64
    } else {
        phi0 / pieces as f64
    };
    let ay = cross(unit_or_zero(cross(ar1, ar2)), ar1);
    let f2: V<T> = [0, 1, 2].map(|i| a0[i] / a[i]);
    let cc = dot(f2, f2) - 1.0;
    let mut length = T::from(0.0);
    let mut last = r1;
    let mut first = None;
    for i in 1..pieces {
        let (s, c) = (dphi * i as f64).sin_cos();
        let ray = add(scale(ar1, c), scale(ay, s));
        // a0 + mu ray on the surface, the outer root
        let f1: V<T> = [0, 1, 2].map(|j| ray[j] / a[j]);
        let (aa, bb) = (dot(f1, f1), dot(f1, f2) * 2.0);
        let mu = (-bb + (bb * bb - aa * cc * 4.0).sqrt()) / (aa * 2.0);
        let x = add(a0, scale(ray, mu));
        length += norm(sub(x, last));
        first.get_or_insert(x);
        last = x;
    }
    length += norm(sub(r2, last));
    Walk {
        length,
        inner: first.map(|f| (f, last)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a circle of the plane through the centre the walk is the regular polygon's:
    /// `n 2 R sin(theta / 2n)`, each way round.
    #[test]
    fn on_a_great_circle_the_walk_is_a_regular_polygon() {
        let r = 0.7;
        let a = [r; 3];
        let factor = 3.0 / (3.0 * 0.02);
        let (t1, t2) = (0.3f64, 2.1f64);
        let r1 = [r * t1.cos(), r * t1.sin(), 0.0];
        let r2 = [r * t2.cos(), r * t2.sin(), 0.0];
        let vs = [0.0, 0.0, 1.0];
        for far in [false, true] {
            let w = walk(r1, r2, a, factor, vs, 0.0, far);
            let theta = if far {
                std::f64::consts::TAU - (t2 - t1)
            } else {
                t2 - t1
            };
            let chord = 2.0 * r * ((t2 - t1) / 2.0).sin();
            let n = ((chord / factor / PIECE) as usize).min(MAX_PIECES) as f64;
            let want = n * 2.0 * r * (theta / (2.0 * n)).sin();
            assert!(
                (w.length - want).abs() < 1e-13,
                "{far}: {} vs {want}",
                w.length
            );
            // the polyline's shortfall of the arc, about R theta^3 / (24 n^2)
            let short = r * theta - w.length;
            let est = r * theta.powi(3) / (24.0 * n * n);
            assert!(
                short > 0.0 && (short - est).abs() < 1e-3 * est,
                "{short} {est}"
            );
        }
    }
}
