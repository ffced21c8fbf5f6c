//! Joint reaction forces: the force and moment each joint's parent exerts on its child
//! through the joint, at the joint's centre on the child (the child joint frame's
//! origin), as OpenSim's `Joint::calcReactionOnChildExpressedInGround` reports them.
//!
//! Newton-Euler of the child's subtree `S`: the reaction is what the subtree's motion
//! needs beyond the forces acting on it from outside,
//! `R = sum_S [m (a - g), c x m (a - g) + dH/dt] - sum (external wrenches on S)`,
//! moments about the ground origin, shifted to the joint's centre at the end.  A joint's
//! own actuation (joint torques, passive moments, limits: generalized forces of the
//! joint's coordinates) is carried through the joint, so it is part of the reaction;
//! at the other joints of the subtree it is internal and cancels.
//!
//! A muscle (or ligament) of tension `F` along a path of length `L` acts on each body
//! it touches with the wrench whose virtual work is `-F dL`: for a virtual rigid motion
//! `xi` of one body (a translation `t` and a rotation `theta` about the ground origin,
//! which move the body's points `p` by `t + theta x p` and turn its frame, so its
//! wrapping surfaces, by `theta x`), the body's wrench is `-F dL/dxi`.  The tape takes
//! `dL/dxi` through the path's geometry (straight pieces, conditional and moving
//! points, wraps) from the points' and frames' virtual displacements, so every path
//! element the generator knows contributes without a rule of its own.  A muscle whose
//! length is a declared expression of the coordinates has no points: its moment is
//! carried through the joints it spans, as a joint actuator's.

use crate::symbols::Symbols;
use crate::tape::{Dir, Tape};
use linkage_spec::ir::{self, LoadKind};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomView, Symbol};

/// Forces the loads apply to segments, for the reactions (ground components).
#[derive(Default)]
pub struct Applied {
    /// a force on a segment: segment, point of application, force
    pub forces: Vec<(usize, Vec<Atom>, Vec<Atom>)>,
    /// a pure torque on a segment: segment, torque (`[Tz]` in a planar model)
    pub torques: Vec<(usize, Vec<Atom>)>,
}

/// The names of a reaction row's components: the point, then the force and moment in
/// ground, child-body and parent-body components; then the joint's centre on the parent
/// (the parent joint frame's origin, where the parent's reaction acts: the two differ
/// where the joint translates) and the moment about it in the three frames.
pub fn components(dim: usize) -> Vec<String> {
    let axes = &["x", "y", "z"][..dim];
    let moments: &[&str] = if dim == 3 { &["x", "y", "z"] } else { &["z"] };
    let mut out: Vec<String> = axes.iter().map(|a| format!("point_{a}")).collect();
    for frame in ["ground", "child", "parent"] {
        out.extend(axes.iter().map(|a| format!("F{a}_{frame}")));
        out.extend(moments.iter().map(|a| format!("M{a}_{frame}")));
    }
    out.extend(axes.iter().map(|a| format!("parent_point_{a}")));
    for frame in ["ground", "child", "parent"] {
        out.extend(moments.iter().map(|a| format!("M{a}_parent_point_{frame}")));
    }
    out
}

/// `a x b`: its one component along the normal in a plane.
fn cross(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    if a.len() == 2 {
        return vec![a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone()];
    }
    crate::spatial::cross(a, b).to_vec()
}

/// `I w` with the spatial generator's inertia layout.
fn inertia_mul(i: &[Atom], w: &[Atom]) -> Vec<Atom> {
    let w: [Atom; 3] = std::array::from_fn(|k| w[k].clone());
    crate::spatial::inertia_mul(i, &w).to_vec()
}

/// `theta x p` for a rotation `theta` (one component in a plane, three in space).
fn turn(theta: &[Atom], p: &[Atom]) -> Vec<Atom> {
    if p.len() == 2 {
        return vec![
            -(theta[0].clone() * p[1].clone()),
            theta[0].clone() * p[0].clone(),
        ];
    }
    cross(theta, p)
}

fn add(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.clone() + y.clone())
        .collect()
}

