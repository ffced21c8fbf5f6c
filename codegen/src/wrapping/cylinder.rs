//! A cylinder (OpenSim's `WrapCylinder`): the points' components across the axis
//! wrap round its circle ([`super::arc`]); along the axis the shortest path is a helix,
//! straight on the cylinder unrolled together with the two tangent planes, so the
//! wrapped length is `sqrt((a_P + R theta + a_S)^2 + (z_S - z_P)^2)`.  A cylinder of
//! finite length wraps while either tangent point lies on it (OpenSim's rule).  In a
//! planar model the cylinder's axis is the plane's normal: the circle itself.

use super::{arc::arc, distance, dot, Piece};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir::Surface;
use symbolica::atom::{Atom, AtomCore};

pub(super) fn piece(
    s: &Surface,
    name: &str,
    p: &[Atom],
    q: &[Atom],
    r: Atom,
    sy: &Symbols,
    tape: &mut Tape,
) -> Piece {
    let dim = p.len();
    // the plane's axes: x any direction across the axis, y = axis x x (a cylinder with
    // a side is wrapped at run time, `super::path`)
    let e1 = across(&s.axis);
    let a = s.axis;
    let e2 = [
        a[1] * e1[2] - a[2] * e1[1],
        a[2] * e1[0] - a[0] * e1[2],
        a[0] * e1[1] - a[1] * e1[0],
    ];
    let plane = |v: &[Atom], tape: &mut Tape, end: &str| -> [Atom; 2] {
        [
            tape.define(&format!("{name}_{end}1"), dot(v, &e1[..dim])),
            tape.define(&format!("{name}_{end}2"), dot(v, &e2[..dim])),
        ]
    };
    let pp = plane(p, tape, "p");
    let qq = plane(q, tape, "s");
    let c = arc(name, pp, qq, &r, tape);
    let around = tape.define(
        &format!("{name}_around"),
        c.a_p.clone() + r.clone() * c.theta.clone() + c.a_s.clone(),
    );
    let straight = tape.define(&format!("{name}_straight"), distance(p, q));
    let mut wraps = c.wraps;
    let mut on_length = None;
    let wrapped = if dim == 3 {
        let zp = dot(p, &a);
        let zs = dot(q, &a);
        let dz = tape.define(&format!("{name}_dz"), zs - zp.clone());
        if let Some(len) = &s.length {
            // the tangent points' places along the axis, the helix's rise in proportion
            let half = sy.expr(len, tape) / Atom::num(2);
            let z1 = zp.clone() + dz.clone() * c.a_p.clone() / around.clone();
            let z2 =
                zp + dz.clone() * (c.a_p.clone() + r.clone() * c.theta.clone()) / around.clone();
            let off1 = half.clone() - tape.abs(z1);
            let off2 = half - tape.abs(z2);
            let on = tape.select(off1, Atom::num(1), off2);
            let on = tape.define(&format!("{name}_on_length"), on);
            on_length = Some(on.clone());
            let w = tape.select(on, wraps, Atom::num(-1));
            wraps = tape.define(&format!("{name}_wraps_on_length"), w);
        }
        (around.clone() * around + dz.clone() * dz).pow(Atom::num(1) / Atom::num(2))
    } else {
        around
    };
    Piece {
        straight,
        wrapped: tape.define(&format!("{name}_wrapped"), wrapped),
        wraps,
        outside: c.outside,
        cuts: c.cuts,
        on_length,
    }
}

/// A unit direction across `axis` (the plane's `x` when no side is declared).
pub(super) fn across(axis: &[f64; 3]) -> [f64; 3] {
    let k = (0..3)
        .min_by(|&i, &j| axis[i].abs().total_cmp(&axis[j].abs()))
        .expect("three components");
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let along: f64 = (0..3).map(|i| e[i] * axis[i]).sum();
    let w: [f64; 3] = std::array::from_fn(|i| e[i] - along * axis[i]);
    let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    w.map(|x| x / n)
}
