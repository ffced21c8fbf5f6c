//! A cylinder (OpenSim's `WrapCylinder`) at run time: every cylinder with a side, and
//! every cylinder of a path over several surfaces.  Across the axis the piece goes
//! round the circle: the shorter way without a side ([`super::circle`]), by OpenSim's
//! sign rules with one ([`sided`]).  Along the axis the tangent points are OpenSim's:
//! slid from their ends' heights to the plane through the ends and the apex (which
//! decides whether a finite cylinder wraps) and, in a path over several surfaces, on to
//! tangency; between them the piece is a spiral.  (A single cylinder without a side is
//! wrapped symbolically by the generator, `codegen/src/wrapping/cylinder.rs`, with the
//! same tangent points.)
//!
//! Coordinates are the cylinder's own: `z` along the axis, `+x` the side (if any).

use super::circle::{round, Verdict};
use super::vec3::{cross, dot, sub, unit_or_zero, V};
use super::{Jet, Over};

/// The shape's switches; its radius and length are values of the path's arguments
/// (parameters of the model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// the path passes `+x` (OpenSim's quadrant)
    pub sided: bool,
    /// the cylinder has a length (else unbounded)
    pub finite: bool,
}

impl Cylinder {
    /// The piece from `p` to `s` over the cylinder of radius `r` and half length
    /// `half` (if finite); `several`: in a path over several surfaces, where OpenSim
    /// slides the tangent points to tangency (alone, it leaves them on the apex plane).
    pub fn over<T: Jet>(&self, r: f64, half: f64, p: [T; 3], s: [T; 3], several: bool) -> Over<T> {
        let (pp, ss) = ([p[0], p[1]], [s[0], s[1]]);
        let c = if self.sided {
            sided(pp, ss, r)
        } else {
            let c = round(pp, ss, T::from(r));
            Side {
                t1: c.t1,
                t2: c.t2,
                verdict: c.verdict,
                far: false,
                spin: c.theta * (c.t1[0] * c.t2[1] - c.t1[1] * c.t2[0]).re().signum(),
            }
        };
        let mut verdict = c.verdict;
        if verdict == Verdict::Inside || verdict == Verdict::Misses {
            return Over {
                verdict,
                r1: p,
                r2: s,
                arc: T::from(0.0),
            };
        }
        // OpenSim's tangent points: across the axis exact, along it at their ends'
        // heights slid to the plane through the ends and the apex
        let mut r1 = [c.t1[0], c.t1[1], p[2]];
        let mut r2 = [c.t2[0], c.t2[1], s[2]];
        slide_to_apex_plane(p, s, r, &mut r1, &mut r2, c.far);
        if self.finite && r1[2].re().abs() > half && r2[2].re().abs() > half {
            verdict = Verdict::Misses;
        }
        let arc = spiral(p, s, r, &mut r1, &mut r2, c.spin, several);
        Over {
            verdict,
            r1,
            r2,
            arc,
        }
    }
}

