//! A path piece wrapped over an ellipsoid, as OpenSim's `WrapEllipsoid::wrapLine`
//! chooses it (Peter Loan's method, OpenSim 4, Apache 2.0; the same decisions are
//! made here, on our own code): the path lies in the plane through its two ends and a
//! point `c1` of the ellipsoid found from the points of the surface nearest the
//! straight line (the "fan", blended with the "Frans" cross-section for lines nearly
//! along an axis), and in that plane it is the shortest path round the ellipse the
//! plane cuts: tangent, arc, tangent.
//!
//! Where OpenSim walks the arc as a polyline of 1 mm pieces and finds the tangent
//! points by an iteration, here both are exact (the ellipse is mapped to the unit
//! circle, where tangent points are in closed form, and the arc's length is a
//! Gauss–Legendre integral); the lengths agree to about 5e-6 m on arm26, the
//! polyline's shortfall.  OpenSim's plane is kept rather than the geodesic (which
//! differs by about 3e-4 m) so that models transcribed from it keep its lengths.
//!
//! Everything is generic over a [`DualNum`], so the length comes with its exact first
//! and second derivatives with respect to the two points (the branches are taken on
//! the values).

use super::circle::Verdict;
use super::closest_point::{on_ellipsoid, on_ellipsoid_from, on_ellipsoid_with_jacobian, Guess};
use super::vec3::{add, cross, dot, norm, scale, sub, unit, V};
use super::{Jet, Over};
use gauss_quad::legendre::GaussLegendre;
use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual2SVec64, DualSVec64};
use std::sync::OnceLock;

/// 100% fan below this (OpenSim's `MU_BLEND_MIN`: above cos 45°).
const MU_BLEND_MIN: f64 = 0.7073;
/// 100% Frans above this (`MU_BLEND_MAX`).
const MU_BLEND_MAX: f64 = 0.9;
/// The fan's samples of the line inside the ellipsoid (`NUM_FAN_SAMPLES`).
const FAN_SAMPLES: usize = 300;
/// The ends of the line where the Frans point fades out (`SV_BOUNDARY_BLEND`).
const SV_BOUNDARY_BLEND: f64 = 0.3;
/// Gauss–Legendre rules for the arc by the ellipsoid's largest ratio of radii (which
/// bounds its sections'): the arc's integrand is analytic, and these take a section's
/// arc of up to 1.2 turns to within 1e-13 relative (1.3: 2e-15 with 24 nodes; 1.8: 1e-13
/// with 32; 3: 4e-12 with 48); a rule chosen by the ellipsoid, never by the state, so
/// the length has no jumps.
const ARC_RULES: [(f64, usize); 4] = [(1.3, 24), (1.8, 32), (3.0, 48), (f64::INFINITY, 96)];

/// An ellipsoid at the origin of its frame along its axes, the half it keeps the path
/// on (OpenSim's `quadrant`: axis and sign), if any, and how the path's plane is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    pub radii: [f64; 3],
    pub side: Option<(usize, f64)>,
    pub method: Method,
}

/// How the point that sets the path's plane is found (OpenSim's `PathWrap` methods).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// the fan, blended with the cross-section's point for lines nearly along an axis
    #[default]
    Hybrid,
    /// the surface's point nearest the chord's middle
    Midpoint,
    /// the cross-section's point of the axis the line is most nearly along
    Axial,
}

impl Method {
    /// The number that stands for the method among a jet's arguments.
    pub const fn code(self) -> f64 {
        match self {
            Method::Hybrid => 0.0,
            Method::Midpoint => 1.0,
            Method::Axial => 2.0,
        }
    }
    pub fn from_code(c: f64) -> Method {
        if c == 1.0 {
            Method::Midpoint
        } else if c == 2.0 {
            Method::Axial
        } else {
            Method::Hybrid
        }
    }
}

/// The piece's length and OpenSim's verdict on it.
#[derive(Clone, Copy, Debug)]
pub struct Wrap<T> {
    /// the wrapped length where it wraps, else the straight one
    pub length: T,
    /// the straight line cuts the ellipsoid, so the piece wraps (`mandatoryWrap`)
    pub wraps: bool,
    /// both ends are outside the ellipsoid (else the piece is straight)
    pub outside: bool,
}

impl Ellipsoid {
    /// The piece from `p1` to `p2` (points in the ellipsoid's frame).
    pub fn wrap<T: Jet>(&self, p1: V<T>, p2: V<T>) -> Wrap<T> {
        match self.cut(p1, p2) {
            Ok(w) => Wrap {
                length: w.total,
                wraps: true,
                outside: true,
            },
            Err(verdict) => Wrap {
                length: norm(sub(p1, p2)),
                wraps: false,
                outside: verdict != Verdict::Inside,
            },
        }
    }

