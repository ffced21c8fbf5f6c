//! A path over several surfaces in turn, as OpenSim's `GeometryPath::applyWrapObjects`
//! computes it (OpenSim 4, Apache 2.0; its decisions re-made here on our own code):
//! where two surfaces' ranges share a piece, each surface's wrap starts from the path
//! as the others left it, their tangent points among its points.
//!
//! A pass takes the surfaces in order.  Each first leaves the path, then tries the
//! pieces of its range that are not another surface's arc: the first whose line cuts
//! it is taken (`mandatoryWrap`), else of the pieces a side makes go the long way
//! round, the one that lengthens the path least; its tangent points go into the path.
//! With two or more surfaces the passes repeat, at most 8, until the path's length
//! changes by less than 0.5 mm (OpenSim's rule, kept so that a transcribed model keeps
//! its lengths: the last pass is not a fixed point); after the first pass, if the
//! first surface missed and the second had an end inside it, the two trade places.
//!
//! The path is generic over [`Jet`], so the length carries its exact derivatives
//! through the passes (the branches are taken on the values): those of the length of
//! OpenSim's construction, which is piecewise smooth, with jumps where a decision
//! changes (a piece that starts or stops cutting a surface, a pass more or less).

use super::circle::Verdict;
use super::cylinder::Cylinder;
use super::ellipsoid::Ellipsoid;
use super::vec3::distance;
use super::{sphere, Jet, Over};

/// The path's constant description: how many fixed points it has and its surfaces in
/// OpenSim's order (the generated code holds one per such path as a `static`).
#[derive(Clone, Copy, Debug)]
pub struct WrapPath<'a> {
    /// the fixed points, origin to insertion
    pub points: usize,
    pub surfaces: &'a [PathSurface],
    /// the coordinates whose derivatives the arguments carry (at most
    /// [`MAX_COORDINATES`])
    pub coordinates: usize,
}

/// The most coordinates a path's derivatives are taken in.
pub const MAX_COORDINATES: usize = 6;

/// A surface of a [`WrapPath`] and the range of fixed points it wraps (first and
/// last, inclusive: OpenSim's `PathWrap` `range`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathSurface {
    pub shape: Shape,
    pub first: usize,
    pub last: usize,
}

/// A surface's kind and switches; its sizes are among the arguments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// sizes: radius, and the length if finite
    Cylinder(Cylinder),
    /// size: radius
    Sphere,
    /// sizes: the three radii (the `radii` of the value are not read)
    Ellipsoid(Ellipsoid),
}

impl Shape {
    /// How many sizes the surface has among the arguments.
    pub const fn sizes(&self) -> usize {
        match self {
            Shape::Cylinder(c) => 1 + c.finite as usize,
            Shape::Sphere => 1,
            Shape::Ellipsoid(_) => 3,
        }
    }
}

/// Where a surface sits in the path's frame: `x = origin + rotation y` for `y` in the
/// surface's own coordinates (`rotation` row-major).
#[derive(Clone, Copy, Debug)]
pub struct Pose<T> {
    pub origin: [T; 3],
    pub rotation: [[T; 3]; 3],
}

impl<T: Jet> Pose<T> {
    fn to_surface(&self, x: [T; 3]) -> [T; 3] {
        let d = [0, 1, 2].map(|i| x[i] - self.origin[i]);
        [0, 1, 2].map(|j| {
            d[0] * self.rotation[0][j] + d[1] * self.rotation[1][j] + d[2] * self.rotation[2][j]
        })
    }
    fn from_surface(&self, y: [T; 3]) -> [T; 3] {
        [0, 1, 2].map(|i| {
            self.origin[i]
                + self.rotation[i][0] * y[0]
                + self.rotation[i][1] * y[1]
                + self.rotation[i][2] * y[2]
        })
    }
}

/// The path's length, how many surfaces it wraps, and how many passes it took.
#[derive(Clone, Copy, Debug)]
pub struct Length<T> {
    pub length: T,
    pub wraps: usize,
    pub passes: usize,
}

/// A point of the current path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Node {
    Fixed(usize),
    /// surface `s`'s first or second tangent point
    First(usize),
    Second(usize),
}

