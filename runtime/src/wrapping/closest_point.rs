//! The point of an ellipsoid (or an ellipse) closest to a given point, OpenSim's
//! `WrapEllipsoid::findClosestPoint` (after Eberly, Graphics Gems IV), with its special
//! cases for points on a coordinate plane.
//!
//! The closest point (of an ellipsoid, or in two components of an ellipse) is
//! `x_i = a_i^2 u_i / (t + a_i^2)` at the root of the secular
//! function `F(t) = sum (a_i u_i / (t + a_i^2))^2 - 1`, which is convex and decreasing
//! on `t > -min a_i^2` and has exactly one root there: Newton's method kept inside a
//! bracket finds it from any start (the fan's samples start from their neighbour's
//! root).  In a jet type the root is then refined by Newton steps (one per order of
//! derivative): from a converged root each step makes one more order of derivatives of
//! `t` exact (the implicit function theorem), so the closest point carries exact
//! derivatives with respect to whatever the point depends on.

use super::Jet;

/// OpenSim's `ROUNDOFF_ERROR`: a coordinate this close to zero is on its plane.
const ON_PLANE: f64 = 2e-13;

/// Newton steps in `f64` before giving up (OpenSim stops at 64, |f| < 1e-9 on its
/// polynomial; the root is polished past that here, to the last bits).
const MAX_STEPS: usize = 100;

/// The point of the ellipsoid `sum (x_i / a_i)^2 = 1` closest to `u`.  A point on a
/// coordinate plane reduces to the ellipse in that plane, the one with the smaller
/// radii where it is on several (OpenSim's rule); `plane` forces that reduction on
/// plane `k` (OpenSim's `specialCaseAxis`).
pub fn on_ellipsoid<T: Jet>(a: [f64; 3], u: [T; 3], plane: Option<usize>) -> [T; 3] {
    on_ellipsoid_from(a, u, plane, &mut Guess::default())
}

/// The multipliers of the points before, along a line of evenly spaced points: the
/// next one starts from their linear extrapolation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Guess {
    last: Option<f64>,
    before: Option<f64>,
}

impl Guess {
    fn start(&self) -> Option<f64> {
        match (self.last, self.before) {
            (Some(a), Some(b)) => Some(2.0 * a - b),
            (a, _) => a,
        }
    }
    fn push(&mut self, t: Option<f64>) {
        self.before = self.last;
        self.last = t;
    }
}

/// [`on_ellipsoid`] starting from `guess`, which it updates.
pub fn on_ellipsoid_from<T: Jet>(
    a: [f64; 3],
    u: [T; 3],
    plane: Option<usize>,
    guess: &mut Guess,
) -> [T; 3] {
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
        guess.push(None);
        return out;
    }
    let a2 = a.map(|x| x * x);
    let ur = u.map(|x| x.re());
    let t = secular_root(&ur, a2, guess.start());
    guess.push(Some(t));
    let mut tt = T::from(t);
    for _ in 0..T::NDERIV {
        let (f, fp) = secular(tt, &u, a2);
        tt -= f / fp;
    }
    [0, 1, 2].map(|i| u[i] * a2[i] / (tt + a2[i]))
}

/// The closest point to `y` (not on a coordinate plane: `None` there) and its Jacobian
/// `dx/dy`, in `f64`: `x_k = a_k^2 y_k / (t + a_k^2)` with `dt/dy` from `F(t, y) = 0`.
pub fn on_ellipsoid_with_jacobian(
    a: [f64; 3],
    y: [f64; 3],
    guess: &mut Guess,
) -> Option<([f64; 3], [[f64; 3]; 3])> {
    if y.iter().any(|v| v.abs() <= ON_PLANE) {
        return None;
    }
    let a2 = a.map(|x| x * x);
    let t = secular_root(&y, a2, guess.start());
    guess.push(Some(t));
    let r = a2.map(|v| 1.0 / (t + v));
    let x = [0, 1, 2].map(|k| a2[k] * y[k] * r[k]);
    // F_t = -2 sum a^2 y^2 r^3, F_y_j = 2 a_j^2 y_j r_j^2
    let ft: f64 = -2.0
        * (0..3)
            .map(|i| a2[i] * y[i] * y[i] * r[i].powi(3))
            .sum::<f64>();
    let dt: [f64; 3] = [0, 1, 2].map(|j| -2.0 * a2[j] * y[j] * r[j] * r[j] / ft);
    let jac = std::array::from_fn(|k| {
        std::array::from_fn(|j| {
            let diag = if k == j { a2[k] * r[k] } else { 0.0 };
            diag - a2[k] * y[k] * r[k] * r[k] * dt[j]
        })
    });
    Some((x, jac))
}