fn sub(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.clone() - y.clone())
        .collect()
}

fn scale(s: &Atom, a: &[Atom]) -> Vec<Atom> {
    a.iter().map(|x| s.clone() * x.clone()).collect()
}

/// `R v` and `R^T v` for a rotation given as rows.
fn rotate(r: &[Vec<Atom>], v: &[Atom]) -> Vec<Atom> {
    r.iter()
        .map(|row| {
            row.iter()
                .zip(v)
                .fold(Atom::num(0), |acc, (a, b)| acc + a.clone() * b.clone())
        })
        .collect()
}

fn rotate_t(r: &[Vec<Atom>], v: &[Atom]) -> Vec<Atom> {
    (0..v.len())
        .map(|i| (0..v.len()).fold(Atom::num(0), |acc, k| acc + r[k][i].clone() * v[k].clone()))
        .collect()
}

fn symbol_of(a: &Atom) -> Symbol {
    match a.as_view() {
        AtomView::Var(v) => v.get_symbol(),
        _ => unreachable!("an alias is a symbol"),
    }
}

/// A wrench: force and moment (about the ground origin while summed).
#[derive(Clone)]
struct Wrench {
    force: Vec<Atom>,
    moment: Vec<Atom>,
}

impl Wrench {
    fn zero(dim: usize) -> Wrench {
        let m = if dim == 3 { 3 } else { 1 };
        Wrench {
            force: vec![Atom::num(0); dim],
            moment: vec![Atom::num(0); m],
        }
    }
    fn add(&mut self, o: &Wrench) {
        self.force = add(&self.force, &o.force);
        self.moment = add(&self.moment, &o.moment);
    }
}

/// The segments' points and frames as symbols of their own (`alias` quantities equal
/// to them), whose virtual displacements seed the paths' derivatives.
struct Aliases {
    /// per segment, per point (centre of mass first): the position's alias components
    points: Vec<Vec<Vec<Atom>>>,
    /// per segment: the frame's origin and rotation aliases
    frames: Vec<(Vec<Atom>, Vec<Vec<Atom>>)>,
}

fn aliases(model: &ir::Model, sy: &Symbols, tape: &mut Tape) -> Aliases {
    let d = model.dim;
    let mut alias =
        |v: &[Atom]| -> Vec<Atom> { v[..d].iter().map(|x| tape.alias(x.clone())).collect() };
    let points = sy
        .points
        .iter()
        .map(|pts| pts.iter().map(|p| alias(p)).collect())
        .collect();
    let frames = sy
        .frames
        .iter()
        .map(|(o, r)| (alias(o), r.iter().map(|row| alias(row)).collect()))
        .collect();
    Aliases { points, frames }
}

/// The direction of a virtual rigid motion of segment `b` alone: translation along
/// axis `k` (`k < dim`) or rotation about axis `k - dim`, about the ground origin.
fn virtual_motion(al: &Aliases, b: usize, k: usize, dim: usize) -> Dir {
    let mut seeds: HashMap<Symbol, Atom> = HashMap::new();
    let nm = if dim == 3 { 3 } else { 1 };
    let unit = |n: usize, i: usize| -> Vec<Atom> {
        (0..n).map(|c| Atom::num(i64::from(c == i))).collect()
    };
    let displace = |p: &[Atom]| -> Vec<Atom> {
        if k < dim {
            unit(dim, k)
        } else {
            turn(&unit(nm, k - dim), p)
        }
    };
    // every alias is seeded (zero off the body) so no derivative walks past them
    for (s, (pts, (o, r))) in al.points.iter().zip(&al.frames).enumerate() {
        let on = s == b;
        for p in pts.iter().chain(std::iter::once(o)) {
            let dp = displace(p);
            for (x, dx) in p.iter().zip(dp) {
                seeds.insert(symbol_of(x), if on { dx } else { Atom::num(0) });
            }
        }
        // the frame turns with the body: each axis (a column of R) turns as a vector
        for j in 0..dim {
            let col: Vec<Atom> = (0..dim).map(|i| r[i][j].clone()).collect();
            let dcol = if k < dim {
                vec![Atom::num(0); dim]
            } else {
                turn(&unit(nm, k - dim), &col)
            };
            for (i, dx) in dcol.into_iter().enumerate() {
                seeds.insert(symbol_of(&r[i][j]), if on { dx } else { Atom::num(0) });
            }
        }
    }
    Dir {
        key: format!("xi{b}_{k}"),
        seeds,
        along_motion: false,
    }
}