    /// The piece from `p1` to `p2` with its tangent points, for a path over several
    /// surfaces (OpenSim's verdict: an end inside, the line misses, or it cuts).
    pub fn over<T: Jet>(&self, p1: V<T>, p2: V<T>) -> Over<T> {
        match self.cut(p1, p2) {
            Ok(w) => Over {
                verdict: Verdict::Cuts,
                r1: w.t1,
                r2: w.t2,
                arc: w.arc,
            },
            Err(verdict) => Over {
                verdict,
                r1: p1,
                r2: p2,
                arc: T::from(0.0),
            },
        }
    }

    /// The wrapped piece where the straight line cuts the ellipsoid, else why not.
    fn cut<T: Jet>(&self, p1: V<T>, p2: V<T>) -> Result<Planar<T>, Verdict> {
        // OpenSim works in coordinates scaled to a mean radius of one
        let f = 3.0 / self.radii.iter().sum::<f64>();
        let a = self.radii.map(|r| r * f);
        let (p1, p2) = (p1.map(|x| x * f), p2.map(|x| x * f));
        let level = |p: V<T>| (0..3).map(|i| (p[i].re() / a[i]).powi(2)).sum::<f64>() - 1.0;
        let (p1e, p2e) = (level(p1), level(p2));
        if p1e < -1e-4 || p2e < -1e-4 {
            return Err(Verdict::Inside);
        }
        // the two ends in line with the centre
        let along = dot(unit(p1), unit(p2)).re() - 1.0;
        if along.abs() < 1e-4 {
            return Err(Verdict::Misses);
        }
        // where the line meets the ellipsoid: p2 + l (p1 - p2), l in (0, 1)
        let p1p2 = sub(p1, p2);
        let f1: V<T> = [0, 1, 2].map(|i| p1p2[i] / a[i]);
        let f2: V<T> = [0, 1, 2].map(|i| p2[i] / a[i]);
        let (aa, bb, cc) = (dot(f1, f1), dot(f1, f2) * 2.0, dot(f2, f2) - 1.0);
        let disc = bb * bb - aa * cc * 4.0;
        if disc.re() < 0.0 {
            return Err(Verdict::Misses);
        }
        let l1 = (-bb + disc.sqrt()) / (aa * 2.0);
        let l2 = (-bb - disc.sqrt()) / (aa * 2.0);
        let inside = |l: T| 0.0 < l.re() && l.re() < 1.0;
        if !inside(l1) || !inside(l2) {
            return Err(Verdict::Misses);
        }
        let r1 = add(p2, scale(p1p2, l1));
        let r2 = add(p2, scale(p1p2, l2));
        let c1 = self.plane_point(a, p1p2, r1, sub(r2, r1));
        let w = planar_wrap(a, p1, p2, c1, p1e.abs() < 1e-4, p2e.abs() < 1e-4);
        // back to the ellipsoid's size
        let g = 1.0 / f;
        Ok(Planar {
            total: w.total * g,
            arc: w.arc * g,
            t1: w.t1.map(|x| x * g),
            t2: w.t2.map(|x| x * g),
        })
    }

    /// OpenSim's point `c1` of the ellipsoid that, with the two ends, sets the plane of
    /// the path (by the ellipsoid's method): the chord `r1 -> r2` inside the ellipsoid
    /// is `r12`.
    fn plane_point<T: Jet>(&self, a: [f64; 3], p1p2: V<T>, r1: V<T>, r12: V<T>) -> V<T> {
        // (1) Frans: the axis the line is most nearly along, and the line's crossing of
        // the plane across it, whose nearest point is in that cross-section's ellipse
        let dir = unit(p1p2);
        let mut best = 0;
        for i in 1..3 {
            if dir[i].re().abs() > dir[best].re().abs() {
                best = i;
            }
        }
        let mut mu = dir[best].abs();
        let mut fan_weight: Option<T> = None;
        let c1 = match self.method {
            Method::Hybrid => self.hybrid(a, r1, r12, best, &mut mu, &mut fan_weight),
            Method::Axial => {
                let t = -r1[best] / r12[best];
                on_ellipsoid(a, add(r1, scale(r12, t)), Some(best))
            }
            Method::Midpoint => on_ellipsoid(a, add(r1, scale(r12, T::from(0.5))), None),
        };
        self.keep_side(a, c1, mu, fan_weight)
    }

