//! An ellipsoid (OpenSim's `WrapEllipsoid`): the piece's length over it has no closed
//! form, so it is a jet computed at run time (`biomotion_runtime::wrapping`) from the
//! two points in the ellipsoid's frame (turned from the segment's by its
//! orientation), with its exact first and second derivatives; the symbolic side
//! derives the points' kinematics and chains them.

use super::{distance, Piece};
use crate::symbols::{number, Symbols};
use crate::tape::Tape;
use biomotion_runtime::wrapping::Method;
use linkage_spec::ir::{Surface, WrapMethod};
use symbolica::atom::Atom;

pub(super) fn piece(
    s: &Surface,
    name: &str,
    p: &[Atom],
    q: &[Atom],
    sy: &Symbols,
    tape: &mut Tape,
) -> Piece {
    let straight = tape.define(&format!("{name}_straight"), distance(p, q));
    // the points along the ellipsoid's axes: R^T x
    let turn = |v: &[Atom], tape: &mut Tape, end: &str| -> Vec<Atom> {
        (0..3)
            .map(|j| {
                let mut acc = Atom::num(0);
                for (i, x) in v.iter().enumerate() {
                    let r = s.rotation[i][j];
                    if r != 0.0 {
                        acc = acc + x.clone() * number(r);
                    }
                }
                tape.define(&format!("{name}_{end}{}", ["x", "y", "z"][j]), acc)
            })
            .collect()
    };
    let pe = turn(p, tape, "pe");
    let qe = turn(q, tape, "se");
    let (axis, sign) = match side(s) {
        None => (-1.0, 0.0),
        Some((k, sign)) => (k as f64, sign),
    };
    let mut args: Vec<Atom> = s.radii.iter().map(|r| sy.expr(r, tape)).collect();
    args.push(number(axis));
    args.push(number(sign));
    let method = match s.method {
        WrapMethod::Hybrid => Method::Hybrid,
        WrapMethod::Midpoint => Method::Midpoint,
        WrapMethod::Axial => Method::Axial,
    };
    args.push(number(method.code()));
    args.extend(pe);
    args.extend(qe);
    let (length, wraps, outside) = tape.wrap_jet(name, args);
    Piece {
        straight,
        wrapped: length,
        wraps: wraps.clone(),
        outside,
        cuts: wraps,
        on_length: None,
    }
}

/// The half an ellipsoid keeps the path on: the axis its `side` is along, and which way.
pub(super) fn side(s: &Surface) -> Option<(usize, f64)> {
    s.side.map(|v| {
        let along = |k: usize| (0..3).map(|i| v[i] * s.rotation[i][k]).sum::<f64>();
        let k = (0..3)
            .max_by(|&i, &j| along(i).abs().total_cmp(&along(j).abs()))
            .expect("three axes");
        (k, along(k).signum())
    })
}
