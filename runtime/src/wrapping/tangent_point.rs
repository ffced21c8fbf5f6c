//! The tangent point from an end of a piece to an ellipsoid, within the path's plane,
//! as OpenSim's `WrapEllipsoid::calcTangentPoint` finds it: a damped Gauss–Newton
//! (Levenberg–Marquardt) iteration that stops at a sum of squared residuals of 1e-8.
//!
//! The unknowns are the point `r` and the offset `d` of the tangent plane
//! `n.x + d = 0`, `n = 2 r / a^2`; the residuals say that `r` is in the path's plane,
//! on the ellipsoid, on its tangent plane, and that the end `p` is on it too.  The
//! iteration stops short of the root (residuals of up to about 1e-4 in OpenSim's
//! scaled coordinates, so the point is slightly off the surface and off tangency);
//! those points are the ones OpenSim's path runs through, so they are followed here,
//! every step computed in `T` and every decision (how many steps, which damping) taken
//! on the values: the result is OpenSim's point, with the derivatives of the function
//! that iteration computes.

use super::vec3::{dot, sub, unit_or_zero, V};
use super::Jet;

/// OpenSim's stop: the sum of squared residuals (`ELLIPSOID_TINY`).
const TOLERANCE: f64 = 1e-8;
/// Its outer steps at most, and the trials of each inner search.
const MAX_STEPS: usize = 50;
const MAX_TRIALS: usize = 1000;

/// The tangent point from `p` (scaled coordinates; `on_surface`: `p` is within 1e-4 of
/// the surface's level, and is its own tangent point), starting from `start`, in the
/// plane `vs.x + vs4 = 0` of the ellipsoid of radii `a` centred at the origin.
pub fn tangent_point<T: Jet>(
    on_surface: bool,
    start: V<T>,
    p: V<T>,
    a: [f64; 3],
    vs: V<T>,
    vs4: T,
) -> V<T> {
    if on_surface {
        return p;
    }
    let inv2 = a.map(|x| 1.0 / (x * x));
    // the residuals in T for the step; their sum of squares on the values for the
    // decisions (the trials need no derivatives)
    let (pf, vsf, vs4f) = (p.map(|x| x.re()), vs.map(|x| x.re()), vs4.re());
    let ssq_of = |r: &V<T>, d: T| {
        residuals(&r.map(|x| x.re()), d.re(), pf, vsf, vs4f, inv2)
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
    };
    let mut r = start;
    let mut d = -(0..3).fold(T::from(0.0), |s, i| s + r[i] * r[i] * (2.0 * inv2[i]));
    let mut ssq = ssq_of(&r, d);
    let mut ssqo = ssq;
    let mut alpha = 0.01;
    let p_dir = unit_or_zero(p);
    for _ in 0..MAX_STEPS {
        if ssq <= TOLERANCE {
            break;
        }
        let e = residuals(&r, d, p, vs, vs4, inv2);
        // jac[k][m]: d e_m / d unknown_k (r_0, r_1, r_2, d)
        let mut jac = [[T::from(0.0); 4]; 4];
        for k in 0..3 {
            jac[k] = [
                vs[k],
                r[k] * (2.0 * inv2[k]),
                r[k] * (4.0 * inv2[k]),
                p[k] * (2.0 * inv2[k]),
            ];
        }
        jac[3] = [T::from(0.0), T::from(0.0), T::from(1.0), T::from(1.0)];
        // damped where the end is nearly in line with the centre
        let pcos = dot(unit_or_zero(sub(p, r)), p_dir);
        let damping = if pcos.re() > 0.1 {
            -pcos.powi(100) + 1.0
        } else {
            T::from(1.0)
        };
        let v: [T; 4] =
            std::array::from_fn(|k| -(0..4).fold(T::from(0.0), |s, m| s + jac[k][m] * e[m]));
        let mut normal: [[T; 4]; 4] = std::array::from_fn(|k| {
            std::array::from_fn(|j| (0..4).fold(T::from(0.0), |s, m| s + jac[k][m] * jac[j][m]))
        });
        let diag: [T; 4] = std::array::from_fn(|k| normal[k][k]);
        // raise the damping until a step (each one added to the last) does not worsen
        let mut step = [T::from(0.0); 4];
        let mut trials = 0;
        while ssq >= ssqo && trials < MAX_TRIALS {
            for k in 0..4 {
                normal[k][k] = diag[k] * (1.0 + alpha);
            }
            step = solve4(normal, v).map(|x| x * damping / 16.0);
            add_step(&mut r, &mut d, &step, 1.0);
            ssqo = ssq;
            ssq = ssq_of(&r, d);
            alpha *= 4.0;
            trials += 1;
        }
        alpha /= 8.0;
        // then go on along it, doubling, while that improves; one doubling back
        let mut factor = 0.5;
        trials = 0;
        while ssq <= ssqo && trials < MAX_TRIALS {
            factor *= 2.0;
            add_step(&mut r, &mut d, &step, factor);
            ssqo = ssq;
            ssq = ssq_of(&r, d);
            trials += 1;
        }
        add_step(&mut r, &mut d, &step, -factor);
        ssq = ssq_of(&r, d);
        ssqo = ssq;
    }
    r
}