/// Every joint's reaction on its child, as `(joint name, components)` rows in the
/// order of [`components`]; `omegas` are the segments' angular velocities (body
/// components in space, `[omega]` in a plane).
pub fn derive(
    model: &ir::Model,
    sy: &mut Symbols,
    tape: &mut Tape,
    applied: &Applied,
    omegas: &[Vec<Atom>],
) -> Vec<(String, Vec<Atom>)> {
    let d = model.dim;
    let nb = model.segments.len();
    let full = sy.dt_full();
    let g: Vec<Atom> = model
        .gravity
        .iter()
        .map(|e| sy.expr(e, tape))
        .collect::<Vec<_>>()[..d]
        .to_vec();
    let axes = ["x", "y", "z"];

    // --- each body's own wrench: inertial minus gravity and the loads on it ---------
    let mut own: Vec<Wrench> = (0..nb).map(|_| Wrench::zero(d)).collect();
    for (b, seg) in model.segments.iter().enumerate() {
        let m = sy.expr(&seg.mass, tape);
        let c: Vec<Atom> = sy.points[b][0][..d].to_vec();
        let v: Vec<Atom> = sy.points[b][0][d..2 * d].to_vec();
        let a: Vec<Atom> = (0..d)
            .map(|i| {
                let ai = tape.derive(&v[i], &full);
                tape.define(&format!("acc_{}_{}_com", axes[i], seg.name), ai)
            })
            .collect();
        let net = scale(&m, &sub(&a, &g));
        let inertia: Vec<Atom> = seg.inertia.iter().map(|e| sy.expr(e, tape)).collect();
        let w = &omegas[b];
        let alpha: Vec<Atom> = w.iter().map(|x| tape.derive(x, &full)).collect();
        // the rate of the angular momentum about the centre of mass, ground components
        let dh = if d == 3 {
            let iw = inertia_mul(&inertia, w);
            let body = add(&inertia_mul(&inertia, &alpha), &cross(w, &iw));
            rotate(&sy.frames[b].1, &body)
        } else {
            vec![inertia[0].clone() * alpha[0].clone()]
        };
        own[b].force = net.clone();
        own[b].moment = add(&cross(&c, &net), &dh);
    }
    for (seg, p, f) in &applied.forces {
        own[*seg].force = sub(&own[*seg].force, f);
        own[*seg].moment = sub(&own[*seg].moment, &cross(p, f));
    }
    for (seg, t) in &applied.torques {
        own[*seg].moment = sub(&own[*seg].moment, t);
    }

    // --- tensions along paths: each body's wrench -F dL/dxi -----------------------------
    let mut tensions: Vec<(Atom, &ir::Expr)> = Vec::new();
    for (i, mu) in model.muscles.iter().enumerate() {
        tensions.push((sy.muscle_force[i].clone(), &mu.length));
    }
    for load in &model.loads {
        if let LoadKind::Path { length, tension } = &load.kind {
            let t = sy.expr(tension, tape);
            tensions.push((t, length));
        }
    }
    if !tensions.is_empty() {
        let al = aliases(model, sy, tape);
        // the lengths again, on the aliases
        let saved_points = std::mem::take(&mut sy.points);
        let saved_frames = std::mem::take(&mut sy.frames);
        sy.points = saved_points
            .iter()
            .zip(&al.points)
            .map(|(pts, apts)| {
                pts.iter()
                    .zip(apts)
                    .map(|(p, ap)| ap.iter().chain(&p[d..]).cloned().collect())
                    .collect()
            })
            .collect();
        sy.frames = al.frames.clone();
        let lengths: Vec<Atom> = tensions.iter().map(|(_, l)| sy.expr(l, tape)).collect();
        sy.points = saved_points;
        sy.frames = saved_frames;
        let nm = if d == 3 { 3 } else { 1 };
        for (b, w) in own.iter_mut().enumerate() {
            for k in 0..d + nm {
                let dir = virtual_motion(&al, b, k, d);
                let mut q = Atom::num(0);
                for ((f, _), l) in tensions.iter().zip(&lengths) {
                    let dl = tape.derive(l, &dir);
                    if !dl.is_zero() {
                        q = q + f.clone() * dl;
                    }
                }
                // the path pulls with -F dL/dxi; the reaction supplies the rest
                if k < d {
                    w.force[k] = w.force[k].clone() + q;
                } else {
                    w.moment[k - d] = w.moment[k - d].clone() + q;
                }
            }
        }
    }

    // --- subtrees, innermost first, and each joint's reaction at its centre ------------
    let order = model.topological_joints();
    let mut total = own;
    for &j in order.iter().rev() {
        let jt = &model.joints[j];
        if let Some(p) = jt.parent {
            let child = total[jt.child].clone();
            total[p].add(&child);
        }
    }
    let mut rows = Vec::new();
    for jt in &model.joints {
        let (oc, rc) = &sy.frames[jt.child];
        let at: Vec<Atom> = if jt.child_at.len() >= d {
            jt.child_at[..d].iter().map(|e| sy.expr(e, tape)).collect()
        } else {
            vec![Atom::num(0); d]
        };
        let centre: Vec<Atom> = add(oc, &rotate(rc, &at))
            .into_iter()
            .enumerate()
            .map(|(i, x)| tape.define(&format!("{}_{}_centre", axes[i], jt.name), x))
            .collect();
        let w = &total[jt.child];
        let force: Vec<Atom> = w
            .force
            .iter()
            .enumerate()
            .map(|(i, x)| tape.define(&format!("F{}_{}", axes[i], jt.name), x.clone()))
            .collect();
        let maxes: &[&str] = if d == 3 { &axes } else { &["z"] };
        let moment: Vec<Atom> = sub(&w.moment, &cross(&centre, &force))
            .into_iter()
            .enumerate()
            .map(|(i, x)| tape.define(&format!("M{}_{}", maxes[i], jt.name), x))
            .collect();
        // components in a body's frame: R^T v (a planar moment is the same in every frame)
        let in_frame = |r: Option<&Vec<Vec<Atom>>>, v: &[Atom], is_moment: bool| match r {
            Some(r) if !(is_moment && d == 2) => rotate_t(r, v),
            _ => v.to_vec(),
        };
        let rp = jt.parent.map(|p| &sy.frames[p].1);
        let mut row = centre.clone();
        row.extend(force.iter().cloned());
        row.extend(moment.iter().cloned());
        row.extend(in_frame(Some(rc), &force, false));
        row.extend(in_frame(Some(rc), &moment, true));
        row.extend(in_frame(rp, &force, false));
        row.extend(in_frame(rp, &moment, true));
        // the joint's centre on the parent, and the moment about it
        let at_parent = jt.at.iter().take(d).map(|e| sy.expr(e, tape));
        let at_parent: Vec<Atom> = at_parent.collect();
        let on_parent = match jt.parent {
            Some(p) => {
                let (op, rpm) = &sy.frames[p];
                add(op, &rotate(rpm, &at_parent))
            }
            None => at_parent,
        };
        let on_parent: Vec<Atom> = on_parent
            .into_iter()
            .enumerate()
            .map(|(i, x)| tape.define(&format!("{}_{}_on_parent", axes[i], jt.name), x))
            .collect();
        let offset = sub(&centre, &on_parent);
        let about_parent = add(&moment, &cross(&offset, &force));
        row.extend(on_parent.iter().cloned());
        row.extend(about_parent.iter().cloned());
        row.extend(in_frame(Some(rc), &about_parent, true));
        row.extend(in_frame(rp, &about_parent, true));
        rows.push((jt.name.clone(), row));
    }
    rows
}
