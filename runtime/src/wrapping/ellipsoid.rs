//! A path piece wrapped over an ellipsoid, as OpenSim's `WrapEllipsoid::wrapLine`
//! computes it (Peter Loan's method, OpenSim 4, Apache 2.0; its algorithm, on our own
//! code): the path lies in the plane through its two ends and a point `c1` of the
//! ellipsoid found from the points of the surface nearest the straight line (the
//! "fan", blended with the "Frans" cross-section for lines nearly along an axis); in
//! that plane it runs tangent, over the surface, tangent.
//!
//! OpenSim's arithmetic is followed where it is not exact, so that models transcribed
//! from OpenSim keep its lengths and moment arms (to about 1e-15 m on arm26, where
//! exact tangent points and an exact arc differ from it by up to 3e-6 m, and moment
//! arms by up to 2e-4): the closest points are its truncated Newton iteration
//! ([`closest_point`](super::closest_point)), the tangent points its damped iteration,
//! stopped at a residual of 1e-8 and so slightly off the surface
//! ([`tangent_point`](super::tangent_point)), and the length over the surface its
//! polyline of 1 mm pieces ([`polyline`](super::polyline)), re-walked the long way
//! round where a half-ellipsoid's path starts off the wrong way.  OpenSim's plane is
//! kept rather than the geodesic (which differs by about 3e-4 m).
//!
//! Everything is generic over a [`DualNum`], and every iteration is run in it, with
//! its branches and counts decided on the values: the length comes with the exact
//! first and second derivatives of the function OpenSim computes.  That function is
//! piecewise smooth: where an iteration's number of steps (or the polyline's number of
//! pieces) changes, the length jumps by about 1e-7 m or less.

use super::circle::Verdict;
use super::closest_point::on_ellipsoid;
use super::polyline::walk;
use super::tangent_point::tangent_point;
use super::vec3::{add, cross, distance, dot, norm, scale, sub, unit, unit_or_zero, V};
use super::{Jet, Over};
use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual2SVec64, DualSVec64};

/// 100% fan below this (OpenSim's `MU_BLEND_MIN`: above cos 45°).
const MU_BLEND_MIN: f64 = 0.7073;
/// 100% Frans above this (`MU_BLEND_MAX`).
const MU_BLEND_MAX: f64 = 0.9;
/// The fan's samples of the line inside the ellipsoid (`NUM_FAN_SAMPLES`).
const FAN_SAMPLES: usize = 300;
/// The ends of the line where the Frans point fades out (`SV_BOUNDARY_BLEND`).
const SV_BOUNDARY_BLEND: f64 = 0.3;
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
        let (c1, start) = self.plane_point(a, p1p2, r1, sub(r2, r1));
        // the iterations start from c1 (so that they stay on its side), or from where
        // the line meets the surface (OpenSim's axial method off the chord)
        let (s1, s2) = start.unwrap_or((r1, r2));
        // the plane through p1, p2 and c1: vs.x + vs4 = 0
        let vs = unit_or_zero(cross(p1p2, sub(p1, c1)));
        let vs4 = -dot(vs, c1);
        let t1 = tangent_point(p1e.abs() < 1e-4, s1, p1, a, vs, vs4);
        let t2 = tangent_point(p2e.abs() < 1e-4, s2, p2, a, vs, vs4);
        let mut over = walk(t1, t2, a, f, vs, vs4, false);
        if self.side.is_some() {
            // a half-ellipsoid's walk that sets off back towards an end goes the long
            // way round instead (OpenSim's far-side wrap)
            if let Some((w1, w2)) = over.inner {
                let towards = |p: V<T>, t: V<T>, w: V<T>| {
                    let re = |v: V<T>| v.map(|x| x.re());
                    let (u, v) = (unit_or_zero(re(sub(p, t))), unit_or_zero(re(sub(w, t))));
                    dot(u, v) > 0.0
                };
                if towards(p1, t1, w1) || towards(p2, t2, w2) {
                    over = walk(t1, t2, a, f, vs, vs4, true);
                }
            }
        }
        // (an end on the surface is its tangent point: no segment, and no derivative
        // of a square root at zero)
        // back to the ellipsoid's size
        let g = 1.0 / f;
        Ok(Planar {
            total: (distance(p1, t1) + over.length + distance(t2, p2)) * g,
            arc: over.length * g,
            t1: t1.map(|x| x * g),
            t2: t2.map(|x| x * g),
        })
    }

    /// OpenSim's point `c1` of the ellipsoid that, with the two ends, sets the plane of
    /// the path (by the ellipsoid's method): the chord `r1 -> r2` inside the ellipsoid
    /// is `r12`.  With it, where the tangent points' iterations start (both at the
    /// same point; `None`: each where the line meets the surface).
    #[allow(clippy::type_complexity)]
    fn plane_point<T: Jet>(
        &self,
        a: [f64; 3],
        p1p2: V<T>,
        r1: V<T>,
        r12: V<T>,
    ) -> (V<T>, Option<(V<T>, V<T>)>) {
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
        let mut from_c1 = true;
        let c1 = match self.method {
            Method::Hybrid => self.hybrid(a, r1, r12, best, &mut mu, &mut fan_weight),
            Method::Axial => {
                let t = -r1[best] / r12[best];
                from_c1 = 0.0 < t.re() && t.re() < 1.0;
                on_ellipsoid(a, add(r1, scale(r12, t)), Some(best))
            }
            Method::Midpoint => on_ellipsoid(a, add(r1, scale(r12, T::from(0.5))), None),
        };
        let (c1, flipped) = self.keep_side(a, c1, mu, fan_weight);
        let start = match flipped {
            Some(x) => Some(x),
            None => from_c1.then_some(c1),
        };
        (c1, start.map(|x| (x, x)))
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
    /// its axis, which sets the weight where the method has no fan).  With the
    /// reflected point before that move, where it was reflected.
    fn keep_side<T: Jet>(
        &self,
        a: [f64; 3],
        mut c1: V<T>,
        mu: T,
        fan_weight: Option<T>,
    ) -> (V<T>, Option<V<T>>) {
        let mut flipped = None;
        if let Some((k, sign)) = self.side {
            let on = if c1[k].re() >= 0.0 { 1.0 } else { -1.0 };
            if on != sign {
                c1[k] = -c1[k];
                flipped = Some(c1);
                let w = fan_weight
                    .unwrap_or_else(|| -(mu - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN) + 1.0);
                let w = if w.re() > 1.0 { T::from(1.0) } else { w };
                if w.re() > 0.0 {
                    c1[k] *= -w + 1.0;
                    c1 = on_ellipsoid(a, c1, None);
                }
            }
        }
        (c1, flipped)
    }
}

