//! Muscle path pieces wrapped over surfaces (`ir::Expr::Wrap`): the length of the
//! shortest path from one point to another that does not enter the surface.
//!
//! The two points are taken into the surface's own coordinates (its segment's frame,
//! less its centre); each surface kind ([`cylinder`], [`sphere`]) reduces its wrap to
//! the path round a circle in a plane ([`arc`]), where the tangent points are in
//! closed form, and is a switch (`Tape::select`) between the wrapped and the straight
//! length.  The length is continuous and smooth through lift-off (the arc's angle goes
//! to zero there), so the moment arms `-dL/dq` are continuous too; the only jumps are
//! where a point enters the surface (no wrap, as OpenSim) and, on a cylinder with a
//! side, where the path's sense round it turns over.

mod arc;
mod cylinder;
mod sphere;

use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir::SurfaceShape;
use symbolica::atom::{Atom, AtomCore};

/// The length of the piece from point `from` to point `to` (segment, point or `None`
/// for the centre of mass) over surface `surface` (segment, index).
pub fn piece_length(
    sy: &Symbols,
    from: (usize, Option<usize>),
    to: (usize, Option<usize>),
    surface: (usize, usize),
    tape: &mut Tape,
) -> Atom {
    let s = sy.surfaces[surface.0][surface.1].clone();
    let dim = sy.dim;
    let (origin, r) = sy
        .frames
        .get(surface.0)
        .cloned()
        .expect("segment frames built before the muscle lengths");
    let centre: Vec<Atom> = s.center.iter().map(|e| sy.expr(e, tape)).collect();
    let radius = sy.expr(&s.radius, tape);
    // a point relative to the surface's centre, in its segment's frame: R^T (p - o) - c
    let mut local = |pt: (usize, Option<usize>), end: &str| -> Vec<Atom> {
        let g = &sy.points[pt.0][pt.1.map_or(0, |p| p + 1)];
        (0..dim)
            .map(|j| {
                let mut acc = Atom::num(0) - centre[j].clone();
                for i in 0..dim {
                    acc = acc + r[i][j].clone() * (g[i].clone() - origin[i].clone());
                }
                tape.define(&format!("{}_{end}{}", s.name, ["x", "y", "z"][j]), acc)
            })
            .collect()
    };
    let p = local(from, "p");
    let q = local(to, "s");
    match s.shape {
        SurfaceShape::Cylinder => cylinder::length(&s, &p, &q, radius, sy, tape),
        SurfaceShape::Sphere => sphere::length(&s, &p, &q, radius, tape),
    }
}

/// `a . b` of atoms and numbers.
fn dot(a: &[Atom], b: &[f64]) -> Atom {
    let mut acc = Atom::num(0);
    for (x, y) in a.iter().zip(b) {
        if *y != 0.0 {
            acc = acc + x.clone() * crate::symbols::number(*y);
        }
    }
    acc
}

/// `|a - b|`.
fn distance(a: &[Atom], b: &[Atom]) -> Atom {
    let mut acc = Atom::num(0);
    for (x, y) in a.iter().zip(b) {
        let d = x.clone() - y.clone();
        acc = acc + d.clone() * d;
    }
    acc.pow(Atom::num(1) / Atom::num(2))
}
