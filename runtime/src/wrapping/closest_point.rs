//! The point of an ellipsoid (or an ellipse) closest to a given point, as OpenSim's
//! `WrapEllipsoid::findClosestPoint` computes it (after Eberly, Graphics Gems IV),
//! with its special cases for points on a coordinate plane.
//!
//! The closest point is `x_i = a_i^2 u_i / (t + a_i^2)` at the root `t` of the secular
//! equation `sum (a_i u_i / (t + a_i^2))^2 = 1`.  OpenSim clears its denominators,
//! `f(t) = prod P_i^2 - sum_i a_i^2 u_i^2 prod_{j != i} P_j^2` with `P_i = t + a_i^2`,
//! and runs Newton's method on that polynomial from `t = 0` (a point inside) or
//! `max a |u|` (outside), stopping as soon as `|f| < 1e-9`, at most 64 steps.  That
//! stop leaves the point off the surface by `|f| / prod P_i^2` (in OpenSim's scaled
//! coordinates, a radius about one: below 1e-9 for points outside, up to 1e-7 or so
//! for points well inside, where the `P_i` are small).  The same truncated iteration is
//! run here, in `T` throughout, so the point is OpenSim's and its derivatives are those
//! of the function OpenSim computes (the number of steps is decided on the values: a
//! piecewise smooth function).

use super::Jet;

/// OpenSim's `ROUNDOFF_ERROR`: a coordinate this close to zero is on its plane.
const ON_PLANE: f64 = 2e-13;

/// OpenSim's Newton steps at most, and its stop on the cleared polynomial.
const MAX_STEPS: usize = 64;
const F_TOL: f64 = 1e-9;