/// The fan's sum of unit vectors from the chord `r1 + s r12` (its 298 inner samples) to
/// the surface, in `T` throughout.
fn fan<T: Jet>(a: [f64; 3], r1: V<T>, r12: V<T>) -> V<T> {
    let mut sum = [T::from(0.0); 3];
    for i in 1..FAN_SAMPLES - 1 {
        let x = add(r1, scale(r12, T::from(i as f64 / FAN_SAMPLES as f64)));
        sum = add(sum, unit(sub(on_ellipsoid(a, x, None), x)));
    }
    sum
}

/// [`fan`] to first order: each sample's value and derivatives with respect to its
/// point (a dual number in three directions: a dual number per sample in `T` would
/// carry all the derivatives through every step of its iteration), summed, then
/// applied to the chord's derivatives once.
fn fan_linear<T: Jet>(a: [f64; 3], r1: V<T>, r12: V<T>) -> V<T> {
    let (r1f, r12f) = (r1.map(|v| v.re()), r12.map(|v| v.re()));
    let mut sum = [0.0; 3];
    // d sum / d r1 and d sum / d r12
    let (mut d1, mut d12) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
    for i in 1..FAN_SAMPLES - 1 {
        let s = i as f64 / FAN_SAMPLES as f64;
        let y: [DualSVec64<3>; 3] = std::array::from_fn(|k| {
            let mut v = DualSVec64::from_re(r1f[k] + s * r12f[k]);
            v.eps = Derivative::derivative_generic(Const::<3>, U1, k);
            v
        });
        let u = unit(sub(on_ellipsoid(a, y, None), y));
        for k in 0..3 {
            sum[k] += u[k].re;
            let g = u[k].eps.unwrap_generic(Const::<3>, U1);
            for j in 0..3 {
                d1[k][j] += g[j];
                d12[k][j] += s * g[j];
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
    for i in 1..FAN_SAMPLES - 1 {
        let s = i as f64 / FAN_SAMPLES as f64;
        let y: [Dual2SVec64<3>; 3] = std::array::from_fn(|k| {
            let mut v = Dual2SVec64::from_re(r1f[k] + s * r12f[k]);
            v.v1 = Derivative::derivative_generic(U1, Const::<3>, k);
            v
        });
        let u = unit(sub(on_ellipsoid(a, y, None), y));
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

/// A wrapped piece in a plane: its whole length, the arc's, and the tangent points.
struct Planar<T> {
    total: T,
    arc: T,
    t1: V<T>,
    t2: V<T>,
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

    /// The ends' tangent points as the path has them (in the ellipsoid's frame), and
    /// how far each is from tangency in OpenSim's scaled coordinates: from the plane
    /// through the ends and the centre (for a plane known to hold it), from the
    /// surface, and `n.(p - r)`.
    fn tangency(e: &Ellipsoid, p1: [f64; 3], p2: [f64; 3]) -> [[f64; 3]; 2] {
        let o = e.over::<f64>(p1, p2);
        assert_eq!(o.verdict, Verdict::Cuts);
        let f = 3.0 / e.radii.iter().sum::<f64>();
        let a = e.radii.map(|r| r * f);
        let vs = unit(cross(p1, p2));
        [(p1, o.r1), (p2, o.r2)].map(|(p, r)| {
            let (p, r) = (p.map(|x| x * f), r.map(|x| x * f));
            let level = (0..3).map(|i| (r[i] / a[i]).powi(2)).sum::<f64>() - 1.0;
            let n = [0, 1, 2].map(|i| 2.0 * r[i] / (a[i] * a[i]));
            [dot(vs, r), level, dot(n, sub(p, r))]
        })
    }

    /// On a sphere the plane holds the centre: the wrap is round the great circle,
    /// whose arc OpenSim walks as a regular polygon of `N = floor(chord / 1 mm)`
    /// sides.  Against `sqrt(p1^2 - R^2) + sqrt(p2^2 - R^2) + N 2 R sin(angle / 2N)`
    /// (the angle between the exact tangent points), to within what the iteration's
    /// tangent points (each residual within 1e-4, scaled) explain: the length is
    /// stationary in where they are along the circle, and their offsets from it change
    /// the polygon's end pieces (about 1e-8 m here).
    #[test]
    fn a_sphere_wraps_on_its_great_circle_as_a_polygon() {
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
            let res = tangency(&e, p1, p2);
            for res in res {
                let ssq = res[0] * res[0] + res[1] * res[1] + 0.5 * res[2] * res[2];
                assert!(ssq <= 1e-8, "{p1:?} {p2:?}: {res:?}");
            }
            let n1 = p1.iter().map(|x| x * x).sum::<f64>().sqrt();
            let n2 = p2.iter().map(|x| x * x).sum::<f64>().sqrt();
            let cosang = (0..3).map(|i| p1[i] * p2[i]).sum::<f64>() / (n1 * n2);
            let theta = cosang.acos() - (r / n1).acos() - (r / n2).acos();
            let pieces = ((2.0 * r * (theta / 2.0).sin() / 0.001) as usize).min(499) as f64;
            let tangents = (n1 * n1 - r * r).sqrt() + (n2 * n2 - r * r).sqrt();
            let polygon = tangents + pieces * 2.0 * r * (theta / (2.0 * pieces)).sin();
            let exact = tangents + r * theta;
            // a tangent point off the circle by dr (R level / 2) changes the first
            // piece by about dr sin(dphi / 2), the tangent little (it is stationary)
            let off: f64 = res.iter().map(|x| r * x[1].abs() / 2.0).sum();
            let bound = off * (theta / (2.0 * pieces)).sin() * 1.5 + 1e-11;
            assert!(
                (w.length - polygon).abs() < bound,
                "{p1:?} {p2:?}: {} vs {polygon} (exact {exact}, bound {bound:e})",
                w.length
            );
            // the polygon's shortfall, about R theta^3 / 24 N^2, is what OpenSim loses
            let est = r * theta.powi(3) / (24.0 * pieces * pieces);
            assert!(((exact - polygon) - est).abs() < 1e-2 * est);
        }
    }

    /// In a plane of symmetry the wrap is round that plane's ellipse: against tangent
    /// points found by bisection on the tangency condition, OpenSim's walk between
    /// them (rays from the centre at even angles, `floor(chord / 1 mm)` pieces) and,
    /// for its shortfall, a polyline of 10^6 pieces along the ellipse.
    #[test]
    fn a_path_in_a_plane_of_symmetry_walks_its_ellipse() {
        let (a, b) = (0.035, 0.02);
        let e = Ellipsoid {
            radii: [a, b, 0.02],
            side: None,
            method: Method::Hybrid,
        };
        let (p1, p2) = ([0.05, 0.012, 0.0], [-0.045, 0.01, 0.0]);
        let w = e.wrap::<f64>(p1, p2);
        assert!(w.wraps);
        for res in tangency(&e, p1, p2) {
            let ssq = res[0] * res[0] + res[1] * res[1] + 0.5 * res[2] * res[2];
            assert!(ssq <= 1e-8, "{res:?}");
        }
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
        let (s1, s2) = (tangent_from(p1, 0.0, 1.5), tangent_from(p2, 1.6, 3.1));
        let (x1, x2) = (at(s1), at(s2));
        let d = |p: [f64; 2], t: [f64; 2]| ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2)).sqrt();
        let tangents = d([p1[0], p1[1]], x1) + d([p2[0], p2[1]], x2);
        // the walk: polar angles from the centre, the ellipse's radius along each ray
        let pieces = (d(x1, x2) / 0.001) as usize;
        let (g1, g2) = (x1[1].atan2(x1[0]), x2[1].atan2(x2[0]));
        let ray = |g: f64| {
            let rho = 1.0 / ((g.cos() / a).powi(2) + (g.sin() / b).powi(2)).sqrt();
            [rho * g.cos(), rho * g.sin()]
        };
        let mut walk = 0.0;
        let mut last = x1;
        for k in 1..pieces {
            let x = ray(g1 + (g2 - g1) * k as f64 / pieces as f64);
            walk += d(last, x);
            last = x;
        }
        walk += d(last, x2);
        assert!(
            (w.length - (tangents + walk)).abs() < 1e-9,
            "{} vs {}",
            w.length,
            tangents + walk
        );
        let n = 1_000_000;
        let arc: f64 = (0..n)
            .map(|k| {
                let (u, v) = (
                    at(s1 + (s2 - s1) * k as f64 / n as f64),
                    at(s1 + (s2 - s1) * (k + 1) as f64 / n as f64),
                );
                d(u, v)
            })
            .sum();
        // the walk falls short of the arc by a few 1e-7 m here
        let short = arc - walk;
        assert!(short > 1e-8 && short < 1e-6, "shortfall {short}");
    }

    /// A half-ellipsoid kept on the side away from both ends: the path goes the long
    /// way round (OpenSim's far-side walk), where the whole ellipsoid's goes under.
    #[test]
    fn a_half_ellipsoid_away_from_the_ends_is_wrapped_the_long_way() {
        let radii = [0.022, 0.02, 0.021];
        let (p1, p2) = ([0.012, -0.019, 0.004], [-0.012, -0.019, 0.002]);
        let whole = Ellipsoid {
            radii,
            side: None,
            method: Method::Hybrid,
        };
        let half = Ellipsoid {
            side: Some((1, 1.0)),
            ..whole
        };
        let (under, over) = (whole.over::<f64>(p1, p2), half.over::<f64>(p1, p2));
        // under: a short arc near the chord (which is 0.012 long inside)
        assert!(under.arc < 0.006, "{}", under.arc);
        // over: more than half round a section (at least pi 0.02), less than all
        assert!(
            over.arc > std::f64::consts::PI * 0.02 && over.arc < std::f64::consts::TAU * 0.02,
            "{}",
            over.arc
        );
        // its tangent points where the line from each end touches the upper side
        assert!(
            over.r1[0] > 0.015 && over.r2[0] < -0.015,
            "{:?} {:?}",
            over.r1,
            over.r2
        );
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
        let cases: [Case; 11] = [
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
            // kept on +y with both ends below: the long way round (OpenSim's far side)
            (
                [0.022, 0.02, 0.021],
                Some((1, 1.0)),
                Method::Hybrid,
                [0.012, -0.019, 0.004, -0.012, -0.019, 0.002],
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
            // small steps: near a grazing line the curvature changes fast, and OpenSim's
            // damping of the tangent points' iteration (1 - cos^100) adds to it (in the
            // blended case h = 1e-7 is 4e-4 off in the Hessian, 1e-8 within 3e-6 of the
            // jet; the gradient's round-off, about 1e-15, allows it)
            let h = 1e-8;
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