/// `F(t)` and `F'(t)` for the point `u` (`a2`: squared radii; three for an
/// ellipsoid, two for an ellipse).
fn secular<T: Jet, const N: usize>(t: T, u: &[T; N], a2: [f64; N]) -> (T, T) {
    let mut f = T::from(-1.0);
    let mut fp = T::from(0.0);
    for i in 0..N {
        let r = (t + a2[i]).recip();
        let k = u[i] * r;
        let k2 = k * k * a2[i];
        f += k2;
        fp -= k2 * r * 2.0;
    }
    (f, fp)
}

/// The root of `F` on `t > -min a2`: Newton's method from `start` (or OpenSim's guess),
/// falling back to bisection wherever a step leaves the bracket.
fn secular_root<const N: usize>(u: &[f64; N], a2: [f64; N], start: Option<f64>) -> f64 {
    let amin2 = a2.iter().copied().fold(f64::INFINITY, f64::min);
    let amax = a2.iter().copied().fold(0.0, f64::max).sqrt();
    let norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
    // F(hi) <= 0: every t + a_i^2 >= amax |u| >= a_i |u_i|
    let (mut lo, mut hi) = (-amin2, amax * norm);
    let inside = (0..N).map(|i| u[i] * u[i] / a2[i]).sum::<f64>() < 1.0;
    let mut t = start.unwrap_or(if inside { 0.0 } else { hi });
    if !(t > lo && t <= hi) {
        t = 0.5 * (lo + hi);
    }
    for _ in 0..MAX_STEPS {
        let (f, fp) = secular(t, u, a2);
        if f == 0.0 {
            return t;
        }
        if f > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let step = f / fp;
        // converged (before the bracket test: at the root, round-off may put the
        // step's end a hair outside the bracket)
        if step.abs() <= 4.0 * f64::EPSILON * (1.0 + t.abs()) {
            return t - step;
        }
        let mut next = t - step;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if hi - lo <= 4.0 * f64::EPSILON * (1.0 + t.abs()) {
            return next;
        }
        t = next;
    }
    t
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
    // the same secular root as the ellipsoid's, in two components
    let (uv, a2s) = ([u, v], [a2, b2]);
    let t = secular_root(&[u.re(), v.re()], a2s, None);
    let mut tt = T::from(t);
    for _ in 0..T::NDERIV {
        let (f, fp) = secular(tt, &uv, a2s);
        tt -= f / fp;
    }
    [u * a2 / (tt + a2), v * b2 / (tt + b2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closest point is on the ellipsoid, and the offset to it is along the
    /// surface's normal there (the two conditions that define it).
    #[test]
    fn closest_points_are_on_the_surface_along_its_normal() {
        let a = [1.4, 0.8, 0.8];
        for u in [
            [2.0f64, 0.3, -0.4],
            [0.3, 0.2, 0.1],
            [-0.5, 1.5, 0.7],
            [0.1, -0.2, 0.05],
        ] {
            let x = on_ellipsoid(a, u, None);
            let level: f64 = (0..3).map(|i| (x[i] / a[i]).powi(2)).sum();
            assert!((level - 1.0).abs() < 1e-13, "{u:?}: level {level}");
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
        }
    }

    /// Brute force: no point of a fine grid on the ellipse is closer.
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
            assert!(((x / a).powi(2) + (y / b).powi(2) - 1.0).abs() < 1e-12);
        }
    }
}