/// The point of the ellipsoid `sum (x_i / a_i)^2 = 1` closest to `u`.  A point on a
/// coordinate plane reduces to the ellipse in that plane, the one with the smaller
/// radii where it is on several (OpenSim's rule); `plane` forces that reduction on
/// plane `k` (OpenSim's `specialCaseAxis`).
pub fn on_ellipsoid<T: Jet>(a: [f64; 3], u: [T; 3], plane: Option<usize>) -> [T; 3] {
    let plane = plane.or_else(|| {
        (0..3)
            .filter(|&i| u[i].re().abs() <= ON_PLANE)
            .min_by(|&i, &j| others(a, i).total_cmp(&others(a, j)))
    });
    if let Some(k) = plane {
        let (i, j) = match k {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        let [x, y] = on_ellipse(a[i], a[j], u[i], u[j]);
        let mut out = u;
        out[i] = x;
        out[j] = y;
        return out;
    }
    let a2 = a.map(|x| x * x);
    let c = [0, 1, 2].map(|i| u[i] * u[i] * a2[i]);
    // f and f' of the cleared secular equation in three components
    let poly = |t: T| {
        let (p, q, r) = (t + a2[0], t + a2[1], t + a2[2]);
        let (p2, q2, r2) = (p * p, q * q, r * r);
        let f = p2 * q2 * r2 - c[0] * q2 * r2 - c[1] * p2 * r2 - c[2] * p2 * q2;
        let (pq, pr, qr) = (p * q, p * r, q * r);
        let fp = (pq * r * (qr + pr + pq)
            - c[0] * qr * (q + r)
            - c[1] * pr * (p + r)
            - c[2] * pq * (p + q))
            * 2.0;
        (f, fp)
    };
    let t = truncated_newton(&u, a, poly);
    [0, 1, 2].map(|i| u[i] * a2[i] / (t + a2[i]))
}

/// OpenSim's Newton iteration on a cleared secular polynomial `poly` (`f`, `f'`) for
/// the point `u` of an ellipsoid or ellipse of radii `a`: its start, its stop (tested
/// before each step) and its limit.  Without convergence OpenSim's ellipse keeps the
/// `t` before the last step (its ellipsoid leaves the output unset; the same `t` is
/// used for both here).
fn truncated_newton<T: Jet, const N: usize>(
    u: &[T; N],
    a: [f64; N],
    poly: impl Fn(T) -> (T, T),
) -> T {
    let inside = (0..N).map(|i| (u[i].re() / a[i]).powi(2)).sum::<f64>() < 1.0;
    let mut t = if inside {
        T::from(0.0)
    } else {
        let amax = a.iter().copied().fold(0.0, f64::max);
        (0..N).fold(T::from(0.0), |s, i| s + u[i] * u[i]).sqrt() * amax
    };
    let mut before = t;
    for _ in 0..MAX_STEPS {
        let (f, fp) = poly(t);
        if f.re().abs() < F_TOL {
            return t;
        }
        before = t;
        t -= f / fp;
    }
    before
}

/// The sum of the radii other than `i` (OpenSim picks the narrowest cross-section).
fn others(a: [f64; 3], i: usize) -> f64 {
    a.iter().sum::<f64>() - a[i]
}

/// The point of the ellipse `(x/a)^2 + (y/b)^2 = 1` closest to `(u, v)`
/// (OpenSim's `closestPointToEllipse`, with its cases for points on an axis).
pub fn on_ellipse<T: Jet>(a: f64, b: f64, u: T, v: T) -> [T; 2] {
    let (a2, b2) = (a * a, b * b);
    let near_x = u.re().abs() <= ON_PLANE;
    let near_y = v.re().abs() <= ON_PLANE;
    if near_x && near_y {
        return if a < b {
            [T::from(if u.re() < 0.0 { -a } else { a }), v]
        } else {
            [u, T::from(if v.re() < 0.0 { -b } else { b })]
        };
    }
    if near_x {
        if a >= b || v.re().abs() >= b - a2 / b {
            return [u, T::from(if v.re() >= 0.0 { b } else { -b })];
        }
        let y = v * (b2 / (b2 - a2));
        let r = y / b;
        return [(T::from(1.0) - r * r).abs().sqrt() * a, y];
    }
    if near_y {
        if b >= a || u.re().abs() >= a - b2 / a {
            return [T::from(if u.re() >= 0.0 { a } else { -a }), v];
        }
        let x = u * (a2 / (a2 - b2));
        let r = x / a;
        return [x, (T::from(1.0) - r * r).abs().sqrt() * b];
    }
    // the same iteration in two components
    let (cu, cv) = (u * u * a2, v * v * b2);
    let poly = |t: T| {
        let (p, q) = (t + a2, t + b2);
        let (p2, q2) = (p * p, q * q);
        let f = p2 * q2 - cu * q2 - cv * p2;
        let fp = (p * q * (p + q) - cu * q - cv * p) * 2.0;
        (f, fp)
    };
    let t = truncated_newton(&[u, v], [a, b], poly);
    [u * a2 / (t + a2), v * b2 / (t + b2)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Const, U1};
    use num_dual::{Derivative, DualSVec64};

    /// The multiplier `t` behind a point `x = a^2 u / (t + a^2)` off the planes, and
    /// how far the point is from the surface, times `prod (t + a^2)^2`: OpenSim's
    /// polynomial `|f|`, which its stop holds below 1e-9.
    fn cleared_level<const N: usize>(a: [f64; N], u: [f64; N], x: [f64; N]) -> f64 {
        let t = a[0] * a[0] * u[0] / x[0] - a[0] * a[0];
        let level: f64 = (0..N).map(|i| (x[i] / a[i]).powi(2)).sum();
        let prod: f64 = (0..N).map(|i| (t + a[i] * a[i]).powi(2)).product();
        (level - 1.0).abs() * prod
    }

    /// The closest point is the truncated iteration's: off the surface by no more
    /// than its stop allows (`|f| < 1e-9`; inside, where `t + a^2` is small, that is
    /// far from the surface: 2e-7 for the second point), the offset to it along the
    /// surface's normal there, and its derivatives those of the iteration (against
    /// central differences, at points whose iteration count is the same nearby).
    #[test]
    fn closest_points_are_the_truncated_newtons() {
        let a = [1.4, 0.8, 0.8];
        for u in [
            [2.0f64, 0.3, -0.4],
            [0.3, 0.2, 0.1],
            [-0.5, 1.5, 0.7],
            [0.1, -0.2, 0.05],
        ] {
            let x = on_ellipsoid(a, u, None);
            let f = cleared_level(a, u, x);
            assert!(f < 1e-9, "{u:?}: |f| {f}");
            let n = [0, 1, 2].map(|i| x[i] / (a[i] * a[i]));
            let d = [0, 1, 2].map(|i| u[i] - x[i]);
            let cross = [
                n[1] * d[2] - n[2] * d[1],
                n[2] * d[0] - n[0] * d[2],
                n[0] * d[1] - n[1] * d[0],
            ];
            let scale = (d.iter().map(|x| x * x).sum::<f64>()
                * n.iter().map(|x| x * x).sum::<f64>())
            .sqrt();
            for c in cross {
                assert!(
                    c.abs() <= 1e-12 * scale.max(1e-300),
                    "{u:?}: not along the normal"
                );
            }
            let ud: [DualSVec64<3>; 3] = std::array::from_fn(|k| {
                let mut v = DualSVec64::from_re(u[k]);
                v.eps = Derivative::derivative_generic(Const::<3>, U1, k);
                v
            });
            let xd = on_ellipsoid(a, ud, None);
            let h = 1e-6;
            for j in 0..3 {
                let (mut up, mut down) = (u, u);
                up[j] += h;
                down[j] -= h;
                let (xu, xl) = (on_ellipsoid(a, up, None), on_ellipsoid(a, down, None));
                for k in 0..3 {
                    assert!((xd[k].re - x[k]).abs() < 1e-15);
                    let fd = (xu[k] - xl[k]) / (2.0 * h);
                    let an = xd[k].eps.unwrap_generic(Const::<3>, U1)[j];
                    assert!((an - fd).abs() < 1e-7, "{u:?}: dx{k}/du{j} {an} vs {fd}");
                }
            }
        }
    }

    /// Brute force: no point of a fine grid on the ellipse is closer (to within the
    /// iteration's stop), and off the axes the point is within that stop of the curve.
    #[test]
    fn closest_point_of_an_ellipse_beats_a_fine_sampling() {
        let (a, b) = (1.3, 0.7);
        for (u, v) in [
            (2.0f64, 1.0f64),
            (0.4, 0.2),
            (-0.1, 0.5),
            (1e-14, 0.3),
            (0.5, 0.0),
        ] {
            let [x, y] = on_ellipse(a, b, u, v);
            let d = ((x - u).powi(2) + (y - v).powi(2)).sqrt();
            let best = (0..200_000)
                .map(|k| {
                    let th = k as f64 * std::f64::consts::TAU / 200_000.0;
                    ((a * th.cos() - u).powi(2) + (b * th.sin() - v).powi(2)).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d <= best + 1e-9, "({u}, {v}): {d} > {best}");
            let level = (x / a).powi(2) + (y / b).powi(2) - 1.0;
            if u.abs() > ON_PLANE && v.abs() > ON_PLANE {
                assert!(cleared_level([a, b], [u, v], [x, y]) < 1e-9, "({u}, {v})");
            } else {
                // the cases on an axis are in closed form
                assert!(level.abs() < 1e-12, "({u}, {v}): {level}");
            }
        }
    }
}
