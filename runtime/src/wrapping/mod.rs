//! Wrapping surfaces whose paths have no closed form, computed at run time: the
//! generated code reads a piece's length and its exact derivatives as a *jet* of the
//! piece's two ends (in the surface's frame), and chains them with the ends'
//! kinematics, which it derives symbolically.
//!
//! - [`ellipsoid`]: OpenSim's ellipsoid wrap.
//! - [`closest_point`]: the point of an ellipsoid nearest a given point.
//! - [`tangent_point`]: the tangent point from an end to an ellipsoid, in a plane.
//! - [`polyline`]: the length over an ellipsoid between two tangent points.
//! - [`path`]: a path over several surfaces in turn (OpenSim's iteration), with
//!   [`circle`], [`cylinder`] and [`sphere`] for its pieces (a single cylinder or
//!   sphere is wrapped symbolically by the generator instead).
//!
//! A jet is `[f64; JET_PARTS]`: the length `L`, its gradient with respect to the six
//! coordinates `(p1, p2)`, the upper triangle of its Hessian row by row
//! ([`hessian_part`]), then `+-1` flags: the piece wraps, both ends are outside.  The
//! length is the straight one where the piece does not wrap.  One state's jet is
//! computed once: the generated functions of a state (lengths, moment arms, forcing,
//! the Jacobian) ask for it in turn, and a small cache per thread answers repeats.
//!
//! A path over several surfaces ([`path_jet`]) depends on many inputs (its points and
//! the surfaces' poses), so its jet is over the model's coordinates instead: the
//! generated code gives each input's derivatives with respect to them, and the path
//! carries those through as dual numbers.

pub mod circle;
pub mod closest_point;
pub mod cylinder;
pub mod ellipsoid;
mod jet_cache;
pub mod path;
pub mod polyline;
pub mod sphere;
pub mod tangent_point;
mod vec3;

pub use circle::Verdict;
pub use cylinder::Cylinder;
pub use ellipsoid::{Ellipsoid, Method, Wrap};
pub use path::{PathSurface, Pose, Shape, WrapPath, MAX_COORDINATES};

use jet_cache::JetCache;
use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual2SVec64, DualNum, DualSVec64};
use std::cell::RefCell;

/// A number the wraps compute with: `f64`, or a dual number carrying derivatives
/// (whose comparisons and branches read its value).
pub trait Jet: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Jet for T {}

/// A piece over a surface in a path over several: the verdict, the tangent points
/// (where it wraps) and the length along the surface between them.
#[derive(Clone, Copy, Debug)]
pub struct Over<T> {
    pub verdict: Verdict,
    pub r1: [T; 3],
    pub r2: [T; 3],
    pub arc: T,
}

/// The parts of a jet (see the module's documentation).
pub const JET_PARTS: usize = 30;
/// The part holding `+-1`: the piece wraps.
pub const WRAPS_PART: usize = 28;
/// The part holding `+-1`: both ends are outside the surface.
pub const OUTSIDE_PART: usize = 29;
/// An ellipsoid jet's arguments: radii (3), the side's axis (`0..3`, or `-1` for
/// none) and sign, the method ([`Method::code`]), the first end (3), the second end (3).
pub const ELLIPSOID_ARGS: usize = 12;
/// Where the ends' six coordinates start among the arguments (those before are
/// constants of the surface).
pub const ELLIPSOID_ENDS_AT: usize = 6;

/// The part of `d2L / dx_i dx_j` (`i, j < 6`, either order).
pub const fn hessian_part(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    // row i starts after 6 + 5 + ... + (7 - i) entries: i (13 - i) / 2
    7 + i * (13 - i) / 2 + (j - i)
}

/// The ellipsoid jet of order `order` (0: value; 1: and gradient; 2: and Hessian;
/// the parts above the order are zero).
pub fn ellipsoid_jet(args: &[f64; ELLIPSOID_ARGS], order: u8) -> [f64; JET_PARTS] {
    CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if let Some(jet) = c.get(|k| k == args, order) {
            return jet;
        }
        let jet = compute(args, order, c.plain(|k| k == args));
        c.put(*args, order, jet);
        jet
    })
}

