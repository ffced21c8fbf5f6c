//! Generalized active forces of the declared loads, by partial velocities (virtual
//! work): a force F at a point contributes `V_j . F`, a torque T on a segment
//! `Omega_j T`, an action-reaction pair at a joint the difference of the two.
//! Gravity is kept apart (`bodies.rs`) because Lagrange's method takes it from the
//! potential.

use crate::frames;
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir::{self, LoadKind};
use symbolica::atom::Atom;

/// A point fixed in a segment: ground position, velocity and partial velocities
/// `d v / d u_j`.
pub struct Point {
    pub pos: Vec<Atom>,
    pub vel: Vec<Atom>,
    pub partial: Vec<Vec<Atom>>,
}

impl Point {
    /// From a dimension's own arrays.
    pub fn new<const D: usize>(pos: &[Atom; D], vel: &[Atom; D], partial: &[[Atom; D]]) -> Point {
        Point {
            pos: pos.to_vec(),
            vel: vel.to_vec(),
            partial: partial.iter().map(|v| v.to_vec()).collect(),
        }
    }
}

/// What the loads need of a model's kinematics, planar (`kinematics.rs`) or spatial
/// (`spatial.rs`): the loads are written once on it.
pub trait Placement {
    /// The model's dimension (2 or 3).
    fn dim(&self) -> usize;
    /// The point fixed in `segment` at `local` (segment components), named `name`.
    fn point(
        &self,
        segment: usize,
        name: &str,
        local: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> Point;
    /// Components in `segment`'s frame, in ground components.
    fn to_ground(&self, segment: usize, v: &[Atom]) -> Vec<Atom>;
    /// A torque's ground components in `segment`'s own (planar: the one about the
    /// normal, the same in every frame).
    fn to_body(&self, segment: usize, v: &[Atom]) -> Vec<Atom>;
    /// `d omega / d u_j` of `segment`, in its own components.
    fn partial_omega(&self, segment: usize, j: usize) -> Vec<Atom>;
    /// The partial rates `d rate / d u_j` of a joint's turn between its two bodies (about
    /// its axis), whose product with a torque pair's value is the pair's power.
    fn joint_turn_partials(&self, joint: &ir::Joint) -> Vec<Atom>;
}

fn components(v: &[ir::Expr], dim: usize, sy: &Symbols, tape: &mut Tape) -> Vec<Atom> {
    v[..dim].iter().map(|e| sy.expr(e, tape)).collect()
}

/// Each component named `{prefix}{axis}_{name}`.
fn named(prefix: &str, name: &str, v: &[Atom], tape: &mut Tape) -> Vec<Atom> {
    v.iter()
        .zip(["x", "y", "z"])
        .map(|(c, axis)| tape.define(&format!("{prefix}{axis}_{name}"), c.clone()))
        .collect()
}

/// `Q_j` of each declared load (without gravity; a path's, a ligament's, is
/// `muscles::path_loads`'), each contact's outputs ([`contact_outputs`]), and the
/// forces and torques the loads put on segments (for the joint reactions).
pub fn generalized_forces(
    model: &ir::Model,
    kin: &dyn Placement,
    sy: &Symbols,
    tape: &mut Tape,
) -> (
    Vec<Vec<Atom>>,
    Vec<(String, Vec<Atom>)>,
    crate::reactions::Applied,
) {
    let mut contacts = Vec::new();
    let mut on_segments = crate::reactions::Applied::default();
    let n = model.speeds.len();
    let dim = kin.dim();
    let mut per_load = Vec::new();
    for load in &model.loads {
        let mut q: Vec<Atom> = vec![Atom::num(0); n];
        match &load.kind {
            LoadKind::Torque { segment, torque } => {
                // ground components, taken into the body's: W_j . R^T T (planar: the
                // torque about the normal, named by the load)
                let mut tg = components(torque, if dim == 2 { 1 } else { 3 }, sy, tape);
                if dim == 2 {
                    tg = vec![tape.define(&load.name, tg[0].clone())];
                }
                on_segments.torques.push((*segment, tg.clone()));
                let mut tb = kin.to_body(*segment, &tg);
                if dim == 3 {
                    tb = named("T", &load.name, &tb, tape);
                }
                for (j, qj) in q.iter_mut().enumerate() {
                    let w = kin.partial_omega(*segment, j);
                    *qj = qj.clone() + frames::dot(&w, &tb);
                }
            }
            LoadKind::JointTorque { joint, torque } => {
                // the pair's power is the torque times the joint's rate of turn
                let t = sy.expr(torque, tape);
                let t = tape.define(&load.name, t);
                let rates = kin.joint_turn_partials(&model.joints[*joint]);
                for (qj, w) in q.iter_mut().zip(rates) {
                    *qj = qj.clone() + w * t.clone();
                }
            }
            LoadKind::JointForce { joint, force } => {
                // the pair's power is the force times the slide's rate, the joint's
                // speed (the declaration checks that the joint slides)
                let f = sy.expr(force, tape);
                let f = tape.define(&load.name, f);
                let k = model.joints[*joint].speeds[0];
                q[k] = q[k].clone() + f;
            }
            LoadKind::JointLoads {
                joint: _,
                speeds,
                values,
            } => {
                // the pair's power is the sum of each value times its speed
                for (i, (&k, v)) in speeds.iter().zip(values).enumerate() {
                    let t = sy.expr(v, tape);
                    let t = tape.define(&format!("{}_{}", load.name, i + 1), t);
                    q[k] = q[k].clone() + t;
                }
            }
            // along their paths, with the muscles' (muscles.rs)
            LoadKind::Path { .. } => {}
            LoadKind::Contact(c) => {
                let local = components(&c.point, dim, sy, tape);
                let pk = kin.point(c.segment, &format!("{}_at", load.name), &local, sy, tape);
                let cf = crate::contact::force(c, &load.name, &pk.pos, &pk.vel, sy, tape);
                let fg = named("F", &load.name, &cf.force, tape);
                contacts.push((load.name.clone(), contact_outputs(&cf, &fg, &pk.pos)));
                for (j, qj) in q.iter_mut().enumerate() {
                    *qj = qj.clone() + frames::dot(&pk.partial[j], &fg);
                }
                on_segments.forces.push((c.segment, pk.pos, fg));
            }
            LoadKind::Force {
                segment,
                point,
                force,
                frame,
            } => {
                let local = components(point, dim, sy, tape);
                let pk = kin.point(*segment, &format!("{}_at", load.name), &local, sy, tape);
                let fv = components(force, dim, sy, tape);
                let fg = match frame {
                    None => fv,
                    Some(f) => kin.to_ground(*f, &fv),
                };
                let fg = named("F", &load.name, &fg, tape);
                for (j, qj) in q.iter_mut().enumerate() {
                    *qj = qj.clone() + frames::dot(&pk.partial[j], &fg);
                }
                on_segments.forces.push((*segment, pk.pos, fg));
            }
        }
        per_load.push(q);
    }
    (per_load, contacts, on_segments)
}

/// A contact's outputs: penetration, normal force, the force's ground components, and
/// the point's position (for the centre of pressure).
pub fn contact_outputs(
    cf: &crate::contact::ContactForce,
    force: &[Atom],
    pos: &[Atom],
) -> Vec<Atom> {
    [cf.depth.clone(), cf.normal.clone()]
        .into_iter()
        .chain(force.iter().cloned())
        .chain(pos.iter().cloned())
        .collect()
}