impl Node {
    fn surface(self) -> Option<usize> {
        match self {
            Node::Fixed(_) => None,
            Node::First(s) | Node::Second(s) => Some(s),
        }
    }
}

/// OpenSim's bound on the passes, and the change of length that ends them (m).
const MAX_PASSES: usize = 8;
const SETTLED: f64 = 0.0005;

impl WrapPath<'_> {
    /// How many sizes the surfaces have (the arguments' first values).
    pub fn sizes(&self) -> usize {
        self.surfaces.iter().map(|s| s.shape.sizes()).sum()
    }

    /// How many inputs follow the sizes: each point's position (3), then each surface's
    /// pose (origin 3, rotation 9).
    pub fn inputs(&self) -> usize {
        3 * self.points + 12 * self.surfaces.len()
    }

    /// The path through `points` (in the path's frame) over the surfaces at `poses`,
    /// of sizes `sizes`.
    pub fn length<T: Jet>(&self, sizes: &[f64], points: &[[T; 3]], poses: &[Pose<T>]) -> Length<T> {
        let m = self.surfaces.len();
        let mut at = Vec::with_capacity(m);
        let mut k = 0;
        for s in self.surfaces {
            at.push(k);
            k += s.shape.sizes();
        }
        let mut path: Vec<Node> = (0..self.points).map(Node::Fixed).collect();
        // each surface's tangent points (in the path's frame) and arc, while it wraps
        let mut wrap: Vec<Option<([T; 3], [T; 3], T)>> = vec![None; m];
        let position = |n: Node, wrap: &[Option<([T; 3], [T; 3], T)>]| match n {
            Node::Fixed(i) => points[i],
            Node::First(s) => wrap[s].expect("a tangent point on the path").0,
            Node::Second(s) => wrap[s].expect("a tangent point on the path").1,
        };
        // where the length reads a tangent point: where it was when first read
        // (OpenSim caches a point's place in ground per state, and moving a tangent
        // point in a later pass does not renew it)
        let mut seen: Vec<[Option<[T; 3]>; 2]> = vec![[None, None]; m];
        let mut read = |n: Node, wrap: &[Option<([T; 3], [T; 3], T)>]| -> [T; 3] {
            let x = position(n, wrap);
            match n {
                Node::Fixed(_) => x,
                Node::First(s) => *seen[s][0].get_or_insert(x),
                Node::Second(s) => *seen[s][1].get_or_insert(x),
            }
        };
        let remove = |path: &mut Vec<Node>, s: usize| {
            if let Some(j) = path.iter().position(|&n| n == Node::First(s)) {
                path.drain(j..j + 2);
            }
        };
        let mut order: Vec<usize> = (0..m).collect();
        let mut verdicts = vec![Verdict::Misses; m];
        let passes = if m < 2 { 1 } else { MAX_PASSES };
        let mut last = f64::INFINITY;
        let mut length = T::from(0.0);
        let mut done = 0;
        for pass in 0..passes {
            done = pass + 1;
            for i in 0..m {
                let w = order[i];
                let surface = &self.surfaces[w];
                verdicts[i] = Verdict::Misses;
                remove(&mut path, w);
                wrap[w] = None;
                let start = path
                    .iter()
                    .position(|&n| n == Node::Fixed(surface.first))
                    .expect("fixed points stay on the path");
                let end = path
                    .iter()
                    .position(|&n| n == Node::Fixed(surface.last))
                    .expect("fixed points stay on the path");
                let mut best: Option<(usize, Over<T>)> = None;
                let mut least = f64::INFINITY;
                for pt1 in start..end {
                    let (n1, n2) = (path[pt1], path[pt1 + 1]);
                    if n1.surface().is_some() && n1.surface() == n2.surface() {
                        continue; // another surface's arc
                    }
                    let (x1, x2) = (position(n1, &wrap), position(n2, &wrap));
                    let pose = &poses[w];
                    let local =
                        self.over(w, &sizes[at[w]..], pose.to_surface(x1), pose.to_surface(x2));
                    verdicts[i] = local.verdict;
                    let over = Over {
                        r1: pose.from_surface(local.r1),
                        r2: pose.from_surface(local.r2),
                        ..local
                    };
                    match over.verdict {
                        Verdict::Cuts => {
                            best = Some((pt1, over));
                            break;
                        }
                        Verdict::LongWay => {
                            let (y1, y2) = (read(n1, &wrap), read(n2, &wrap));
                            let change = (distance(y1, over.r1) + over.arc + distance(over.r2, y2)
                                - distance(y1, y2))
                            .re();
                            if change < least {
                                least = change;
                                best = Some((pt1, over));
                            }
                        }
                        Verdict::Misses | Verdict::Inside => {}
                    }
                }
                if let Some((pt1, over)) = best {
                    path.insert(pt1 + 1, Node::First(w));
                    path.insert(pt1 + 2, Node::Second(w));
                    wrap[w] = Some((over.r1, over.r2, over.arc));
                }
            }
            length = T::from(0.0);
            for j in 1..path.len() {
                let (n1, n2) = (path[j - 1], path[j]);
                length += match (n1, n2) {
                    (Node::First(a), Node::Second(b)) if a == b => wrap[a].expect("wraps").2,
                    _ => distance(read(n1, &wrap), read(n2, &wrap)),
                };
            }
            if (length.re() - last).abs() < SETTLED {
                break;
            }
            last = length.re();
            if pass == 0
                && m > 1
                && verdicts[0] == Verdict::Misses
                && verdicts[1] == Verdict::Inside
            {
                // (OpenSim sets the order to the second, then the first, and takes the
                // first surface's points off the path)
                order[0] = 1;
                order[1] = 0;
                remove(&mut path, 0);
                wrap[0] = None;
            }
        }
        Length {
            length,
            wraps: wrap.iter().filter(|w| w.is_some()).count(),
            passes: done,
        }
    }

    /// Surface `w`'s piece from `p` to `s` (its own coordinates), of sizes `sizes`.
    fn over<T: Jet>(&self, w: usize, sizes: &[f64], p: [T; 3], s: [T; 3]) -> Over<T> {
        match &self.surfaces[w].shape {
            Shape::Cylinder(c) => {
                let half = if c.finite {
                    0.5 * sizes[1]
                } else {
                    f64::INFINITY
                };
                c.over(sizes[0], half, p, s, self.surfaces.len() > 1)
            }
            Shape::Sphere => sphere::over(sizes[0], p, s),
            Shape::Ellipsoid(e) => Ellipsoid {
                radii: [sizes[0], sizes[1], sizes[2]],
                ..*e
            }
            .over(p, s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrapping::{hessian_part, path_jet};

    const TWO_SPHERES: [PathSurface; 2] = [
        PathSurface {
            shape: Shape::Sphere,
            first: 0,
            last: 2,
        },
        PathSurface {
            shape: Shape::Sphere,
            first: 0,
            last: 2,
        },
    ];

    /// The great circle's wrap from `p` to `s` round a sphere of radius `r` at `c`:
    /// both tangents and the arc between their points, by the textbook's formula.
    fn great_circle(p: [f64; 3], s: [f64; 3], c: [f64; 3], r: f64) -> f64 {
        let d = |a: [f64; 3]| [a[0] - c[0], a[1] - c[1], a[2] - c[2]];
        let n = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let (dp, ds) = (d(p), d(s));
        let gamma = ((dp[0] * ds[0] + dp[1] * ds[1] + dp[2] * ds[2]) / (n(dp) * n(ds))).acos();
        let (bp, bs) = ((r / n(dp)).acos(), (r / n(ds)).acos());
        (n(dp).powi(2) - r * r).sqrt() + (n(ds).powi(2) - r * r).sqrt() + r * (gamma - bp - bs)
    }

    fn pose(c: [f64; 3]) -> Pose<f64> {
        Pose {
            origin: c,
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    #[test]
    fn two_spheres_on_their_own_pieces_wrap_each_as_alone() {
        let path = WrapPath {
            points: 3,
            surfaces: &TWO_SPHERES,
            coordinates: 0,
        };
        let pts = [[-1.0, 0.1, 0.0], [0.0, 0.05, 0.02], [1.0, 0.12, -0.01]];
        let (ca, cb, r) = ([-0.5, 0.0, 0.0], [0.5, 0.0, 0.01], 0.2);
        let l = path.length(&[r, r], &pts, &[pose(ca), pose(cb)]);
        let want = great_circle(pts[0], pts[1], ca, r) + great_circle(pts[1], pts[2], cb, r);
        assert_eq!(l.wraps, 2);
        // the second pass leaves the path as the first did, so it stops there
        assert_eq!(l.passes, 2);
        assert!((l.length - want).abs() < 1e-14, "{} {want}", l.length);
    }

    #[test]
    fn the_jet_equals_differences_of_its_length() {
        let path = WrapPath {
            points: 3,
            surfaces: &TWO_SPHERES,
            coordinates: 2,
        };
        // inputs moving linearly and quadratically with two coordinates
        let base: Vec<f64> = {
            let mut v = vec![0.2, 0.25];
            v.extend([-1.0, 0.1, 0.0, 0.0, 0.05, 0.02, 1.0, 0.12, -0.01]);
            for c in [[-0.5, 0.0, 0.0], [0.5, 0.0, 0.01]] {
                v.extend(c);
                v.extend([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
            }
            v
        };
        let n = path.inputs();
        let g: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                [
                    0.01 * ((i * 7) % 5) as f64 - 0.02,
                    0.015 * ((i * 3) % 4) as f64 - 0.02,
                ]
            })
            .collect();
        let h: Vec<[f64; 3]> = (0..n)
            .map(|i| [0.003 * ((i * 5) % 3) as f64, -0.002, 0.001 * (i % 4) as f64])
            .collect();
        let at = |c: [f64; 2]| -> Vec<f64> {
            let mut v = base.clone();
            for i in 0..n {
                let x = &mut v[2 + i];
                *x += g[i][0] * c[0] + g[i][1] * c[1];
                *x += 0.5 * h[i][0] * c[0] * c[0]
                    + h[i][1] * c[0] * c[1]
                    + 0.5 * h[i][2] * c[1] * c[1];
            }
            v
        };
        let mut args = at([0.0, 0.0]);
        args.extend(g.iter().flatten());
        args.extend(h.iter().flatten());
        let jet = path_jet(&path, &args);
        let pts = |v: &[f64]| -> Vec<[f64; 3]> {
            (0..3)
                .map(|p| [v[2 + 3 * p], v[3 + 3 * p], v[4 + 3 * p]])
                .collect()
        };
        let poses = |v: &[f64]| -> Vec<Pose<f64>> {
            (0..2)
                .map(|s| {
                    let b = 11 + 12 * s;
                    Pose {
                        origin: [v[b], v[b + 1], v[b + 2]],
                        rotation: [0, 1, 2].map(|r| [0, 1, 2].map(|c| v[b + 3 + 3 * r + c])),
                    }
                })
                .collect()
        };
        let len = |c: [f64; 2]| path.length(&base[..2], &pts(&at(c)), &poses(&at(c))).length;
        let e = 1e-4;
        let unit = |a: usize| if a == 0 { [e, 0.0] } else { [0.0, e] };
        for a in 0..2 {
            let (p, m) = (unit(a), unit(a).map(|x| -x));
            let fd = (len(p) - len(m)) / (2.0 * e);
            assert!((jet[1 + a] - fd).abs() < 1e-7, "d{a}: {} {fd}", jet[1 + a]);
            for b in 0..2 {
                let ub = unit(b);
                let shift = |c: [f64; 2], s: f64| [c[0] + s * ub[0], c[1] + s * ub[1]];
                let fd2 = (len(shift(p, 1.0)) - len(shift(p, -1.0)) - len(shift(m, 1.0))
                    + len(shift(m, -1.0)))
                    / (4.0 * e * e);
                let hj = jet[hessian_part(a, b)];
                assert!(
                    (hj - fd2).abs() < 1e-5 * (1.0 + fd2.abs()),
                    "d{a}{b}: {hj} {fd2}"
                );
            }
        }
        assert_eq!(jet[crate::wrapping::PATH_WRAPS_PART], 2.0);
    }
}
