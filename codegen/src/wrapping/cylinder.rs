//! A cylinder without a side (OpenSim's `WrapCylinder`, `quadrant` all): the points'
//! components across the axis wrap round its circle ([`super::arc`]), the shorter way,
//! with exact tangent points.  Along the axis OpenSim's single wrap puts each tangent
//! point on the plane through the two points and the "apex" (slid from its point's
//! height towards the other's), and the piece is the two tangents plus the helix
//! between the tangent points: that is followed here (the helix's unrolled line, the
//! geodesic, is up to 2.4e-5 m shorter on arm26's BRA).  A cylinder of finite length
//! wraps while either tangent point lies on it.  In a planar model the cylinder's axis
//! is the plane's normal: the circle itself.  (A cylinder with a side is wrapped at run
//! time, `super::path`.)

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
    let [e1, e2, a] = {
        let m = axes(s);
        [0, 1, 2].map(|j| [m[0][j], m[1][j], m[2][j]])
    };
    let plane = |v: &[Atom], tape: &mut Tape, end: &str| -> [Atom; 2] {
        [
            tape.define(&format!("{name}_{end}1"), dot(v, &e1[..dim])),
            tape.define(&format!("{name}_{end}2"), dot(v, &e2[..dim])),
        ]
    };
    let pp = plane(p, tape, "p");
    let qq = plane(q, tape, "s");
    let c = arc(name, pp.clone(), qq.clone(), &r, tape);
    // (in a plane, the path round the circle)
    let around = tape.define(
        &format!("{name}_around"),
        c.a_p.clone() + r.clone() * c.theta.clone() + c.a_s.clone(),
    );
    let straight = tape.define(&format!("{name}_straight"), distance(p, q));
    let mut wraps = c.wraps.clone();
    let mut on_length = None;
    let wrapped = if dim == 3 {
        let zp = tape.define(&format!("{name}_zp"), dot(p, &a));
        let zs = tape.define(&format!("{name}_zs"), dot(q, &a));
        let [z1, z2] = opensim_heights(name, &pp, &qq, &zp, &zs, &c, &r, tape);
        if let Some(len) = &s.length {
            // OpenSim's rule: no wrap where both tangent points are off the length
            let half = sy.expr(len, tape) / Atom::num(2);
            let off1 = half.clone() - tape.abs(z1.clone());
            let off2 = half - tape.abs(z2.clone());
            let on = tape.select(off1, Atom::num(1), off2);
            let on = tape.define(&format!("{name}_on_length"), on);
            on_length = Some(on.clone());
            let w = tape.select(on, wraps, Atom::num(-1));
            wraps = tape.define(&format!("{name}_wraps_on_length"), w);
        }
        // the tangents to the points and the helix between them
        let root = |x: Atom| x.pow(Atom::num(1) / Atom::num(2));
        let d1 = z1.clone() - zp;
        let d12 = z2.clone() - z1;
        let d2 = zs - z2;
        let turn = r.clone() * c.theta.clone();
        root(c.a_p.clone() * c.a_p.clone() + d1.clone() * d1)
            + root(turn.clone() * turn + d12.clone() * d12)
            + root(c.a_s.clone() * c.a_s.clone() + d2.clone() * d2)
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

/// A cylinder's axes in its segment's frame, as columns: `x` along its side (or across
/// its axis), `y = z x x`, `z` its axis.
pub(super) fn axes(s: &Surface) -> [[f64; 3]; 3] {
    let e1 = s.side.unwrap_or_else(|| across(&s.axis));
    let a = s.axis;
    let e2 = [
        a[1] * e1[2] - a[2] * e1[1],
        a[2] * e1[0] - a[0] * e1[2],
        a[0] * e1[1] - a[1] * e1[0],
    ];
    std::array::from_fn(|i| [e1[i], e2[i], a[i]])
}

/// A unit direction across `axis` (the plane's `x` when no side is declared).
fn across(axis: &[f64; 3]) -> [f64; 3] {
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

/// Where OpenSim's single wrap puts the tangent points along the axis (`z1`, `z2`):
/// each starts at its point's height and slides to the plane through the two points
/// and the "apex" (the cylinder's point across the axis from where the line passes at
/// the points' weighted middle), where that moves it towards the other point
/// (`WrapCylinder::wrapLine`; alone, OpenSim does not slide them on to tangency).
/// Across the axis the tangent points are exact, the shorter way round.
#[allow(clippy::too_many_arguments)]
fn opensim_heights(
    name: &str,
    p: &[Atom; 2],
    s: &[Atom; 2],
    zp: &Atom,
    zs: &Atom,
    c: &super::arc::Arc,
    r: &Atom,
    tape: &mut Tape,
) -> [Atom; 2] {
    let root = |x: Atom| x.pow(Atom::num(1) / Atom::num(2));
    let sub = |u: &[Atom; 3], v: &[Atom; 3]| -> [Atom; 3] {
        std::array::from_fn(|i| u[i].clone() - v[i].clone())
    };
    let dot3 = |u: &[Atom; 3], v: &[Atom; 3]| -> Atom {
        (0..3).fold(Atom::num(0), |acc, i| acc + u[i].clone() * v[i].clone())
    };
    let cross3 = |u: &[Atom; 3], v: &[Atom; 3]| -> [Atom; 3] {
        [
            u[1].clone() * v[2].clone() - u[2].clone() * v[1].clone(),
            u[2].clone() * v[0].clone() - u[0].clone() * v[2].clone(),
            u[0].clone() * v[1].clone() - u[1].clone() * v[0].clone(),
        ]
    };
    let unit = |u: [Atom; 3], tag: &str, tape: &mut Tape| -> [Atom; 3] {
        let n = tape.define(&format!("{name}_{tag}_norm"), root(dot3(&u, &u)));
        std::array::from_fn(|i| {
            tape.define(
                &format!("{name}_{tag}{}", ["x", "y", "z"][i]),
                u[i].clone() / n.clone(),
            )
        })
    };
    // the shorter way's tangent points across the axis: R / rho^2 (R P +- a P_perp)
    let cross = p[0].clone() * s[1].clone() - p[1].clone() * s[0].clone();
    let sense = tape.sign(cross);
    let rho2_p = p[0].clone() * p[0].clone() + p[1].clone() * p[1].clone();
    let rho2_s = s[0].clone() * s[0].clone() + s[1].clone() * s[1].clone();
    let t1 = [
        r.clone() / rho2_p.clone()
            * (r.clone() * p[0].clone() - sense.clone() * c.a_p.clone() * p[1].clone()),
        r.clone() / rho2_p.clone()
            * (r.clone() * p[1].clone() + sense.clone() * c.a_p.clone() * p[0].clone()),
    ];
    let t2 = [
        r.clone() / rho2_s.clone()
            * (r.clone() * s[0].clone() + sense.clone() * c.a_s.clone() * s[1].clone()),
        r.clone() / rho2_s.clone()
            * (r.clone() * s[1].clone() - sense * c.a_s.clone() * s[0].clone()),
    ];
    let pp = [p[0].clone(), p[1].clone(), zp.clone()];
    let ss = [s[0].clone(), s[1].clone(), zs.clone()];
    let (rho_p, rho_s) = (root(rho2_p), root(rho2_s));
    let t = tape.define(&format!("{name}_apex_t"), rho_p.clone() / (rho_p + rho_s));
    let mid: [Atom; 3] =
        std::array::from_fn(|i| pp[i].clone() + t.clone() * (ss[i].clone() - pp[i].clone()));
    let axis_point = [Atom::num(0), Atom::num(0), mid[2].clone()];
    // (only directions matter below, so the normals need no normalising: OpenSim's
    // unit vectors give the same apex and plane)
    let normal = cross3(&sub(&pp, &axis_point), &sub(&ss, &axis_point));
    let vert = unit(
        [-normal[1].clone(), normal[0].clone(), Atom::num(0)],
        "apex_v",
        tape,
    );
    let apex1: [Atom; 3] =
        std::array::from_fn(|i| axis_point[i].clone() + r.clone() * vert[i].clone());
    let apex2: [Atom; 3] =
        std::array::from_fn(|i| axis_point[i].clone() - r.clone() * vert[i].clone());
    let (m1, m2) = (sub(&mid, &apex1), sub(&mid, &apex2));
    let nearer = tape.define(
        &format!("{name}_apex_nearer"),
        dot3(&m2, &m2) - dot3(&m1, &m1),
    );
    let apex: [Atom; 3] =
        std::array::from_fn(|i| tape.select(nearer.clone(), apex1[i].clone(), apex2[i].clone()));
    let n: [Atom; 3] = {
        let raw = cross3(&sub(&pp, &apex), &sub(&ss, &apex));
        std::array::from_fn(|i| {
            tape.define(
                &format!("{name}_apex_plane{}", ["x", "y", "z"][i]),
                raw[i].clone(),
            )
        })
    };
    let d = -dot3(&pp, &n);
    // a tangent point's line along the axis meets the plane at z; kept where it moved
    // towards the other point (and within OpenSim's 10 m of its start)
    let slide = |tp: &[Atom; 2], from: &Atom, towards: &Atom, tag: &str, tape: &mut Tape| -> Atom {
        let z = -(n[0].clone() * tp[0].clone() + n[1].clone() * tp[1].clone() + d.clone())
            / n[2].clone();
        let z = tape.define(&format!("{name}_{tag}_slid"), z);
        let closer =
            tape.abs(from.clone() - towards.clone()) - tape.abs(z.clone() - towards.clone());
        let near = Atom::num(10) - tape.abs(z.clone() - from.clone());
        let kept = tape.select(closer, z, from.clone());
        let kept = tape.select(near, kept, from.clone());
        tape.define(&format!("{name}_{tag}"), kept)
    };
    [
        slide(&t1, zp, zs, "z1", tape),
        slide(&t2, zs, zp, "z2", tape),
    ]
}