/// OpenSim's slide of the tangent points along the axis (`WrapCylinder::wrapLine`):
/// the "apex" is the cylinder's point across the axis from where the line passes at
/// the ends' weighted middle (`far`: the opposite one); each tangent point moves on
/// its line along the axis to the plane through the two ends and the apex, where
/// that moves it towards the other end.
fn slide_to_apex_plane<T: Jet>(p: V<T>, s: V<T>, r: f64, r1: &mut V<T>, r2: &mut V<T>, far: bool) {
    let rho_p = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let rho_s = (s[0] * s[0] + s[1] * s[1]).sqrt();
    let t = rho_p / (rho_p + rho_s);
    let mid: V<T> = [0, 1, 2].map(|i| p[i] + (s[i] - p[i]) * t);
    let zero = T::from(0.0);
    let axis_point = [zero, zero, mid[2]];
    let normal = unit_or_zero(cross(
        unit_or_zero(sub(p, axis_point)),
        unit_or_zero(sub(s, axis_point)),
    ));
    let vert = unit_or_zero(cross([zero, zero, T::from(1.0)], normal));
    let apex1: V<T> = [0, 1, 2].map(|i| axis_point[i] + vert[i] * r);
    let apex2: V<T> = [0, 1, 2].map(|i| axis_point[i] - vert[i] * r);
    let (d1, d2) = (
        dot(sub(mid, apex1), sub(mid, apex1)),
        dot(sub(mid, apex2), sub(mid, apex2)),
    );
    let apex = if (d1.re() < d2.re()) != far {
        apex1
    } else {
        apex2
    };
    let n = unit_or_zero(cross(
        unit_or_zero(sub(p, apex)),
        unit_or_zero(sub(s, apex)),
    ));
    let d = -dot(p, n);
    if n[2].re().abs() < 1e-300 {
        return;
    }
    // the line along the axis through a tangent point meets the plane at height z,
    // kept where it is closer to the other end than this end is
    let slide = |tp: &mut V<T>, from: T, towards: T| {
        let z = -(n[0] * tp[0] + n[1] * tp[1] + d) / n[2];
        if (z - towards).re().abs() < (from - towards).re().abs() && (z - tp[2]).re().abs() <= 10.0
        {
            tp[2] = z;
        }
    };
    slide(r1, p[2], s[2]);
    slide(r2, s[2], p[2]);
}

/// OpenSim's tangency to within 0.1 degree (`TANGENCY_THRESHOLD`), its bound on the
/// spiral's iterations, and the pieces it walks the spiral in (m).
const TANGENCY: f64 = 0.1 * std::f64::consts::PI / 180.0;
const SPIRAL_ITERATIONS: usize = 100;
const SPIRAL_PIECE: f64 = 0.002;

/// OpenSim's spiral from `r1` to `r2` (`WrapCylinder::_make_spiral_path`, in a path of
/// several surfaces): turning by `spin` about the axis and rising evenly, of length
/// `sqrt((R theta)^2 + rise^2)`; in a path over several surfaces, where the spiral is two
/// pieces or more, each tangent
/// point is slid along the axis (by 1.5 times the way to where the line from its end
/// through the spiral's first piece meets its line) until the line to it is within
/// 0.1 degree of the spiral's direction, the first before the second's piece is
/// placed.  Returns the spiral's length.
fn spiral<T: Jet>(
    p: V<T>,
    s: V<T>,
    r: f64,
    r1: &mut V<T>,
    r2: &mut V<T>,
    spin: T,
    several: bool,
) -> T {
    let dn = [T::from(0.0), T::from(0.0), T::from(1.0)];
    let mut iterations = 0;
    loop {
        let rise = r2[2] - r1[2];
        let length = ((spin * r) * (spin * r) + rise * rise).sqrt();
        let pieces = (length.re() / SPIRAL_PIECE) as usize;
        if !several || pieces < 2 || iterations >= SPIRAL_ITERATIONS {
            return length;
        }
        let at = |from: V<T>, t: f64| -> V<T> {
            let (sn, cs) = (spin * t).sin_cos();
            [
                from[0] * cs - from[1] * sn,
                from[0] * sn + from[1] * cs,
                from[2] + rise * t,
            ]
        };
        let t = 1.0 / pieces as f64;
        let w1 = at(*r1, t);
        let a1 = adjust(p, dn, r1, w1);
        // the far end's spiral point is taken from r1 as just slid (OpenSim's order;
        // from the unslid r1, arm26's TRIlong is 6e-5 m off)
        let w2 = at(*r1, 1.0 - t);
        let a2 = adjust(s, dn, r2, w2);
        if !(a1 || a2) {
            return length;
        }
        iterations += 1;
    }
}

