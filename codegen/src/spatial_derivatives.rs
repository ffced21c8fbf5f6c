//! The analytical partial derivatives of the recursive inverse dynamics (Carpentier
//! and Mansard, "Analytical derivatives of rigid body dynamics algorithms", RSS 2018),
//! of which the tape holds what needs the model's kinematics, per speed at zero
//! accelerations ([`TERMS`]): the motion subspace, the body's velocity and acceleration
//! and its parent's, `psi'` and the body's inertia.  The runtime
//! (`biomotion_runtime::rnea_derivatives`, the same for every model, vectorised across
//! speeds) does the dynamics: the bodies' forces and velocity operators, the subtrees'
//! composites, the inverse dynamics at rest `tau_0`, `u' = -M^-1 tau_0` with the mass
//! matrix it pairs up, what the accelerations change (linear in them: each body's
//! acceleration by `S a` along the chain, its subtree's force by `Y` times that), the
//! products below per speed and the entries, one dot product per pair of speeds; so
//! the Jacobian needs no articulated-body pass and shares the factor with its solve.
//!
//! Everything is in ground coordinates (Plücker, at the ground origin, angular part
//! first), where moving the coordinate of joint `j` turns the whole subtree of `j` about
//! the joint's axis `S_j`: each quantity of the subtree turns with it (a cross product
//! with `S_j`) except what flows in from the parent, the parent's velocity `v_p` and
//! acceleration `a_p` (gravity included).  So, with `Y_i` and `F_i` the composite
//! inertia and force of the subtree of joint `i`,
//! - `j` an ancestor of `i` (or `i` itself): `d tau_i/d q_j = S_i . (Y_i psi''_j + B_i psi'_j)`
//!   with `psi'_j = v_p x S_j`, `psi''_j = a_p x S_j + v_p x psi'_j`;
//! - `i` an ancestor of `j`: `d tau_i/d q_j = S_i . (S_j x* F_j + Y_j psi''_j + B_j psi'_j)`;
//! - the same for `u` with `psi_u = (v_p + v_j) x S_j = 2 psi'_j` for `psi''` and `S_j`
//!   for `psi'`;
//! - `M_ij = S_i . Y_i S_j` (`j` an ancestor of `i`).
//!
//! `B` is the composite of each body's `B x = -Y (v x x) + x x* (Y v) + v x* (Y x)`, the
//! change of its inertial force with its velocity; in ground coordinates it reads
//! `B = [T 0; -2 p~ 0]` with `T = w~ I - I w~ - (n h^T + h n^T - 2 (h . n) 1) - L~`
//! (`I` the rotational inertia about the origin, `h = m c`, `[L; p] = Y v`, `v = [w; n]`),
//! so it acts on angular parts only and the sum over a subtree is three composites: the
//! symmetric part of `T`, `L` and `p`.
//!
//! This holds where moving a joint's coordinate moves its child rigidly along the
//! joint's motion subspace: coordinates that are the speeds' integrals (`q' = u`) and
//! motion subspaces fixed in the child (revolute, prismatic).  [`applies`] tells;
//! other trees keep the forward-mode partials of the unrolled recursion.

use crate::spatial::cross;
use crate::spatial_recursive::{cross_m, dot6, Link, Outward, V6};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

type V3 = [Atom; 3];
type M3 = [[Atom; 3]; 3];

/// The per-speed terms, in the order the generated code stores them (a column of
/// `RNEA_TERMS` numbers per speed) and the runtime reads them: the runtime owns the
/// layout (the kinematics at zero accelerations: motion subspace, the body's velocity
/// and acceleration and its parent's, `psi'`, the body's inertia with the bodies
/// welded to it) and makes the dynamics of them.
pub use biomotion_runtime::rnea_derivatives::{RNEA_TERMS, TERMS};

/// Trees with fewer speeds keep the forward-mode partials alone: there they have
/// fewer operations than the terms and their pairing (chain3d_1 to chain3d_3).
pub const MIN_SPEEDS: usize = 4;

