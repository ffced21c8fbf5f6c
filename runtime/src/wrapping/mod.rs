//! Wrapping surfaces whose paths have no closed form, computed at run time: the
//! generated code reads a piece's length and its exact derivatives as a *jet* of the
//! piece's two ends (in the surface's frame), and chains them with the ends'
//! kinematics, which it derives symbolically.
//!
//! - [`ellipsoid`]: OpenSim's ellipsoid wrap.
//! - [`closest_point`]: the point of an ellipsoid nearest a given point.
//!
//! A jet is `[f64; JET_PARTS]`: the length `L`, its gradient with respect to the six
//! coordinates `(p1, p2)`, the upper triangle of its Hessian row by row
//! ([`hessian_part`]), then `+-1` flags: the piece wraps, both ends are outside.  The
//! length is the straight one where the piece does not wrap.  One state's jet is
//! computed once: the generated functions of a state (lengths, moment arms, forcing,
//! the Jacobian) ask for it in turn, and a small cache per thread answers repeats.

pub mod closest_point;
pub mod ellipsoid;

pub use ellipsoid::{Ellipsoid, Method, Wrap};

use nalgebra::{Const, U1};
use num_dual::{Derivative, Dual2SVec64, DualNum, DualSVec64};
use std::cell::RefCell;

/// A number the wraps compute with: `f64`, or a dual number carrying derivatives
/// (whose comparisons and branches read its value).
pub trait Jet: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Jet for T {}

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
        if let Some(e) = c
            .entries
            .iter()
            .find(|e| e.order >= order && e.args == *args)
        {
            return e.jet;
        }
        let jet = compute(args, order);
        let slot = c.next;
        c.next = (c.next + 1) % CACHE_ENTRIES;
        if c.entries.len() < CACHE_ENTRIES {
            c.entries.push(Entry {
                args: *args,
                order,
                jet,
            });
        } else {
            c.entries[slot] = Entry {
                args: *args,
                order,
                jet,
            };
        }
        jet
    })
}

fn compute(args: &[f64; ELLIPSOID_ARGS], order: u8) -> [f64; JET_PARTS] {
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
    let w = e.wrap([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    out[0] = w.length;
    out[WRAPS_PART] = if w.wraps { 1.0 } else { -1.0 };
    out[OUTSIDE_PART] = if w.outside { 1.0 } else { -1.0 };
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

const CACHE_ENTRIES: usize = 8;

struct Entry {
    args: [f64; ELLIPSOID_ARGS],
    order: u8,
    jet: [f64; JET_PARTS],
}

#[derive(Default)]
struct Cache {
    entries: Vec<Entry>,
    next: usize,
}

thread_local! {
    static CACHE: RefCell<Cache> = RefCell::new(Cache::default());
}