/// OpenSim's `_adjust_tangent_point`: where the line from `end` to the tangent point
/// `tp` and the spiral's direction there (towards `w`) differ by more than the
/// tolerance in angle to the axis, slide `tp` along the axis past the line from `end`
/// to `w`.
fn adjust<T: Jet>(end: V<T>, dn: V<T>, tp: &mut V<T>, w: V<T>) -> bool {
    let pr = unit_or_zero(sub(*tp, end));
    let rw = unit_or_zero(sub(w, *tp));
    let alpha = dot(pr, dn).re().clamp(-1.0, 1.0).acos();
    let omega = dot(rw, dn).re().clamp(-1.0, 1.0).acos();
    if (alpha - omega).abs() <= TANGENCY {
        return false;
    }
    // the point of the axis-parallel line through tp nearest the line end -> w
    let da = sub(w, end);
    let w0 = sub(end, *tp);
    let (a, b, dd, e) = (dot(da, da), da[2], dot(da, w0), w0[2]);
    let denom = a - b * b;
    if denom.re().abs() < 1e-300 {
        return false;
    }
    let along = (a * e - b * dd) / denom;
    tp[2] = tp[2] + along * 1.5;
    true
}

/// The path round the circle in the plane across the axis: the tangent points, the
/// verdict, OpenSim's apex side and the turn.
struct Side<T> {
    t1: [T; 2],
    t2: [T; 2],
    verdict: Verdict,
    /// OpenSim's `far_side_wrap`, which only moves its tangent points along the axis
    far: bool,
    /// the turn about the axis from the first tangent point to the second, signed
    /// (OpenSim's spiral's)
    spin: T,
}

/// OpenSim's sign test (`DSIGN`: zero counts as positive), here of the side's axis.
fn on_side(x: f64) -> bool {
    x >= 0.0
}