/// Whether the analytical derivatives hold for these links: every coordinate is a
/// speed's integral and every motion subspace is fixed in its child (its derivative
/// along each coordinate is exactly zero).
pub fn applies(minimal: bool, ob: &[Outward], sy: &Symbols, tape: &mut Tape) -> bool {
    if !minimal {
        return false;
    }
    let nq = sy.q.len();
    for o in ob {
        for s in o.subspace() {
            for e in s {
                for k in 0..nq {
                    if !tape.derive(e, &sy.d_q(k)).is_zero() {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// A tree placed for the recursions (`spatial.rs`): its bodies, their outward pass,
/// the order outward and the names.
pub struct Recursion<'a> {
    pub links: &'a [Link],
    pub ob: &'a [Outward],
    pub order: &'a [usize],
    pub names: &'a [String],
}

/// The analytical derivatives' output: the terms per speed, the loads' generalized
/// forces `Q` (`tau = RNEA - Q`, so the runtime's `u' = -M^-1 tau(a = 0)`), and their
/// own partials `-dQ/dq` (nv x nq) and `-dQ/du` (nv x nv).
pub struct Analytic {
    pub terms: Vec<Vec<Atom>>,
    pub applied: Vec<Atom>,
    pub applied_dq: Vec<Vec<Atom>>,
    pub applied_du: Vec<Vec<Atom>>,
}

/// The analytical derivatives of the tree with generalized forces `applied` (the loads'
/// and muscles', gravity `g` apart), or `None` where they do not hold ([`applies`]) or
/// the tree has fewer than [`MIN_SPEEDS`] speeds or a body with more than one (the
/// runtime's correction for the accelerations moves each speed's body alone).
pub fn derive(
    rec: &Recursion,
    minimal: bool,
    applied: &[Atom],
    g: &V3,
    sy: &Symbols,
    tape: &mut Tape,
) -> Option<Analytic> {
    let nv = applied.len();
    if nv < MIN_SPEEDS
        || rec.links.iter().any(|l| l.speeds.len() > 1)
        || !applies(minimal, rec.ob, sy, tape)
    {
        return None;
    }
    let terms = self::terms(rec.links, rec.ob, rec.order, rec.names, sy, g, nv, tape);
    let (mut applied_dq, mut applied_du) = (Vec::new(), Vec::new());
    for q in applied {
        applied_dq.push(
            (0..sy.q.len())
                .map(|l| -tape.derive(q, &sy.d_q(l)))
                .collect(),
        );
        applied_du.push((0..nv).map(|l| -tape.derive(q, &sy.d_u(l))).collect());
    }
    Some(Analytic {
        terms,
        applied: applied.to_vec(),
        applied_dq,
        applied_du,
    })
}

fn add3(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| a[i].clone() + b[i].clone())
}

fn mul3(r: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| (0..3).fold(Atom::num(0), |s, k| s + r[i][k].clone() * v[k].clone()))
}

fn dot3(a: &[Atom], b: &[Atom]) -> Atom {
    dot6(a, b)
}

fn name_n<const N: usize>(tape: &mut Tape, name: &str, v: [Atom; N]) -> [Atom; N] {
    let mut i = 0;
    v.map(|e| {
        i += 1;
        tape.define(&format!("{name}{i}"), e)
    })
}

/// A rigid-body inertia about the ground origin: mass, first moment `h = m c` and the
/// rotational inertia `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` about the origin.
#[derive(Clone)]
struct Inertia0 {
    m: Atom,
    h: V3,
    i: [Atom; 6],
}

impl Inertia0 {
    fn add(&self, o: &Inertia0) -> Inertia0 {
        Inertia0 {
            m: self.m.clone() + o.m.clone(),
            h: add3(&self.h, &o.h),
            i: std::array::from_fn(|k| self.i[k].clone() + o.i[k].clone()),
        }
    }

    fn named(self, tape: &mut Tape, name: &str) -> Inertia0 {
        Inertia0 {
            m: tape.define(&format!("m0_{name}"), self.m),
            h: name_n(tape, &format!("h0_{name}_"), self.h),
            i: name_n(tape, &format!("I0_{name}_"), self.i),
        }
    }
}

/// A motion in a body's coordinates at its origin, in ground coordinates at the ground
/// origin: `[R w; R n + o x R w]`.
fn to_ground(r: &M3, o: &V3, x: &[Atom]) -> V6 {
    let w = mul3(r, &[x[0].clone(), x[1].clone(), x[2].clone()]);
    let n = mul3(r, &[x[3].clone(), x[4].clone(), x[5].clone()]);
    let ow = cross(o, &w);
    [
        w[0].clone(),
        w[1].clone(),
        w[2].clone(),
        n[0].clone() + ow[0].clone(),
        n[1].clone() + ow[1].clone(),
        n[2].clone() + ow[2].clone(),
    ]
}

fn add6(a: &V6, b: &V6) -> V6 {
    std::array::from_fn(|i| a[i].clone() + b[i].clone())
}

/// The per-speed terms (`RNEA_TERMS` each, in [`TERMS`] order) of the inverse dynamics
/// at zero speeds' rates, gravity `g` in ground components, and per speed the inverse
/// dynamics there, `S . F` (every body has at most one speed, [`derive`]).
#[allow(clippy::too_many_arguments)]
pub fn terms(
    links: &[Link],
    ob: &[Outward],
    order: &[usize],
    names: &[String],
    sy: &Symbols,
    g: &V3,
    nv: usize,
    tape: &mut Tape,
) -> Vec<Vec<Atom>> {
    let n = links.len();
    let zero3 = || -> V3 { std::array::from_fn(|_| Atom::num(0)) };
    let zero6 = || -> V6 { std::array::from_fn(|_| Atom::num(0)) };
    let a0: V6 = [
        Atom::num(0),
        Atom::num(0),
        Atom::num(0),
        -g[0].clone(),
        -g[1].clone(),
        -g[2].clone(),
    ];
    let eye: M3 =
        std::array::from_fn(|i| std::array::from_fn(|k| Atom::num(if i == k { 1 } else { 0 })));
    // --- outward: frames, motion subspaces, velocities, accelerations, inertias -------
    struct Body {
        r: M3,
        o: V3,
        s: Vec<V6>,
        psi_d: Vec<V6>,
        v: V6,
        a: V6,
        y: Inertia0,
    }
    let mut bodies: Vec<Option<Body>> = (0..n).map(|_| None).collect();
    for &b in order {
        let l = &links[b];
        let name = &names[b];
        let (rp, op, vp, ap) = match l.parent {
            Some(p) => {
                let pb = bodies[p].as_ref().expect("parents first");
                (pb.r.clone(), pb.o.clone(), pb.v.clone(), pb.a.clone())
            }
            None => (eye.clone(), zero3(), zero6(), a0.clone()),
        };
        let r: M3 = {
            let m: M3 = std::array::from_fn(|i| {
                std::array::from_fn(|k| {
                    (0..3).fold(Atom::num(0), |s, j| {
                        s + rp[i][j].clone() * l.rel[j][k].clone()
                    })
                })
            });
            std::array::from_fn(|i| name_n(tape, &format!("R0{}_{name}_", i + 1), m[i].clone()))
        };
        let o = name_n(tape, &format!("o0_{name}_"), add3(&op, &mul3(&rp, &l.r)));
        let s: Vec<V6> = ob[b]
            .subspace()
            .iter()
            .enumerate()
            .map(|(j, sl)| name_n(tape, &format!("S0{}_{name}_", j + 1), to_ground(&r, &o, sl)))
            .collect();
        let mut v = vp.clone();
        for (j, &sp) in l.speeds.iter().enumerate() {
            v = add6(&v, &s[j].clone().map(|e| e * sy.u[sp].clone()));
        }
        let v = name_n(tape, &format!("v0_{name}_"), v);
        // a = a_p + sum S a_s + v x S u_s (each S moves with the body), here at a_s = 0;
        // with one speed v x S = v_p x S = psi' (S x S = 0), which the terms need too
        let psi_d: Vec<V6> = s
            .iter()
            .enumerate()
            .map(|(j, sj)| name_n(tape, &format!("psid{}_{name}_", j + 1), cross_m(&vp, sj)))
            .collect();
        let mut a = ap.clone();
        for (j, &sp) in l.speeds.iter().enumerate() {
            a = std::array::from_fn(|i| a[i].clone() + psi_d[j][i].clone() * sy.u[sp].clone());
        }
        let a = name_n(tape, &format!("a0_{name}_"), a);
        // inertia about the ground origin
        let c = add3(&o, &mul3(&r, &l.com));
        let c = name_n(tape, &format!("c0_{name}_"), c);
        let ic: M3 = [
            [
                l.inertia[0].clone(),
                l.inertia[3].clone(),
                l.inertia[4].clone(),
            ],
            [
                l.inertia[3].clone(),
                l.inertia[1].clone(),
                l.inertia[5].clone(),
            ],
            [
                l.inertia[4].clone(),
                l.inertia[5].clone(),
                l.inertia[2].clone(),
            ],
        ];
        let cc = dot3(&c, &c);
        let idx = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        let rot = idx.map(|(p, q)| {
            // (R I_c R^T)_pq + m (|c|^2 delta_pq - c_p c_q)
            let mut e = Atom::num(0);
            for j in 0..3 {
                for k in 0..3 {
                    if !ic[j][k].is_zero() && !r[p][j].is_zero() && !r[q][k].is_zero() {
                        e = e + r[p][j].clone() * ic[j][k].clone() * r[q][k].clone();
                    }
                }
            }
            let mut par = -(c[p].clone() * c[q].clone());
            if p == q {
                par = par + cc.clone();
            }
            e + l.mass.clone() * par
        });
        let y = Inertia0 {
            m: l.mass.clone(),
            h: c.clone().map(|e| l.mass.clone() * e),
            i: rot,
        }
        .named(tape, name);
        bodies[b] = Some(Body {
            r,
            o,
            s,
            psi_d,
            v,
            a,
            y,
        });
    }
    // --- bodies without a speed (welded) move with their parent: their inertia joins
    // the nearest body above them that has one ---------------------------------------
    let mut merged: Vec<Inertia0> = (0..n)
        .map(|b| bodies[b].as_ref().expect("placed").y.clone())
        .collect();
    for &b in order.iter().rev() {
        if links[b].speeds.is_empty() {
            if let Some(p) = links[b].parent {
                merged[p] = merged[p].add(&merged[b]);
            }
        }
    }
    // --- per speed -------------------------------------------------------------------
    let mut out = vec![Vec::new(); nv];
    for &b in order {
        let l = &links[b];
        let body = bodies[b].as_ref().unwrap();
        let (vp, ap) = match l.parent {
            Some(p) => {
                let pb = bodies[p].as_ref().unwrap();
                (pb.v.clone(), pb.a.clone())
            }
            None => (zero6(), a0.clone()),
        };
        let y = &merged[b];
        for (j, &sp) in l.speeds.iter().enumerate() {
            let mut col: Vec<Atom> = Vec::with_capacity(RNEA_TERMS);
            col.extend(body.s[j].iter().cloned());
            col.extend(body.v.iter().cloned());
            col.extend(body.a.iter().cloned());
            col.extend(vp.iter().cloned());
            col.extend(ap.iter().cloned());
            col.extend(body.psi_d[j].iter().cloned());
            col.push(y.m.clone());
            col.extend(y.h.iter().cloned());
            col.extend(y.i.iter().cloned());
            debug_assert_eq!(col.len(), RNEA_TERMS);
            out[sp] = col;
        }
    }
    out
}
