//! Generalized active forces of the declared loads, by partial velocities (virtual
//! work): a force F at a point contributes `V_j . F`, a torque T on a segment
//! `Omega_j T`, an action-reaction pair at a joint the difference of the two.
//! Gravity is kept apart (`bodies.rs`) because Lagrange's method takes it from the
//! potential.

use crate::frames;
use crate::kinematics::{self, Kinematics};
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir::{self, LoadKind};
use symbolica::atom::Atom;

/// `Q_j` of each declared load (without gravity; a path's, a ligament's, is
/// `muscles::path_loads`'), each contact's outputs ([`contact_outputs`]), and the
/// forces and torques the loads put on segments (for the joint reactions).
pub fn generalized_forces(
    model: &ir::Model,
    kin: &Kinematics,
    sy: &Symbols,
    tape: &mut Tape,
) -> (
    Vec<Vec<Atom>>,
    Vec<(String, Vec<Atom>)>,
    crate::reactions::Applied,
) {
    let mut contacts = Vec::new();
    let mut on_segments = crate::reactions::Applied::default();
    let n = model.coordinates.len();
    let mut per_load = Vec::new();
    for load in &model.loads {
        let mut q: Vec<Atom> = vec![Atom::num(0); n];
        match &load.kind {
            LoadKind::Torque { segment, torque } => {
                let t = sy.expr(&torque[0], tape);
                let t = tape.define(&load.name, t);
                for (j, qj) in q.iter_mut().enumerate() {
                    let w = kin.segments[*segment].partial_omega[j].clone();
                    *qj = qj.clone() + w * t.clone();
                }
                on_segments.torques.push((*segment, vec![t]));
            }
            LoadKind::JointTorque { joint, torque } => {
                let jt = &model.joints[*joint];
                let t = sy.expr(torque, tape);
                let t = tape.define(&load.name, t);
                for (j, qj) in q.iter_mut().enumerate() {
                    let mut w = kin.segments[jt.child].partial_omega[j].clone();
                    if let Some(p) = jt.parent {
                        w = w - kin.segments[p].partial_omega[j].clone();
                    }
                    *qj = qj.clone() + w * t.clone();
                }
            }
            LoadKind::JointLoads { .. } => {
                unreachable!("the declaration allows multi-axis joint loads in spatial models only")
            }
            // along their paths, with the muscles' (muscles.rs)
            LoadKind::Path { .. } => {}
            LoadKind::Contact(c) => {
                let seg = &kin.segments[c.segment];
                let local = sy.vec2(&c.point, tape);
                let pk = kinematics::point_kin(
                    &format!("{}_at", load.name),
                    &seg.frame,
                    &local,
                    sy,
                    tape,
                );
                let cf = crate::contact::force(c, &load.name, &pk.pos, &pk.vel, sy, tape);
                let fg = [
                    tape.define(&format!("Fx_{}", load.name), cf.force[0].clone()),
                    tape.define(&format!("Fy_{}", load.name), cf.force[1].clone()),
                ];
                contacts.push((load.name.clone(), contact_outputs(&cf, &fg, &pk.pos)));
                for (j, qj) in q.iter_mut().enumerate() {
                    *qj = qj.clone() + frames::dot(&pk.partial[j], &fg);
                }
                on_segments
                    .forces
                    .push((c.segment, pk.pos.to_vec(), fg.to_vec()));
            }
            LoadKind::JointForce { joint, force } => {
                // the pair does work F * (relative displacement along the slider) = F dq_k
                // (the declaration checks that the joint slides)
                let jt = &model.joints[*joint];
                let f = sy.expr(force, tape);
                let f = tape.define(&load.name, f);
                let k = jt.coords[0];
                q[k] = q[k].clone() + f;
            }
            LoadKind::Force {
                segment,
                point,
                force,
                frame,
            } => {
                let seg = &kin.segments[*segment];
                let local = sy.vec2(point, tape);
                let pk = kinematics::point_kin(
                    &format!("{}_at", load.name),
                    &seg.frame,
                    &local,
                    sy,
                    tape,
                );
                let fv = sy.vec2(force, tape);
                let fg = match frame {
                    None => fv,
                    Some(f) => kin.segments[*f].frame.rotate(&fv),
                };
                let fg = [
                    tape.define(&format!("Fx_{}", load.name), fg[0].clone()),
                    tape.define(&format!("Fy_{}", load.name), fg[1].clone()),
                ];
                for (j, qj) in q.iter_mut().enumerate() {
                    *qj = qj.clone() + frames::dot(&pk.partial[j], &fg);
                }
                on_segments
                    .forces
                    .push((*segment, pk.pos.to_vec(), fg.to_vec()));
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