/// A cylinder with a side (`+x`), as OpenSim's `WrapCylinder::wrapLine` decides it:
/// where either end is on the side, the piece wraps if its line cuts the circle
/// between the ends (`mandatoryWrap`), or if the ends are on opposite sides and the
/// line's closest approach to the axis is off the side (`wrapped`), else not; where
/// neither end is, it always wraps (round the side).  Of the two tangent points from
/// each end, the ones on the side are taken by OpenSim's rules, and the arc is the
/// short one between them unless the pieces to them point away from each other
/// (OpenSim's `long_wrap`, the other way round).  The tangent points themselves are
/// exact (OpenSim's are too, across the axis).
fn sided<T: Jet>(p: [T; 2], s: [T; 2], r: f64) -> Side<T> {
    let rho2_p = p[0] * p[0] + p[1] * p[1];
    let rho2_s = s[0] * s[0] + s[1] * s[1];
    let r2 = r * r;
    let zero = T::from(0.0);
    if rho2_p.re() < r2 || rho2_s.re() < r2 {
        return Side {
            t1: p,
            t2: s,
            verdict: Verdict::Inside,
            far: false,
            spin: zero,
        };
    }
    let misses = Side {
        t1: p,
        t2: s,
        verdict: Verdict::Misses,
        far: false,
        spin: zero,
    };
    let (pf, sf) = (p.map(|x| x.re()), s.map(|x| x.re()));
    // the line's closest approach to the axis: p + t (s - p)
    let d = [sf[0] - pf[0], sf[1] - pf[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    let t = if dd > 0.0 {
        -(pf[0] * d[0] + pf[1] * d[1]) / dd
    } else {
        0.0
    };
    let near = [pf[0] + t * d[0], pf[1] + t * d[1]];
    let verdict = if on_side(pf[0]) || on_side(sf[0]) {
        if near[0] * near[0] + near[1] * near[1] < r2 && 0.0 < t && t < 1.0 {
            Verdict::Cuts
        } else if on_side(pf[0]) != on_side(sf[0]) && !on_side(near[0]) {
            Verdict::LongWay
        } else {
            return misses;
        }
    } else {
        Verdict::LongWay
    };
    let a_p = (rho2_p - r2).sqrt();
    let a_s = (rho2_s - r2).sqrt();
    let beta_p = a_p.atan2(T::from(r));
    let beta_s = a_s.atan2(T::from(r));
    let at = |x: [T; 2], turn: T| {
        let angle = x[1].atan2(x[0]) + turn;
        let (sn, cs) = angle.sin_cos();
        [cs * r, sn * r]
    };
    // the candidates: `a` a tangent point counterclockwise of its end's direction
    let (r1a, r1b) = (at(p, beta_p), at(p, -beta_p));
    let (r2a, r2b) = (at(s, beta_s), at(s, -beta_s));
    let on = |x: [T; 2]| on_side(x[0].re());
    let angle = |u: [T; 2], v: [T; 2]| {
        ((u[0] * v[0] + u[1] * v[1]).re() / r2)
            .clamp(-1.0, 1.0)
            .acos()
    };
    // counterclockwise (r1a, r2b) or clockwise (r1b, r2a), by OpenSim's rules
    let wider = angle(r1a, r2b) > angle(r1b, r2a);
    let ccw = match (on(r1a), on(r1b)) {
        (true, true) => !on(r2a),
        (true, false) => true,
        (false, true) => false,
        (false, false) => {
            if on(r2a) {
                false
            } else if on(r2b) {
                true
            } else {
                wider
            }
        }
    };
    // (with neither end's tangent points on the side, OpenSim's far side always)
    let far = if !on(r1a) && !on(r1b) && !on(r2a) && !on(r2b) {
        true
    } else {
        ccw == wider
    };
    let (t1, t2) = if ccw { (r1a, r2b) } else { (r1b, r2a) };
    // the long way round where the pieces to the tangent points and the radii at
    // them point opposite ways
    let sum_musc = [t1[0] - p[0] + t2[0] - s[0], t1[1] - p[1] + t2[1] - s[1]];
    let sum_r = [t1[0] + t2[0], t1[1] + t2[1]];
    let long = (sum_r[0] * sum_musc[0] + sum_r[1] * sum_musc[1]).re() < 0.0;
    let short = (t1[0] * t2[1] - t1[1] * t2[0]).atan2(t1[0] * t2[0] + t1[1] * t2[1]);
    let theta = if long {
        -short + std::f64::consts::TAU
    } else {
        short
    };
    Side {
        t1,
        t2,
        verdict,
        far,
        spin: if long { -theta } else { theta },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
    }

    #[test]
    fn the_spiral_is_the_unrolled_line_to_opensims_tolerance() {
        let cyl = Cylinder {
            sided: false,
            finite: false,
        };
        let (r, p, s) = (0.3, [1.0, 0.2, -0.4], [-0.9, 0.1, 0.7]);
        let w = cyl.over(r, 0.0, p, s, true);
        assert_eq!(w.verdict, Verdict::Cuts);
        // unrolled, the shortest path is the straight line; OpenSim's tangent points are
        // within 0.1 degree of tangency, which lengthens it by at most about
        // L (0.1 degree)^2 / 2
        let total = dist(p, w.r1) + w.arc + dist(w.r2, s);
        let around = {
            let c = round([p[0], p[1]], [s[0], s[1]], r);
            c.a_p + r * c.theta + c.a_s
        };
        let want = (around * around + (s[2] - p[2]).powi(2)).sqrt();
        let excess = total - want;
        assert!(
            excess > -1e-14 && excess < want * TANGENCY * TANGENCY / 2.0,
            "{total} {want}"
        );
        // across the axis the tangent points are exact: on the circle, the piece to them
        // perpendicular to the radius
        for (x, t) in [(p, w.r1), (s, w.r2)] {
            let radial = t[0] * t[0] + t[1] * t[1];
            let along = (x[0] - t[0]) * t[0] + (x[1] - t[1]) * t[1];
            assert!((radial - r * r).abs() < 1e-14 && along.abs() < 1e-14);
        }
        // a short cylinder wraps only where a tangent point lies on its length
        let short = Cylinder {
            sided: false,
            finite: true,
        };
        assert_eq!(short.over(r, 2.0, p, s, true).verdict, Verdict::Cuts);
        let high = ([1.0, 0.2, 1.0], [-0.9, 0.1, 1.2]);
        assert_eq!(
            short.over(r, 2.0, high.0, high.1, true).verdict,
            Verdict::Cuts
        );
        assert_eq!(
            short.over(r, 0.5, high.0, high.1, true).verdict,
            Verdict::Misses
        );
    }

    #[test]
    fn a_side_wraps_as_opensims_rules() {
        let cyl = Cylinder {
            sided: true,
            finite: false,
        };
        let r = 0.5;
        // both ends off the side: round the side whatever the line does
        let far = cyl.over(r, 0.0, [-2.0, -1.0, 0.0], [-2.0, 1.0, 0.0], true);
        assert_eq!(far.verdict, Verdict::LongWay);
        assert!(far.r1[0] > 0.0 && far.r2[0] > 0.0);
        // an end on the side and the line cutting: the piece wraps there
        assert_eq!(
            cyl.over(r, 0.0, [0.3, -2.0, 0.0], [0.2, 2.0, 0.0], true)
                .verdict,
            Verdict::Cuts
        );
        // an end on the side, the line clearing the circle on it: straight
        assert_eq!(
            cyl.over(r, 0.0, [1.0, -2.0, 0.0], [1.2, 2.0, 0.0], true)
                .verdict,
            Verdict::Misses
        );
        // ends on opposite sides, the line's closest approach off the side: round it
        assert_eq!(
            cyl.over(r, 0.0, [1.0, -2.0, 0.0], [-3.0, 2.0, 0.0], true)
                .verdict,
            Verdict::LongWay
        );
    }

    /// OpenSim's WrapCylinder at random ends (`scripts/fixtures/sided_cylinder_opensim.py`,
    /// OpenSim 4.6): sides `+x` and `-y` and a short cylinder with none, each a path
    /// over that one surface.
    #[test]
    fn one_cylinder_equals_opensims() {
        use crate::fixture_json::parse_json;
        use crate::wrapping::{PathSurface, Pose, Shape, WrapPath};
        const FIXTURE: &str = include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/fixtures/muscles/sided_cylinder.json"
        ));
        let root = parse_json(FIXTURE);
        for cyl in root.get("cylinders").arr() {
            let quadrant = cyl.get("quadrant").str();
            // the surface's axes as the generator sets them: x along the side, z along
            // the cylinder's axis, y = z x x
            let e1: [f64; 3] = match quadrant {
                "+x" => [1.0, 0.0, 0.0],
                "-y" => [0.0, -1.0, 0.0],
                _ => [1.0, 0.0, 0.0],
            };
            let e2 = [-e1[1], e1[0], 0.0];
            let rotation = std::array::from_fn(|i| [e1[i], e2[i], [0.0, 0.0, 1.0][i]]);
            let surface = [PathSurface {
                shape: Shape::Cylinder(Cylinder {
                    sided: quadrant != "all",
                    finite: true,
                }),
                first: 0,
                last: 1,
            }];
            let path = WrapPath {
                points: 2,
                surfaces: &surface,
                coordinates: 0,
            };
            let pose = Pose {
                origin: [0.0; 3],
                rotation,
            };
            let sizes = [cyl.get("radius").num(), cyl.get("length").num()];
            let (mut wrapped, mut worst) = (0, 0.0f64);
            for c in cyl.get("cases").arr() {
                let end = |k: &str| -> [f64; 3] {
                    let v = c.get(k).arr();
                    [v[0].num(), v[1].num(), v[2].num()]
                };
                let l = path.length(&sizes, &[end("p"), end("s")], &[pose]);
                let theirs = c.get("path_points").num() > 2.0;
                assert_eq!(
                    l.wraps > 0,
                    theirs,
                    "{quadrant}: {:?} {:?}",
                    end("p"),
                    end("s")
                );
                wrapped += usize::from(theirs);
                worst = worst.max((l.length - c.get("length").num()).abs());
            }
            eprintln!("cylinder {quadrant}: {wrapped} of 300 wrap, lengths within {worst:.1e} m of OpenSim's");
            assert!(wrapped > 20 && worst < 1e-12, "{quadrant}: {worst:e}");
        }
    }
}