/// The four residuals at `(r, d)`: `r` in the path's plane `vs.x + vs4 = 0`, on the
/// ellipsoid, on the tangent plane `n.x + d = 0` (`n = 2 r / a^2`), and `p` on it too.
fn residuals<S: Jet>(r: &V<S>, d: S, p: V<S>, vs: V<S>, vs4: S, inv2: [f64; 3]) -> [S; 4] {
    let n: V<S> = [0, 1, 2].map(|i| r[i] * (2.0 * inv2[i]));
    let level = (0..3).fold(S::from(-1.0), |s, i| s + r[i] * r[i] * inv2[i]);
    [dot(vs, *r) + vs4, level, dot(n, *r) + d, dot(n, p) + d]
}

fn add_step<T: Jet>(r: &mut V<T>, d: &mut T, step: &[T; 4], factor: f64) {
    for k in 0..3 {
        r[k] += step[k] * factor;
    }
    *d += step[3] * factor;
}

/// `m x = b` by Gaussian elimination with partial pivoting (on the values).
fn solve4<T: Jet>(mut m: [[T; 4]; 4], mut b: [T; 4]) -> [T; 4] {
    for col in 0..4 {
        let pivot = (col..4)
            .max_by(|&i, &j| m[i][col].re().abs().total_cmp(&m[j][col].re().abs()))
            .expect("rows");
        m.swap(col, pivot);
        b.swap(col, pivot);
        let top = m[col];
        for row in col + 1..4 {
            let f = m[row][col] / top[col];
            for (x, t) in m[row][col..].iter_mut().zip(&top[col..]) {
                *x -= *t * f;
            }
            let sub = b[col] * f;
            b[row] -= sub;
        }
    }
    let mut x = [T::from(0.0); 4];
    for row in (0..4).rev() {
        let mut s = b[row];
        for k in row + 1..4 {
            s -= m[row][k] * x[k];
        }
        x[row] = s / m[row][row];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The solve against a known system, and the iteration's point within its
    /// tolerance of the plane, the surface and tangency.
    #[test]
    fn the_point_is_tangent_within_the_iterations_tolerance() {
        let m = [
            [4.0, 1.0, 0.5, 0.0],
            [1.0, 3.0, 0.2, 0.1],
            [0.5, 0.2, 2.0, 1.0],
            [0.0, 0.1, 1.0, 1.0],
        ];
        let x = [0.3, -1.2, 0.7, 2.0];
        let b: [f64; 4] = std::array::from_fn(|i| (0..4).map(|j| m[i][j] * x[j]).sum());
        let y = solve4(m, b);
        for i in 0..4 {
            assert!((x[i] - y[i]).abs() < 1e-14);
        }
        let a = [1.3, 0.9, 0.8];
        // the plane z = 0.1 x - 0.05: vs = unit(-0.1, 0, 1), vs4 = 0.05 / |.|
        let k = (1.0f64 + 0.01).sqrt();
        let vs = [-0.1 / k, 0.0, 1.0 / k];
        let vs4 = 0.05 / k;
        let p = [2.0, 0.6, 0.15];
        let start = [0.2, 0.88, -0.03];
        let r = tangent_point(false, start, p, a, vs, vs4);
        let plane = vs[0] * r[0] + vs[1] * r[1] + vs[2] * r[2] + vs4;
        let level: f64 = (0..3).map(|i| (r[i] / a[i]).powi(2)).sum::<f64>() - 1.0;
        // tangency: the offset to p is in the tangent plane, n.(p - r) = 0
        let n = [0, 1, 2].map(|i| 2.0 * r[i] / (a[i] * a[i]));
        let tangency = (0..3).map(|i| n[i] * (p[i] - r[i])).sum::<f64>();
        // the four residuals' squares sum to at most 1e-8 (with the best d, the last
        // two are each half the tangency): each within 1e-4
        let ssq = plane * plane + level * level + 0.5 * tangency * tangency;
        assert!(ssq <= 1e-8, "{plane} {level} {tangency}");
        // and not the other tangent point, nor the start
        assert!(r[1] > 0.5, "{r:?}");
    }
}
