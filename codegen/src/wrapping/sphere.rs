//! A sphere (OpenSim's `WrapSphere`, unconstrained): the shortest path over it lies in
//! the plane through the two points and the centre, a great circle's arc, so the wrap
//! is [`super::arc`]'s in that plane with the points' distances from the centre and
//! the angle between them (`|P x S|` and `P . S`).  In a planar model it is the circle.

use super::{arc::arc, distance, Piece};
use crate::tape::Tape;
use symbolica::atom::{Atom, AtomCore};

pub(super) fn piece(name: &str, p: &[Atom], q: &[Atom], r: Atom, tape: &mut Tape) -> Piece {
    let half = Atom::num(1) / Atom::num(2);
    let norm2 = |v: &[Atom]| {
        v.iter()
            .fold(Atom::num(0), |acc, x| acc + x.clone() * x.clone())
    };
    // in the plane of P, S and the centre: P on the first axis, S at its angle
    let rho2_p = tape.define(&format!("{name}_rho2_p"), norm2(p));
    let rho_p = tape.define(&format!("{name}_rho_p"), rho2_p.clone().pow(half.clone()));
    let pdots = p
        .iter()
        .zip(q)
        .fold(Atom::num(0), |acc, (a, b)| acc + a.clone() * b.clone());
    let pdots = tape.define(&format!("{name}_pdots"), pdots);
    // |P x S| by Lagrange's identity, under |.| since round-off can leave the square
    // slightly negative where P, S and the centre are in line
    let cross2 = norm2(q) * rho2_p - pdots.clone() * pdots.clone();
    let cross = tape.abs(cross2).pow(half);
    let cross = tape.define(&format!("{name}_pxs"), cross);
    let sx = pdots / rho_p.clone();
    let sy = cross / rho_p.clone();
    let c = arc(name, [rho_p, Atom::num(0)], [sx, sy], &r, tape);
    let straight = tape.define(&format!("{name}_straight"), distance(p, q));
    Piece {
        straight,
        wrapped: tape.define(&format!("{name}_around"), c.a_p + r * c.theta + c.a_s),
        wraps: c.wraps,
        outside: c.outside,
        cuts: c.cuts,
        on_length: None,
    }
}
