//! Inverse dynamics `tau(q, u, a) = M a - f` by the recursive Newton-Euler
//! structure, for the state Jacobian: `d tau/d q` and `d tau/d u` differentiate it.
//!
//! Written as `M a - f`, every `tau_j` is a sum over all bodies (the rows of the dense
//! mass matrix), so its 2n derivatives cost O(n^3).  Built recursively instead, every
//! quantity has a constant number of terms:
//!
//! 1. outward: each centre of mass's acceleration `a_b` and angular acceleration
//!    `alpha_b` are the full time derivatives of the (already recursive) velocities;
//! 2. inward: the subtree's inertial force `F_b = m_b (a_b - g) + sum F_child` and its
//!    moment about the joint `N_b = I_b alpha_b + (r_b - o_b) x m_b (a_b - g)
//!    + sum (N_c + (o_c - o_b) x F_c)`;
//! 3. each joint's own degrees of freedom take `N_b` (rotation) or `e . F_b` (slide
//!    along `e = d o_b / d q_k`), and declared coordinates get `A^T` of those, where
//!    `A = d(relative joint angles)/dq` accounts for absolute angles.
//!
//! A derivative of `tau` in one direction then touches only the quantities that depend
//! on it: O(n) per direction, O(n^2) for the Jacobian.

use crate::joints::DofForces;
use crate::kinematics::{Kinematics, V2};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::{Atom, AtomCore};

fn cross(a: &V2, b: &V2) -> Atom {
    a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone()
}

fn sub(a: &V2, b: &V2) -> V2 {
    [a[0].clone() - b[0].clone(), a[1].clone() - b[1].clone()]
}

/// `tau_k` of every declared coordinate, without the applied loads: the
/// generalized inertial and gravity forces (subtract the loads' `Q` for `M a - f`).
pub fn inertial_forces(
    model: &ir::Model,
    kin: &Kinematics,
    sy: &Symbols,
    tape: &mut Tape,
) -> Vec<Atom> {
    let n = model.coordinates.len();
    let dt = sy.dt_full();
    let g = sy.vec2(&model.gravity, tape);
    let order = model.topological_joints();
    // --- outward: accelerations ----------------------------------------------------
    let mut own_f: Vec<V2> = Vec::new();
    let mut own_n: Vec<Atom> = Vec::new();
    for (b, seg) in model.segments.iter().enumerate() {
        let k = &kin.segments[b];
        let m = sy.expr(&seg.mass, tape);
        let i = sy.expr(&seg.inertia[0], tape);
        let ax = tape.derive(&k.com.vel[0], &dt);
        let ay = tape.derive(&k.com.vel[1], &dt);
        let alpha = tape.derive(&k.omega, &dt);
        let f = [
            tape.define(
                &format!("Fin_x_{}", seg.name),
                m.clone() * (ax - g[0].clone()),
            ),
            tape.define(&format!("Fin_y_{}", seg.name), m * (ay - g[1].clone())),
        ];
        let arm = sub(&k.com.pos, &k.frame.origin);
        own_n.push(i * alpha + cross(&arm, &f));
        own_f.push(f);
    }
    // --- inward: subtree force and moment about each joint ----------------------------
    let mut sub_f: Vec<V2> = own_f.clone();
    let mut sub_n: Vec<Atom> = own_n.clone();
    for &j in order.iter().rev() {
        let b = model.joints[j].child;
        let name = &model.segments[b].name;
        let fb = [
            tape.define(&format!("Fsub_x_{name}"), sub_f[b][0].clone()),
            tape.define(&format!("Fsub_y_{name}"), sub_f[b][1].clone()),
        ];
        let nb = tape.define(&format!("Nsub_{name}"), sub_n[b].clone());
        sub_f[b] = fb.clone();
        sub_n[b] = nb.clone();
        if let Some(p) = model.joints[j].parent {
            let lever = sub(&kin.segments[b].frame.origin, &kin.segments[p].frame.origin);
            sub_n[p] = sub_n[p].clone() + nb + cross(&lever, &fb);
            sub_f[p] = [
                sub_f[p][0].clone() + fb[0].clone(),
                sub_f[p][1].clone() + fb[1].clone(),
            ];
        }
    }
    // --- joint degrees of freedom to declared coordinates -------------------------------
    let mut tau = vec![Atom::num(0); n];
    for jt in &model.joints {
        let b = jt.child;
        // relative joint angle = own angle - parent's; its gradient over q is A's row
        let rel = match jt.parent {
            Some(p) => kin.segments[b].frame.angle.clone() - kin.segments[p].frame.angle.clone(),
            None => kin.segments[b].frame.angle.clone(),
        };
        let mut dof = Dof {
            tau: &mut tau,
            tape: &mut *tape,
            sy,
            origin: &kin.segments[b].frame.origin,
            force: &sub_f[b],
            moment: &sub_n[b],
            rel,
        };
        crate::joints::model(jt).project(&jt.coords, &mut dof);
    }
    tau
}

/// The subtree force and moment of one joint's child, handed to its degrees of freedom.
struct Dof<'a> {
    tau: &'a mut Vec<Atom>,
    tape: &'a mut Tape,
    sy: &'a Symbols,
    origin: &'a V2,
    force: &'a V2,
    moment: &'a Atom,
    /// the relative joint angle (own angle less the parent's)
    rel: Atom,
}

impl DofForces for Dof<'_> {
    fn slide(&mut self, k: usize) {
        let e = [
            self.tape.derive(&self.origin[0], &self.sy.d_q(k)),
            self.tape.derive(&self.origin[1], &self.sy.d_q(k)),
        ];
        let f = e[0].clone() * self.force[0].clone() + e[1].clone() * self.force[1].clone();
        self.tau[k] = self.tau[k].clone() + f;
    }

    fn turn(&mut self) {
        for (k, t) in self.tau.iter_mut().enumerate() {
            let a = self.rel.derivative(Symbols::sym(&self.sy.q[k]));
            if !a.is_zero() {
                *t = t.clone() + a * self.moment.clone();
            }
        }
    }
}