fn compute(
    args: &[f64; ELLIPSOID_ARGS],
    order: u8,
    plain: Option<[f64; JET_PARTS]>,
) -> [f64; JET_PARTS] {
    let side = (args[3] >= 0.0).then(|| (args[3] as usize, args[4]));
    let e = Ellipsoid {
        radii: [args[0], args[1], args[2]],
        side,
        method: Method::from_code(args[5]),
    };
    let x: [f64; 6] = std::array::from_fn(|i| args[ELLIPSOID_ENDS_AT + i]);
    let mut out = [0.0; JET_PARTS];
    // the value and the flags always from the plain run, so that they do not depend on
    // the order asked for first (a dual run's value can differ in the last bit)
    match plain {
        Some(p) => {
            out[0] = p[0];
            out[WRAPS_PART] = p[WRAPS_PART];
            out[OUTSIDE_PART] = p[OUTSIDE_PART];
        }
        None => {
            let w = e.wrap([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
            out[0] = w.length;
            out[WRAPS_PART] = if w.wraps { 1.0 } else { -1.0 };
            out[OUTSIDE_PART] = if w.outside { 1.0 } else { -1.0 };
        }
    }
    match order {
        0 => {}
        1 => {
            let v: [DualSVec64<6>; 6] = std::array::from_fn(|i| {
                let mut d = DualSVec64::from_re(x[i]);
                d.eps = Derivative::derivative_generic(Const::<6>, U1, i);
                d
            });
            let w = e.wrap([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
            let g = w.length.eps.unwrap_generic(Const::<6>, U1);
            out[1..7].copy_from_slice(g.as_slice());
        }
        _ => {
            let v: [Dual2SVec64<6>; 6] = std::array::from_fn(|i| {
                let mut d = Dual2SVec64::from_re(x[i]);
                d.v1 = Derivative::derivative_generic(U1, Const::<6>, i);
                d
            });
            let w = e.wrap([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
            let g = w.length.v1.unwrap_generic(U1, Const::<6>);
            let h = w.length.v2.unwrap_generic(Const::<6>, Const::<6>);
            out[1..7].copy_from_slice(g.as_slice());
            for i in 0..6 {
                for j in i..6 {
                    out[hessian_part(i, j)] = h[(i, j)];
                }
            }
        }
    }
    out
}

thread_local! {
    static CACHE: RefCell<JetCache<[f64; ELLIPSOID_ARGS]>> = RefCell::default();
}

/// The part of a path's jet holding how many surfaces it wraps.
pub const PATH_WRAPS_PART: usize = 28;
/// The part of a path's jet holding how many passes OpenSim's iteration took.
pub const PATH_PASSES_PART: usize = 29;

/// The jet of a path over several surfaces ([`path::WrapPath`]): its length `L`, then
/// (order 1) `dL/dc_a` at part `1 + a` for its coordinates `c_a`, then (order 2)
/// `d2L/dc_a dc_b` at part [`hessian_part`]`(a, b)`; the surfaces wrapped at
/// [`PATH_WRAPS_PART`], the passes at [`PATH_PASSES_PART`].
///
/// `args` are the surfaces' sizes, the inputs' values (each point, then each surface's
/// pose: origin, rotation row-major), then for order 1 each input's derivatives with
/// respect to the coordinates (input by input), then for order 2 its second
/// derivatives (upper triangle row by row, input by input); the order is the one their
/// number gives.
pub fn path_jet(path: &WrapPath, args: &[f64]) -> [f64; JET_PARTS] {
    let k = path.coordinates;
    assert!(
        k <= MAX_COORDINATES,
        "a wrap path's derivatives are in at most {MAX_COORDINATES} coordinates"
    );
    let values = path.sizes() + path.inputs();
    let n = path.inputs();
    let order = if args.len() == values {
        0
    } else if args.len() == values + n * k {
        1
    } else if args.len() == values + n * k + n * k * (k + 1) / 2 {
        2
    } else {
        panic!(
            "a wrap path's jet takes {values}, {} or {} arguments, not {}",
            values + n * k,
            values + n * k + n * k * (k + 1) / 2,
            args.len()
        )
    };
    let key = (
        path as *const WrapPath as usize,
        path.surfaces.as_ptr() as usize,
    );
    // a path's description (where it is) and its inputs' values
    let same =
        |k: &(usize, usize, Vec<f64>)| k.0 == key.0 && k.1 == key.1 && k.2[..] == args[..values];
    PATH_CACHE.with(|c| {
        let mut c = c.borrow_mut();
        if let Some(jet) = c.get(same, order) {
            return jet;
        }
        let jet = path_compute(path, args, order, c.plain(same));
        c.put((key.0, key.1, args[..values].to_vec()), order, jet);
        jet
    })
}

fn path_compute(
    path: &WrapPath,
    args: &[f64],
    order: u8,
    plain: Option<[f64; JET_PARTS]>,
) -> [f64; JET_PARTS] {
    let nsizes = path.sizes();
    let (sizes, rest) = args.split_at(nsizes);
    let mut out = [0.0; JET_PARTS];
    // the value and the counts from the plain run (as for the ellipsoid), unless a
    // lower order's has them
    match plain {
        Some(p) => {
            out[0] = p[0];
            out[PATH_WRAPS_PART] = p[PATH_WRAPS_PART];
            out[PATH_PASSES_PART] = p[PATH_PASSES_PART];
        }
        None => {
            let plain = path_run(path, sizes, |i| rest[i]);
            out[0] = plain.length;
            out[PATH_WRAPS_PART] = plain.wraps as f64;
            out[PATH_PASSES_PART] = plain.passes as f64;
        }
    }
    if order == 0 {
        return out;
    }
    macro_rules! by_coordinates {
        ($($k:literal)*) => {
            match path.coordinates {
                $($k => path_derivatives::<$k>(path, sizes, rest, order, &mut out),)*
                _ => {}
            }
        };
    }
    by_coordinates!(1 2 3 4 5 6);
    out
}

/// The path run with inputs `input(i)` (of any [`Jet`]).
fn path_run<T: Jet>(path: &WrapPath, sizes: &[f64], input: impl Fn(usize) -> T) -> path::Length<T> {
    let points: Vec<[T; 3]> = (0..path.points)
        .map(|p| [0, 1, 2].map(|c| input(3 * p + c)))
        .collect();
    let at = 3 * path.points;
    let poses: Vec<Pose<T>> = (0..path.surfaces.len())
        .map(|s| {
            let b = at + 12 * s;
            Pose {
                origin: [0, 1, 2].map(|c| input(b + c)),
                rotation: [0, 1, 2].map(|r| [0, 1, 2].map(|c| input(b + 3 + 3 * r + c))),
            }
        })
        .collect();
    path.length(sizes, &points, &poses)
}

/// The derivatives of a path in `K` coordinates into `out` (see [`path_jet`]).
fn path_derivatives<const K: usize>(
    path: &WrapPath,
    sizes: &[f64],
    rest: &[f64],
    order: u8,
    out: &mut [f64; JET_PARTS],
) {
    use nalgebra::{SMatrix, SVector};
    let n = path.inputs();
    let (values, rest) = rest.split_at(n);
    let (grads, hessians) = rest.split_at(n * K);
    let grad = |i: usize| SVector::<f64, K>::from_fn(|a, _| grads[i * K + a]);
    if order == 1 {
        let l = path_run(path, sizes, |i| {
            let mut d = DualSVec64::<K>::from_re(values[i]);
            d.eps = Derivative::some(grad(i));
            d
        });
        let g = l.length.eps.unwrap_generic(Const::<K>, U1);
        for a in 0..K {
            out[1 + a] = g[a];
        }
        return;
    }
    let tri = K * (K + 1) / 2;
    let l = path_run(path, sizes, |i| {
        let mut d = Dual2SVec64::<K>::from_re(values[i]);
        d.v1 = Derivative::some(grad(i).transpose());
        let mut h = SMatrix::<f64, K, K>::zeros();
        let mut at = i * tri;
        for a in 0..K {
            for b in a..K {
                h[(a, b)] = hessians[at];
                h[(b, a)] = hessians[at];
                at += 1;
            }
        }
        d.v2 = Derivative::some(h);
        d
    });
    let g = l.length.v1.unwrap_generic(U1, Const::<K>);
    let h = l.length.v2.unwrap_generic(Const::<K>, Const::<K>);
    for a in 0..K {
        out[1 + a] = g[a];
        for b in a..K {
            out[hessian_part(a, b)] = h[(a, b)];
        }
    }
}

thread_local! {
    static PATH_CACHE: RefCell<JetCache<(usize, usize, Vec<f64>)>> = RefCell::default();
}

/// The derivative of a path over several surfaces along one variation of its inputs
/// (`args`: the sizes, the inputs' values, then each input's variation): for
/// variations that are not the coordinates' (a body's virtual rigid motion, which the
/// joint reactions take the muscles' wrenches from).  Returns the length and its
/// derivative.
pub fn path_tangent(path: &WrapPath, args: &[f64]) -> [f64; 2] {
    let nsizes = path.sizes();
    let n = path.inputs();
    assert_eq!(
        args.len(),
        nsizes + 2 * n,
        "a wrap path's tangent takes its sizes, its inputs and their variations"
    );
    let (sizes, rest) = args.split_at(nsizes);
    let (values, variations) = rest.split_at(n);
    let l = path_run(path, sizes, |i| {
        num_dual::Dual64::new(values[i], variations[i])
    });
    [l.length.re, l.length.eps]
}