    /// The hybrid method's point (which also sets the fan's weight, for the side).
    fn hybrid<T: Jet>(
        &self,
        a: [f64; 3],
        r1: V<T>,
        r12: V<T>,
        best: usize,
        mu: &mut T,
        fan_weight: &mut Option<T>,
    ) -> V<T> {
        let t = -r1[best] / r12[best];
        let sv = add(r1, scale(r12, t));
        let frans = on_ellipsoid(a, sv, Some(best));
        let mut mu_b = *mu;
        if mu_b.re() > MU_BLEND_MIN {
            // fade the Frans point out where it leaves the chord
            let tr = t.re();
            let s = if !(0.0..=1.0).contains(&tr) {
                T::from(0.0)
            } else if tr < SV_BOUNDARY_BLEND {
                t / SV_BOUNDARY_BLEND
            } else if tr > 1.0 - SV_BOUNDARY_BLEND {
                (-t + 1.0) / SV_BOUNDARY_BLEND
            } else {
                T::from(1.0)
            };
            if s.re() < 1.0 {
                mu_b = (mu_b - MU_BLEND_MIN) * s + MU_BLEND_MIN;
            }
        }
        let mut c1 = frans;
        if mu_b.re() < MU_BLEND_MAX {
            // (2) the fan: the mean direction from the chord to the surface
            let sum = if T::NDERIV == 1 {
                fan_linear(a, r1, r12)
            } else if T::NDERIV == 2 {
                fan_quadratic(a, r1, r12)
            } else {
                fan(a, r1, r12)
            };
            let mid = add(r1, scale(r12, T::from(0.5)));
            let towards = on_ellipsoid(a, add(mid, unit(sum)), None);
            if mu_b.re() <= MU_BLEND_MIN {
                c1 = towards;
                *fan_weight = Some(T::from(1.0));
            } else {
                let tt = (mu_b - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
                let blend = add(scale(frans, tt), scale(towards, -tt + 1.0));
                c1 = on_ellipsoid(a, blend, None);
                *fan_weight = Some(-tt + 1.0);
            }
        }
        *mu = mu_b;
        c1
    }

    /// A half-ellipsoid: a point on the wrong side is reflected, and moved towards the
    /// dividing plane as far as the fan has weight (`mu`: how nearly the line is along
    /// its axis, which sets the weight where the method has no fan).
    fn keep_side<T: Jet>(&self, a: [f64; 3], mut c1: V<T>, mu: T, fan_weight: Option<T>) -> V<T> {
        if let Some((k, sign)) = self.side {
            let on = if c1[k].re() >= 0.0 { 1.0 } else { -1.0 };
            if on != sign {
                c1[k] = -c1[k];
                let w = fan_weight
                    .unwrap_or_else(|| -(mu - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN) + 1.0);
                let w = if w.re() > 1.0 { T::from(1.0) } else { w };
                if w.re() > 0.0 {
                    c1[k] = c1[k] * (-w + 1.0);
                    c1 = on_ellipsoid(a, c1, None);
                }
            }
        }
        c1
    }
}

/// The fan's sum of unit vectors from the chord `r1 + s r12` (its 298 inner samples) to
/// the surface, in `T` throughout.
fn fan<T: Jet>(a: [f64; 3], r1: V<T>, r12: V<T>) -> V<T> {
    let mut sum = [T::from(0.0); 3];
    // each sample's root starts from its neighbours'
    let mut guess = Guess::default();
    for i in 1..FAN_SAMPLES - 1 {
        let x = add(r1, scale(r12, T::from(i as f64 / FAN_SAMPLES as f64)));
        sum = add(sum, unit(sub(on_ellipsoid_from(a, x, None, &mut guess), x)));
    }
    sum
}

/// [`fan`] to first order: each sample's value and Jacobian in `f64` (a dual number per sample would
/// carry the six derivatives through every operation), summed, then applied to the
/// chord's derivatives once.
fn fan_linear<T: Jet>(a: [f64; 3], r1: V<T>, r12: V<T>) -> V<T> {
    let (r1f, r12f) = (r1.map(|v| v.re()), r12.map(|v| v.re()));
    let mut sum = [0.0; 3];
    // d sum / d r1 and d sum / d r12
    let (mut d1, mut d12) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
    let mut guess = Guess::default();
    for i in 1..FAN_SAMPLES - 1 {
        let s = i as f64 / FAN_SAMPLES as f64;
        let y: [f64; 3] = std::array::from_fn(|k| r1f[k] + s * r12f[k]);
        let (u, ju) = match on_ellipsoid_with_jacobian(a, y, &mut guess) {
            Some((x, jx)) => {
                // u = d / |d|, d = x - y: du = (I - u u^T) / |d| (dx/dy - I) dy
                let d: [f64; 3] = std::array::from_fn(|k| x[k] - y[k]);
                let n = d.iter().map(|v| v * v).sum::<f64>().sqrt();
                let u = d.map(|v| v / n);
                let ju: [[f64; 3]; 3] = std::array::from_fn(|k| {
                    std::array::from_fn(|j| {
                        (0..3)
                            .map(|m| {
                                let p = if k == m { 1.0 } else { 0.0 } - u[k] * u[m];
                                p * (jx[m][j] - if m == j { 1.0 } else { 0.0 })
                            })
                            .sum::<f64>()
                            / n
                    })
                });
                (u, ju)
            }
            None => {
                // on a coordinate plane (OpenSim's special case): by dual numbers
                let yd: [DualSVec64<3>; 3] = std::array::from_fn(|k| {
                    let mut v = DualSVec64::from_re(y[k]);
                    v.eps = Derivative::derivative_generic(Const::<3>, U1, k);
                    v
                });
                let u = unit(sub(on_ellipsoid_from(a, yd, None, &mut guess), yd));
                let ju = std::array::from_fn(|k| {
                    let g = u[k].eps.unwrap_generic(Const::<3>, U1);
                    [g[0], g[1], g[2]]
                });
                (u.map(|v| v.re), ju)
            }
        };
        for k in 0..3 {
            sum[k] += u[k];
            for j in 0..3 {
                d1[k][j] += ju[k][j];
                d12[k][j] += s * ju[k][j];
            }
        }
    }
    // the value plus the chord's variations (each less its value) through the sums
    let dr1 = r1.map(|v| v - v.re());
    let dr12 = r12.map(|v| v - v.re());
    std::array::from_fn(|k| {
        let mut out = T::from(sum[k]);
        for j in 0..3 {
            out += dr1[j] * d1[k][j] + dr12[j] * d12[k][j];
        }
        out
    })
}

/// The fan's sum to second order: each sample's value, gradient and Hessian with
/// respect to its point (dual numbers in three directions), summed with the weights of
/// `x = r1 + s r12`, then the sum's Taylor polynomial evaluated in `T` (whose arithmetic
/// makes it exact to second order, the chain rule included).
fn fan_quadratic<T: Jet>(a: [f64; 3], r1: V<T>, r12: V<T>) -> V<T> {
    let (r1f, r12f) = (r1.map(|v| v.re()), r12.map(|v| v.re()));
    let mut sum = [0.0; 3];
    // per component: gradients in r1 and r12, Hessian blocks (r1 r1, r1 r12, r12 r12)
    let mut g = [[[0.0; 3]; 3]; 2];
    let mut h = [[[[0.0; 3]; 3]; 3]; 3];
    let mut guess = Guess::default();
    for i in 1..FAN_SAMPLES - 1 {
        let s = i as f64 / FAN_SAMPLES as f64;
        let y: [Dual2SVec64<3>; 3] = std::array::from_fn(|k| {
            let mut v = Dual2SVec64::from_re(r1f[k] + s * r12f[k]);
            v.v1 = Derivative::derivative_generic(U1, Const::<3>, k);
            v
        });
        let u = unit(sub(on_ellipsoid_from(a, y, None, &mut guess), y));
        let w = [1.0, s, s * s];
        for k in 0..3 {
            sum[k] += u[k].re;
            let gk = u[k].v1.unwrap_generic(U1, Const::<3>);
            let hk = u[k].v2.unwrap_generic(Const::<3>, Const::<3>);
            for j in 0..3 {
                g[0][k][j] += gk[j];
                g[1][k][j] += s * gk[j];
                for m in 0..3 {
                    for b in 0..3 {
                        h[b][k][j][m] += w[b] * hk[(j, m)];
                    }
                }
            }
        }
    }
    let dr1 = r1.map(|v| v - v.re());
    let dr12 = r12.map(|v| v - v.re());
    std::array::from_fn(|k| {
        let mut out = T::from(sum[k]);
        for j in 0..3 {
            out += dr1[j] * g[0][k][j] + dr12[j] * g[1][k][j];
            for m in 0..3 {
                out += dr1[j] * dr1[m] * (0.5 * h[0][k][j][m])
                    + dr1[j] * dr12[m] * h[1][k][j][m]
                    + dr12[j] * dr12[m] * (0.5 * h[2][k][j][m]);
            }
        }
        out
    })
}

/// The shortest path from `p1` to `p2` round the ellipse that the plane through them
/// and `c1` cuts from the ellipsoid `a`, passing on `c1`'s side of the line `p1 p2`.
/// An end on the surface (`on1`, `on2`) is its own tangent point.
fn planar_wrap<T: Jet>(
    a: [f64; 3],
    p1: V<T>,
    p2: V<T>,
    c1: V<T>,
    on1: bool,
    on2: bool,
) -> Planar<T> {
    // the plane's orthonormal axes, from p1
    let e1 = unit(sub(p1, p2));
    let n = unit(cross(sub(p1, p2), sub(p1, c1)));
    let e2 = cross(n, e1);
    let inv2 = a.map(|r| 1.0 / (r * r));
    let q = |u: V<T>, v: V<T>| (0..3).fold(T::from(0.0), |acc, i| acc + u[i] * v[i] * inv2[i]);
    // the section |X|_A = 1 of X = p1 + s e1 + r e2: z^T Q z + 2 b.z + c = 0
    let (q11, q12, q22) = (q(e1, e1), q(e1, e2), q(e2, e2));
    let (b1, b2, c) = (q(e1, p1), q(e2, p1), q(p1, p1) - 1.0);
    let det = q11 * q22 - q12 * q12;
    // its centre, and (z - z0)^T Q (z - z0) = kappa
    let z0 = [-(q22 * b1 - q12 * b2) / det, -(q11 * b2 - q12 * b1) / det];
    let kappa = -(b1 * z0[0] + b2 * z0[1]) - c;
    let root_k = kappa.sqrt();
    // Q = L L^T; w = L^T (z - z0) / sqrt(kappa) maps the ellipse to the unit circle
    let l11 = q11.sqrt();
    let l21 = q12 / l11;
    let l22 = (q22 - l21 * l21).sqrt();
    let to_w = |z: [T; 2]| {
        let (d1, d2) = (z[0] - z0[0], z[1] - z0[1]);
        [(l11 * d1 + l21 * d2) / root_k, l22 * d2 / root_k]
    };
    let to_z = |w: [T; 2]| {
        let d2 = w[1] * root_k / l22;
        let d1 = (w[0] * root_k - l21 * d2) / l11;
        [d1 + z0[0], d2 + z0[1]]
    };
    let plane = |x: V<T>| {
        let d = sub(x, p1);
        [dot(d, e1), dot(d, e2)]
    };
    let (z1, z2, zc) = (plane(p1), plane(p2), plane(c1));
    let (w1, w2, wc) = (to_w(z1), to_w(z2), to_w(zc));
    // which side of the line w1 -> w2 a point is on (c1's is the wrap's)
    let side =
        |x: [T; 2]| ((w2[0] - w1[0]) * (x[1] - w1[1]) - (w2[1] - w1[1]) * (x[0] - w1[0])).re();
    let sense = if side(wc) >= 0.0 { 1.0 } else { -1.0 };
    // the tangent point from an outside point w: w / rho^2 +- sqrt(rho^2 - 1) / rho^2 w_perp
    let tangent = |w: [T; 2], on: bool| {
        let rho2 = w[0] * w[0] + w[1] * w[1];
        if on || rho2.re() <= 1.0 {
            return [w[0] / rho2.sqrt(), w[1] / rho2.sqrt()];
        }
        let h = (rho2 - 1.0).sqrt() / rho2;
        let base = [w[0] / rho2, w[1] / rho2];
        let plus = [base[0] - h * w[1], base[1] + h * w[0]];
        let minus = [base[0] + h * w[1], base[1] - h * w[0]];
        if side(plus) * sense >= side(minus) * sense {
            plus
        } else {
            minus
        }
    };
    let (t1, t2) = (tangent(w1, on1), tangent(w2, on2));
    // the arc from t1 to t2 on c1's side: the one that does not pass the cap the line
    // cuts off on the other side, whose middle is the circle's point -d (d the line's
    // unit normal towards c1; a test of the arc's own middle fails where the line
    // nearly grazes the circle)
    let th1 = t1[1].atan2(t1[0]);
    let th2 = t2[1].atan2(t2[0]);
    let tau = std::f64::consts::TAU;
    let turn = |x: f64| x.rem_euclid(tau);
    let mut sweep = th2 - th1;
    let whole = turn(sweep.re());
    sweep += whole - sweep.re();
    let (ux, uy) = ((w2[0] - w1[0]).re(), (w2[1] - w1[1]).re());
    let cap = (-sense * ux).atan2(sense * uy);
    if turn(cap - th1.re()) < whole {
        sweep -= tau;
    }
    // |dz/dtheta| = sqrt(kappa) |L^-T (-sin, cos)|
    let speed = |th: T| {
        let (s, co) = th.sin_cos();
        let y2 = co / l22;
        let y1 = (-s - l21 * y2) / l11;
        (y1 * y1 + y2 * y2).sqrt() * root_k
    };
    let half = sweep * 0.5;
    let mut arc = T::from(0.0);
    let ratio =
        a.iter().copied().fold(0.0, f64::max) / a.iter().copied().fold(f64::INFINITY, f64::min);
    for &(x, w) in gauss_legendre(ratio) {
        arc += speed(th1 + half * (x + 1.0)) * w;
    }
    let arc = arc * half.abs();
    let (zt1, zt2) = (to_z(t1), to_z(t2));
    // (an end on the surface is its tangent point: no segment, and no derivative of
    // a square root at zero)
    let dist = |u: [T; 2], v: [T; 2]| {
        let d2 = (u[0] - v[0]) * (u[0] - v[0]) + (u[1] - v[1]) * (u[1] - v[1]);
        if d2.re() > 0.0 {
            d2.sqrt()
        } else {
            T::from(0.0)
        }
    };
    let space = |z: [T; 2]| add(p1, add(scale(e1, z[0]), scale(e2, z[1])));
    Planar {
        total: dist(z1, zt1) + arc + dist(zt2, z2),
        arc,
        t1: space(zt1),
        t2: space(zt2),
    }
}

/// A wrapped piece in a plane: its whole length, the arc's, and the tangent points.
struct Planar<T> {
    total: T,
    arc: T,
    t1: V<T>,
    t2: V<T>,
}

/// The arc's quadrature rule on `[-1, 1]` for an ellipsoid of that ratio of radii,
/// each computed once.
fn gauss_legendre(ratio: f64) -> &'static [(f64, f64)] {
    static RULES: [OnceLock<Vec<(f64, f64)>>; 4] = [const { OnceLock::new() }; 4];
    let k = ARC_RULES
        .iter()
        .position(|&(r, _)| ratio <= r)
        .unwrap_or(ARC_RULES.len() - 1);
    RULES[k].get_or_init(|| {
        let n = std::num::NonZeroUsize::new(ARC_RULES[k].1).expect("nodes");
        GaussLegendre::new(n).iter().copied().collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrapping::{
        ellipsoid_jet, hessian_part, ELLIPSOID_ARGS, ELLIPSOID_ENDS_AT, WRAPS_PART,
    };

    fn len(e: &Ellipsoid, p1: [f64; 3], p2: [f64; 3]) -> f64 {
        e.wrap::<f64>(p1, p2).length
    }

    /// On a sphere the plane holds the centre: the wrap is the great circle's,
    /// `sqrt(p1^2 - R^2) + sqrt(p2^2 - R^2) + R (angle - acos(R/p1) - acos(R/p2))`.
    #[test]
    fn a_sphere_wraps_on_its_great_circle() {
        let r = 0.02;
        let e = Ellipsoid {
            radii: [r; 3],
            side: None,
            method: Method::Hybrid,
        };
        for (p1, p2) in [
            ([0.05, 0.01, 0.003], [-0.04, 0.012, -0.002]),
            ([0.03, -0.025, 0.01], [-0.02, 0.03, 0.004]),
            ([0.001, 0.06, 0.02], [0.003, -0.05, 0.01]),
        ] {
            let w = e.wrap::<f64>(p1, p2);
            assert!(w.wraps && w.outside);
            let n1 = p1.iter().map(|x| x * x).sum::<f64>().sqrt();
            let n2 = p2.iter().map(|x| x * x).sum::<f64>().sqrt();
            let cosang = (0..3).map(|i| p1[i] * p2[i]).sum::<f64>() / (n1 * n2);
            let exact = (n1 * n1 - r * r).sqrt()
                + (n2 * n2 - r * r).sqrt()
                + r * (cosang.acos() - (r / n1).acos() - (r / n2).acos());
            assert!(
                (w.length - exact).abs() < 1e-12,
                "{p1:?} {p2:?}: {} vs {exact}",
                w.length
            );
        }
    }

    /// In a plane of symmetry the wrap is round that plane's ellipse; against tangent
    /// points found by bisection on the tangency condition and a polyline of 10^6
    /// pieces for the arc.
    #[test]
    fn a_path_in_a_plane_of_symmetry_wraps_its_ellipse() {
        let (a, b) = (0.035, 0.02);
        let e = Ellipsoid {
            radii: [a, b, 0.02],
            side: None,
            method: Method::Hybrid,
        };
        let (p1, p2) = ([0.05, 0.012, 0.0], [-0.045, 0.01, 0.0]);
        let w = e.wrap::<f64>(p1, p2);
        assert!(w.wraps);
        // the ellipse point at angle s; tangency from p: (x - p) . normal(x) = 0
        let at = |s: f64| [a * s.cos(), b * s.sin()];
        let tangent_from = |p: [f64; 3], lo: f64, hi: f64| {
            let g = |s: f64| {
                let x = at(s);
                (x[0] - p[0]) * x[0] / (a * a) + (x[1] - p[1]) * x[1] / (b * b)
            };
            let (mut lo, mut hi) = (lo, hi);
            assert!(g(lo) * g(hi) < 0.0);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if g(lo) * g(m) <= 0.0 {
                    hi = m
                } else {
                    lo = m
                }
            }
            0.5 * (lo + hi)
        };
        // the path passes over the top (y > 0): p1's tangent point right of the
        // top, p2's left of it
        let s1 = tangent_from(p1, 0.0, 1.5);
        let s2 = tangent_from(p2, 1.6, 3.1);
        let n = 1_000_000;
        let mut arc = 0.0;
        for k in 0..n {
            let (u, v) = (
                at(s1 + (s2 - s1) * k as f64 / n as f64),
                at(s1 + (s2 - s1) * (k + 1) as f64 / n as f64),
            );
            arc += ((v[0] - u[0]).powi(2) + (v[1] - u[1]).powi(2)).sqrt();
        }
        let d = |p: [f64; 3], t: [f64; 2]| ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2)).sqrt();
        let exact = d(p1, at(s1)) + arc + d(p2, at(s2));
        assert!((w.length - exact).abs() < 1e-11, "{} vs {exact}", w.length);
    }

    #[test]
    fn a_line_that_misses_is_straight_and_an_end_inside_does_not_wrap() {
        let e = Ellipsoid {
            radii: [0.03, 0.02, 0.02],
            side: None,
            method: Method::Hybrid,
        };
        let w = e.wrap::<f64>([0.05, 0.04, 0.0], [-0.05, 0.04, 0.0]);
        assert!(!w.wraps && w.outside);
        assert!((w.length - 0.1).abs() < 1e-15);
        let w = e.wrap::<f64>([0.01, 0.0, 0.0], [-0.05, 0.04, 0.0]);
        assert!(!w.wraps && !w.outside);
    }

    /// The fan's sum accumulated per sample (to first and second order) equals the sum
    /// carried in dual numbers throughout, value and derivatives.
    #[test]
    fn the_accumulated_fan_equals_the_dual_fan() {
        let a = [1.35, 0.9, 0.75];
        let r1 = [0.5, 0.4, 0.45];
        let r12 = [-1.0, -0.85, -0.85];
        let x: [f64; 6] = [r1[0], r1[1], r1[2], r12[0], r12[1], r12[2]];
        let close = |u: f64, v: f64| (u - v).abs() <= 1e-11 * (1.0 + u.abs().max(v.abs()));
        let d1: [DualSVec64<6>; 6] = std::array::from_fn(|i| {
            let mut d = DualSVec64::from_re(x[i]);
            d.eps = Derivative::derivative_generic(Const::<6>, U1, i);
            d
        });
        let (p, q) = ([d1[0], d1[1], d1[2]], [d1[3], d1[4], d1[5]]);
        let (lin, full) = (fan_linear(a, p, q), fan(a, p, q));
        for k in 0..3 {
            assert!(close(lin[k].re, full[k].re));
            let (gl, gf) = (
                lin[k].eps.unwrap_generic(Const::<6>, U1),
                full[k].eps.unwrap_generic(Const::<6>, U1),
            );
            for i in 0..6 {
                assert!(
                    close(gl[i], gf[i]),
                    "d sum{k}/dx{i}: {} vs {}",
                    gl[i],
                    gf[i]
                );
            }
        }
        let d2: [Dual2SVec64<6>; 6] = std::array::from_fn(|i| {
            let mut d = Dual2SVec64::from_re(x[i]);
            d.v1 = Derivative::derivative_generic(U1, Const::<6>, i);
            d
        });
        let (p, q) = ([d2[0], d2[1], d2[2]], [d2[3], d2[4], d2[5]]);
        let (quad, full) = (fan_quadratic(a, p, q), fan(a, p, q));
        for k in 0..3 {
            let (hq, hf) = (
                quad[k].v2.unwrap_generic(Const::<6>, Const::<6>),
                full[k].v2.unwrap_generic(Const::<6>, Const::<6>),
            );
            for i in 0..6 {
                for j in 0..6 {
                    assert!(
                        close(hq[(i, j)], hf[(i, j)]),
                        "d2 sum{k}/dx{i}dx{j}: {} vs {}",
                        hq[(i, j)],
                        hf[(i, j)]
                    );
                }
            }
        }
    }

    /// The jet's gradient and Hessian equal central differences of the value and the
    /// gradient, through the fan, the Frans blend and the half-ellipsoid's reflection.
    #[test]
    fn jets_equal_finite_differences() {
        type Case = ([f64; 3], Option<(usize, f64)>, Method, [f64; 6]);
        let (e1, e2) = ([0.045, 0.03, 0.025], [0.035, 0.02, 0.02]);
        let fan = [0.035, 0.03, 0.03, -0.03, -0.035, -0.028];
        let off = [0.04, 0.035, 0.01, -0.03, -0.02, 0.02];
        let cases: [Case; 10] = [
            // the fan alone (a line along no axis: every |direction| component below 0.7073)
            (e1, None, Method::Hybrid, fan),
            (e1, Some((2, 1.0)), Method::Hybrid, fan),
            // fan and Frans blended (the largest component 0.82)
            (
                e1,
                None,
                Method::Hybrid,
                [0.045, 0.02, 0.015, -0.04, -0.03, -0.018],
            ),
            // Frans alone (across the long axis, nearly along y)
            (
                e2,
                None,
                Method::Hybrid,
                [0.01, 0.045, 0.012, -0.004, -0.05, 0.02],
            ),
            // nearly along the long axis
            (
                e2,
                None,
                Method::Hybrid,
                [0.06, 0.012, 0.004, -0.055, -0.002, 0.008],
            ),
            // arm26's BIClonghh-like, kept on -y
            (
                [0.025, 0.02, 0.02],
                Some((1, -1.0)),
                Method::Hybrid,
                [0.02, 0.03, 0.01, -0.01, -0.03, 0.015],
            ),
            (
                [0.025, 0.02, 0.02],
                Some((1, -1.0)),
                Method::Hybrid,
                [0.04, 0.008, 0.02, -0.03, 0.01, -0.02],
            ),
            // the other methods, with and without a side (a line off the centre: the
            // midpoint of a chord through it has no single nearest point)
            (e1, None, Method::Midpoint, off),
            (e1, Some((0, -1.0)), Method::Midpoint, off),
            (e1, Some((2, 1.0)), Method::Axial, off),
        ];
        for (radii, side, method, x) in cases {
            let mut args = [0.0; ELLIPSOID_ARGS];
            args[..3].copy_from_slice(&radii);
            args[3] = side.map_or(-1.0, |s| s.0 as f64);
            args[4] = side.map_or(0.0, |s| s.1);
            args[5] = method.code();
            args[ELLIPSOID_ENDS_AT..].copy_from_slice(&x);
            let jet = ellipsoid_jet(&args, 2);
            assert_eq!(jet[WRAPS_PART], 1.0, "{x:?} wraps");
            let at = |dx: [f64; 6], order: u8| {
                let mut a = args;
                for i in 0..6 {
                    a[ELLIPSOID_ENDS_AT + i] += dx[i];
                }
                ellipsoid_jet(&a, order)
            };
            // small steps: near a grazing line the curvature changes fast (in the blended
            // case h = 1e-6 is 8e-4 off in the Hessian, 1e-7 within 1e-5 of the converged
            // value; the length's round-off, about 3e-15 m, allows it)
            let h = 1e-7;
            for i in 0..6 {
                let mut d = [0.0; 6];
                d[i] = h;
                let (up, down) = (at(d, 1), at(d.map(|v| -v), 1));
                let fd = (up[0] - down[0]) / (2.0 * h);
                assert!(
                    (jet[1 + i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{x:?}: dL/dx{i} {} vs {fd}",
                    jet[1 + i]
                );
                for j in 0..6 {
                    let fd2 = (up[1 + j] - down[1 + j]) / (2.0 * h);
                    let an = jet[hessian_part(i, j)];
                    assert!(
                        (an - fd2).abs() < 1e-4 * (1.0 + fd2.abs()),
                        "{x:?}: d2L/dx{i}dx{j} {an} vs {fd2}"
                    );
                }
            }
            assert_eq!(
                len(
                    &Ellipsoid {
                        radii,
                        side,
                        method
                    },
                    [x[0], x[1], x[2]],
                    [x[3], x[4], x[5]]
                ),
                jet[0]
            );
        }
    }
}
