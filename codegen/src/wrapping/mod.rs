//! Muscle path pieces wrapped over surfaces (`ir::Expr::Wrap`): the length of the
//! shortest path from one point to another that does not enter the surface.
//!
//! The two points are taken into the surface's own coordinates (its segment's frame,
//! less its centre); each surface kind ([`cylinder`], [`sphere`]) reduces its wrap to
//! the path round a circle in a plane ([`arc`]), where the tangent points are in
//! closed form, and is a switch (`Tape::select`) between the wrapped and the straight
//! length.  An [`ellipsoid`]'s path has no closed form: its length and derivatives
//! are a jet the runtime computes from the two points (`Tape::wrap_jet`).  The length
//! is continuous and smooth through lift-off (the arc's angle goes to zero there), so
//! the moment arms `-dL/dq` are continuous too; the only jumps are where a point
//! enters the surface (no wrap, as OpenSim).  Several surfaces whose ranges share
//! pieces are one [`path`] computed at run time, OpenSim's passes over them in turn;
//! so is a cylinder with a side, whose OpenSim rules are sign tests of its tangent
//! points rather than one sense of travel.

mod arc;
mod cylinder;
mod ellipsoid;
mod path;
mod sphere;

use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir::{self, SurfaceShape};
use symbolica::atom::{Atom, AtomCore};

/// One piece's wrap over a surface, as the surface kinds give it.
pub(super) struct Piece {
    pub straight: Atom,
    /// the wrapped length (valid where `wraps > 0`)
    pub wrapped: Atom,
    /// positive where the piece wraps (both points outside the surface aside)
    pub wraps: Atom,
    /// positive while both points are outside the surface
    pub outside: Atom,
    /// positive where the straight line cuts the surface (OpenSim's `mandatoryWrap`)
    pub cuts: Atom,
    /// a finite cylinder: positive while a tangent point lies on its length
    pub on_length: Option<Atom>,
}

/// The length of the run of pieces through `points` (segment, point or `None` for
/// the centre of mass) wrapped over `wraps`: one surface (segment, index) over all of
/// them is wrapped here, several go to [`path`].
///
/// Two points: their piece wraps wherever it would cut the surface.  More (a `wrap`
/// over a range of the path): the piece is chosen as OpenSim's `PathWrap` chooses
/// it (`GeometryPath::applyWrapObjects` with one surface, no side): the first piece
/// whose straight line cuts the surface, else none.  The choice is a chain of
/// switches, so the moment arms are the chosen piece's.
pub fn path_length(
    sy: &Symbols,
    points: &[(usize, Option<usize>)],
    wraps: &[ir::PathWrap],
    tape: &mut Tape,
) -> Atom {
    // a cylinder with a side goes to the run-time path too, even alone: OpenSim's side
    // rules (`WrapCylinder::wrapLine`) choose tangent points by their signs in ways the
    // closed form's single sense of travel does not follow (11% of random pieces)
    let sided = |w: &ir::PathWrap| {
        let s = &sy.surfaces[w.surface.0][w.surface.1];
        s.shape == SurfaceShape::Cylinder && s.side.is_some()
    };
    let surface = match wraps {
        [w] if w.first == 0 && w.last + 1 == points.len() && !sided(w) => w.surface,
        _ => return path::length(sy, points, wraps, tape),
    };
    let name = sy.surfaces[surface.0][surface.1].name.clone();
    if let [from, to] = points {
        // wrapped where it wraps and both points are outside, else straight
        let pc = piece(sy, *from, *to, surface, &name, tape);
        let on = tape.select(pc.wraps, pc.wrapped, pc.straight.clone());
        let on = tape.define(&format!("{name}_wrapped_or_straight"), on);
        let l = tape.select(pc.outside, on, pc.straight);
        return tape.define(&format!("{name}_piece"), l);
    }
    let pieces: Vec<Piece> = points
        .windows(2)
        .enumerate()
        .map(|(k, w)| piece(sy, w[0], w[1], surface, &format!("{name}{}", k + 1), tape))
        .collect();
    let mut straight = Atom::num(0);
    // (where it cuts, the added length)
    let mut choices = Vec::new();
    for (k, pc) in pieces.into_iter().enumerate() {
        let tag = format!("{name}{}", k + 1);
        straight = straight + pc.straight.clone();
        let mut cuts = tape.select(pc.outside.clone(), pc.cuts, Atom::num(-1));
        if let Some(on) = pc.on_length {
            cuts = tape.select(on, cuts, Atom::num(-1));
        }
        let cuts = tape.define(&format!("{tag}_cuts"), cuts);
        let added = tape.define(&format!("{tag}_added"), pc.wrapped - pc.straight);
        choices.push((cuts, added));
    }
    // the first piece that cuts the surface wraps over it (no side here: only a
    // cylinder's side makes a piece go the long way round, and those are wrapped at
    // run time)
    let mut added = Atom::num(0);
    for (cuts, a) in choices.iter().rev() {
        added = tape.select(cuts.clone(), a.clone(), added);
    }
    let added = tape.define(&format!("{name}_added"), added);
    tape.define(&format!("{name}_path"), straight + added)
}

/// The piece from point `from` to point `to` over surface `surface`, its quantities
/// named after `name`.
fn piece(
    sy: &Symbols,
    from: (usize, Option<usize>),
    to: (usize, Option<usize>),
    surface: (usize, usize),
    name: &str,
    tape: &mut Tape,
) -> Piece {
    let s = sy.surfaces[surface.0][surface.1].clone();
    let dim = sy.dim;
    let (origin, r) = sy
        .frames
        .get(surface.0)
        .cloned()
        .expect("segment frames built before the muscle lengths");
    let centre: Vec<Atom> = s.center.iter().map(|e| sy.expr(e, tape)).collect();
    // (an ellipsoid's first radius, unused there: its jet takes all three)
    let radius = sy.expr(&s.radii[0], tape);
    // a point relative to the surface's centre, in its segment's frame: R^T (p - o) - c
    let mut local = |pt: (usize, Option<usize>), end: &str| -> Vec<Atom> {
        let g = &sy.points[pt.0][pt.1.map_or(0, |p| p + 1)];
        (0..dim)
            .map(|j| {
                let mut acc = Atom::num(0) - centre[j].clone();
                for i in 0..dim {
                    acc = acc + r[i][j].clone() * (g[i].clone() - origin[i].clone());
                }
                tape.define(&format!("{name}_{end}{}", ["x", "y", "z"][j]), acc)
            })
            .collect()
    };
    let p = local(from, "p");
    let q = local(to, "s");
    match s.shape {
        SurfaceShape::Cylinder => cylinder::piece(&s, name, &p, &q, radius, sy, tape),
        SurfaceShape::Sphere => sphere::piece(name, &p, &q, radius, tape),
        SurfaceShape::Ellipsoid => ellipsoid::piece(&s, name, &p, &q, sy, tape),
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
