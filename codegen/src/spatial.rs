//! The kinematics of a spatial (3-D) model, for the stages both dimensions share: its
//! bodies with body-fixed angular velocities and their partials, the centres of mass
//! as vectors in frames (`bodies.rs`, ground components or parts in the bodies'
//! frames), the loads' `Placement`; Kane's method (`kane.rs`, where the inertia tensor
//! and the gyroscopic moment enter) or Lagrange's give `M` and `f`.
//!
//! Frames are built outward along the tree from the joint models
//! ([`crate::joints::JointModel::place_spatial`]) and the joint frames in parent (P) and
//! child (C): `R_b = R_p R_P R_j(q) R_C^T` (child components to ground),
//! `o_b = o_p + R_p (at + R_P offset) - R_b c`, and the body-fixed angular velocity
//! `omega_b = R_C (R_j^T R_P^T omega_p + omega_rel)`.  The placed bodies go to
//! [`crate::spatial_recursive`] for the articulated-body algorithm and the recursive
//! inverse dynamics, whose partials give the Jacobian (`M a - f`'s too, up to 6 speeds,
//! the smaller kept); above 24 degrees of freedom there is no symbolic `M`.

use crate::bodies::{self, Body, CentreOfMass};
use crate::dynamics::{Dynamics, Options};
use crate::frames::{FVec, Frames};
use crate::outputs::Outputs;
use crate::symbols::Symbols;
use crate::tape::Tape;
use crate::{joints, kane, lagrange};
use linkage_spec::ir::{self, Method};
use symbolica::atom::Atom;

type V3 = [Atom; 3];
type M3 = [[Atom; 3]; 3];

fn zero3() -> V3 {
    [Atom::num(0), Atom::num(0), Atom::num(0)]
}

fn dot(a: &V3, b: &V3) -> Atom {
    a[0].clone() * b[0].clone() + a[1].clone() * b[1].clone() + a[2].clone() * b[2].clone()
}

pub(crate) fn cross(a: &[Atom], b: &[Atom]) -> V3 {
    [
        a[1].clone() * b[2].clone() - a[2].clone() * b[1].clone(),
        a[2].clone() * b[0].clone() - a[0].clone() * b[2].clone(),
        a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone(),
    ]
}

fn add(a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| a[i].clone() + b[i].clone())
}

/// `R v`.
fn mul(r: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| dot(&r[i], v))
}

/// `R^T v`.
pub(crate) fn mul_t(r: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| {
        r[0][i].clone() * v[0].clone()
            + r[1][i].clone() * v[1].clone()
            + r[2][i].clone() * v[2].clone()
    })
}

/// `A B`.
pub(crate) fn matmul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            a[i][0].clone() * b[0][j].clone()
                + a[i][1].clone() * b[1][j].clone()
                + a[i][2].clone() * b[2][j].clone()
        })
    })
}

pub(crate) fn transpose(r: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|k| r[k][i].clone()))
}

impl Frame3 {
    /// The body's angular velocity in the components of a joint frame fixed in it
    /// (`R_P^T omega`), or in its own with no joint frame.
    fn omega_in(&self, joint_frame: &Option<(M3, [Atom; 4])>) -> V3 {
        match joint_frame {
            Some((rp, _)) => mul_t(rp, &self.omega),
            None => self.omega.clone(),
        }
    }
}

fn is_zero3(v: &V3) -> bool {
    v.iter().all(|x| x.is_zero())
}

/// A body's frame: rotation (body components to ground), origin, body-fixed angular
/// velocity.
struct Frame3 {
    r: M3,
    origin: V3,
    omega: V3,
}

/// A point moving with a body: ground position, velocity and partial velocities.
struct Point3 {
    pos: V3,
    vel: V3,
    partial: Vec<V3>,
}

fn vec3(v: &ir::Vector, sy: &Symbols, tape: &mut Tape) -> V3 {
    std::array::from_fn(|i| sy.expr(&v[i], tape))
}

fn point(name: &str, f: &Frame3, local: &V3, sy: &Symbols, tape: &mut Tape) -> Point3 {
    let p = add(&f.origin, &mul(&f.r, local));
    let pos: V3 = std::array::from_fn(|i| {
        tape.define(&format!("{}_{name}", ["x", "y", "z"][i]), p[i].clone())
    });
    let dt = sy.dt();
    let vel: V3 = std::array::from_fn(|i| {
        let v = tape.derive(&pos[i], &dt);
        tape.define(&format!("{}_{name}", ["vx", "vy", "vz"][i]), v)
    });
    let partial = (0..sy.u.len())
        .map(|j| {
            let d = sy.d_u(j);
            std::array::from_fn(|i| tape.derive(&vel[i], &d))
        })
        .collect();
    Point3 { pos, vel, partial }
}

/// `I w` with `I = [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
pub(crate) fn inertia_mul(i: &[Atom], w: &V3) -> V3 {
    let (xx, yy, zz, xy, xz, yz) = (&i[0], &i[1], &i[2], &i[3], &i[4], &i[5]);
    [
        xx.clone() * w[0].clone() + xy.clone() * w[1].clone() + xz.clone() * w[2].clone(),
        xy.clone() * w[0].clone() + yy.clone() * w[1].clone() + yz.clone() * w[2].clone(),
        xz.clone() * w[0].clone() + yz.clone() * w[1].clone() + zz.clone() * w[2].clone(),
    ]
}

/// A body's rotation relative to its parent, its origin from the parent's (parent
/// components) and the joint's angular velocity (child components): what the
/// recursions need of it.
type Placed = (M3, V3, V3);

/// The bodies' frames as the loads see them.
struct Placement<'a> {
    frames: &'a [Frame3],
    partial_w: &'a [Vec<V3>],
}

impl crate::loads::Placement for Placement<'_> {
    fn dim(&self) -> usize {
        3
    }

    fn point(
        &self,
        segment: usize,
        name: &str,
        local: &[Atom],
        sy: &Symbols,
        tape: &mut Tape,
    ) -> crate::loads::Point {
        let local: V3 = std::array::from_fn(|i| local[i].clone());
        let p = point(name, &self.frames[segment], &local, sy, tape);
        crate::loads::Point::new(&p.pos, &p.vel, &p.partial)
    }

    fn to_ground(&self, segment: usize, v: &[Atom]) -> Vec<Atom> {
        let v: V3 = std::array::from_fn(|i| v[i].clone());
        mul(&self.frames[segment].r, &v).to_vec()
    }

    fn to_body(&self, segment: usize, v: &[Atom]) -> Vec<Atom> {
        let v: V3 = std::array::from_fn(|i| v[i].clone());
        mul_t(&self.frames[segment].r, &v).to_vec()
    }

    fn partial_omega(&self, segment: usize, j: usize) -> Vec<Atom> {
        self.partial_w[segment][j].to_vec()
    }

    /// The joint's own speed: a torque pair acts across one axis, whose rate the joint's
    /// speed is.
    fn joint_turn_partials(&self, joint: &ir::Joint) -> Vec<Atom> {
        let n = self.partial_w.first().map_or(0, |w| w.len());
        (0..n)
            .map(|j| Atom::num((j == joint.speeds[0]) as i64))
            .collect()
    }
}

/// The segments' frames outward along the tree, their orientations as quaternions
/// composed along it, and each body as placed on its joint.
fn place_tree(
    model: &ir::Model,
    sy: &Symbols,
    tape: &mut Tape,
) -> (Vec<Frame3>, Vec<[Atom; 4]>, Vec<Option<Placed>>) {
    // --- frames outward along the tree -------------------------------------------------
    let mut frames: Vec<Option<Frame3>> = (0..model.segments.len()).map(|_| None).collect();
    // each segment's orientation as a quaternion, composed along the tree (an output)
    let mut quats: Vec<[Atom; 4]> = (0..model.segments.len())
        .map(|_| joints::quaternion_identity())
        .collect();
    // each body on its joint, for the articulated-body algorithm
    let mut placed: Vec<Option<(M3, V3, V3)>> = (0..model.segments.len()).map(|_| None).collect();
    for j in model.topological_joints() {
        let jt = &model.joints[j];
        let seg = &model.segments[jt.child].name;
        let ground = Frame3 {
            r: joints::identity3(),
            origin: zero3(),
            omega: zero3(),
        };
        let parent = match jt.parent {
            Some(p) => frames[p].as_ref().expect("parents come first"),
            None => &ground,
        };
        let q: Vec<Atom> = jt.coords.iter().map(|&c| sy.q[c].clone()).collect();
        let u: Vec<Atom> = jt.speeds.iter().map(|&s| sy.u[s].clone()).collect();
        let jm = joints::model(jt);
        let pl = jm.place_spatial(seg, &q, &u, sy, tape);
        // the child's orientation: parent (x) in_parent (x) joint (x) in_child^-1
        quats[jt.child] = jm.quaternion(seg, &q, sy, tape);
        let at = vec3(&jt.at, sy, tape);
        // the joint frame in the parent (P) and in the child (C): the child's frame is
        // R_p R_P R_j (R_C)^T, its origin o_p + R_p (at + R_P offset) - R_b c
        let in_parent =
            joints::fixed_orientation(&format!("{}_in_parent", jt.name), &jt.orientation, sy, tape);
        let in_child = joints::fixed_orientation(
            &format!("{}_in_child", jt.name),
            &jt.child_orientation,
            sy,
            tape,
        );
        let child_at = vec3(&jt.child_at, sy, tape);
        let mut rel = pl.rotation.clone();
        let mut offset = pl.offset.clone();
        let mut omega_rel = add(
            &mul_t(&pl.rotation, &parent.omega_in(&in_parent)),
            &pl.omega,
        );
        if let Some((rp, qp)) = &in_parent {
            rel = matmul(rp, &rel);
            offset = mul(rp, &offset);
            quats[jt.child] = joints::quaternion_product(qp, &quats[jt.child]);
        }
        if let Some((rc, qc)) = &in_child {
            rel = matmul(&rel, &transpose(rc));
            omega_rel = mul(rc, &omega_rel);
            quats[jt.child] =
                joints::quaternion_product(&quats[jt.child], &joints::quaternion_conjugate(qc));
        }
        if let Some(p) = jt.parent {
            quats[jt.child] = joints::quaternion_product(&quats[p], &quats[jt.child]);
        }
        // named here, so that the composition along a chain stays a chain of products
        let mut k = 0;
        quats[jt.child] = quats[jt.child].clone().map(|e| {
            let d = tape.define(&format!("{}_{seg}", ["qw", "qx", "qy", "qz"][k]), e);
            k += 1;
            d
        });
        let r_raw = matmul(&parent.r, &rel);
        let r: M3 = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                tape.define(&format!("R{}{}_{seg}", i + 1, k + 1), r_raw[i][k].clone())
            })
        });
        // the child origin from the parent origin, parent components
        let mut from_parent = add(&at, &offset);
        if !is_zero3(&child_at) {
            let rc = mul(&rel, &child_at);
            from_parent = std::array::from_fn(|i| from_parent[i].clone() - rc[i].clone());
        }
        let o_raw = add(&parent.origin, &mul(&parent.r, &from_parent));
        let omega_joint = match &in_child {
            Some((rc, _)) => mul(rc, &pl.omega),
            None => pl.omega.clone(),
        };
        placed[jt.child] = Some((rel.clone(), from_parent, omega_joint));
        let origin: V3 = std::array::from_fn(|i| {
            tape.define(&format!("{}_{seg}", ["x", "y", "z"][i]), o_raw[i].clone())
        });
        let w_raw = omega_rel;
        let omega: V3 = std::array::from_fn(|i| {
            tape.define(&format!("w{}_{seg}", ["x", "y", "z"][i]), w_raw[i].clone())
        });
        frames[jt.child] = Some(Frame3 { r, origin, omega });
    }
    let frames: Vec<Frame3> = frames
        .into_iter()
        .map(|f| f.expect("every segment has a joint"))
        .collect();
    (frames, quats, placed)
}

/// The centres of mass as vectors kept in the bodies' frames ([`crate::frames`]): each
/// body's origin is its parent's plus the joint's offset in the parent's frame, its
/// centre of mass that plus the declared point in its own.
fn centres_in_frames(
    model: &ir::Model,
    frames: &[Frame3],
    placed: &[Option<Placed>],
    fr: &mut Frames,
    sy: &Symbols,
    tape: &mut Tape,
) -> Vec<CentreOfMass> {
    let nb = model.segments.len();
    let mut fidx = vec![0; nb];
    let mut origin: Vec<FVec> = vec![FVec::default(); nb];
    for j in model.topological_joints() {
        let jt = &model.joints[j];
        let b = jt.child;
        let (rel, from_parent, _) = placed[b].as_ref().expect("every segment placed");
        let (pf, mut o) = match jt.parent {
            Some(p) => (fidx[p], origin[p].clone()),
            None => (0, FVec::default()),
        };
        o.add_part(pf, from_parent.to_vec());
        let name = &model.segments[b].name;
        fidx[b] = fr.spatial(name, &frames[b].r, &frames[b].omega, pf, rel);
        origin[b] = o;
    }
    (0..nb)
        .map(|b| {
            let seg = &model.segments[b];
            let mut pos = origin[b].clone();
            pos.add_part(fidx[b], vec3(&seg.com, sy, tape).to_vec());
            CentreOfMass::in_frames(&format!("{}_com", seg.name), pos, fr, sy, tape)
        })
        .collect()
}

/// Each segment's mass and central inertia `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`.
fn masses_and_inertias(
    model: &ir::Model,
    sy: &Symbols,
    tape: &mut Tape,
) -> (Vec<Atom>, Vec<Vec<Atom>>) {
    let masses = model
        .segments
        .iter()
        .map(|s| sy.expr(&s.mass, tape))
        .collect();
    let inertias = model
        .segments
        .iter()
        .map(|s| s.inertia.iter().map(|e| sy.expr(e, tape)).collect())
        .collect();
    (masses, inertias)
}

/// The bodies of the recursions, each on its joint, the order outward and the names.
fn links(
    model: &ir::Model,
    placed: &[Option<Placed>],
    masses: &[Atom],
    inertias: &[Vec<Atom>],
    sy: &Symbols,
    tape: &mut Tape,
) -> (Vec<crate::spatial_recursive::Link>, Vec<usize>, Vec<String>) {
    let seg_joint = model.segment_joint();
    let links: Vec<crate::spatial_recursive::Link> = model
        .segments
        .iter()
        .enumerate()
        .map(|(b, _)| {
            let (rel, r, omega_rel) = placed[b].clone().expect("every segment placed");
            crate::spatial_recursive::Link {
                parent: model.joints[seg_joint[b]].parent,
                rel,
                r,
                omega_rel,
                speeds: model.joints[seg_joint[b]].speeds.clone(),
                mass: masses[b].clone(),
                com: vec3(&model.segments[b].com, sy, tape),
                inertia: inertias[b].clone(),
            }
        })
        .collect();
    let order: Vec<usize> = model
        .topological_joints()
        .into_iter()
        .map(|j| model.joints[j].child)
        .collect();
    let names: Vec<String> = model.segments.iter().map(|s| s.name.clone()).collect();
    (links, order, names)
}

/// A model's bodies placed for the recursions, and the outward pass over them: what
/// the analytical derivatives read (planar models, lifted by `embed.rs`, come here
/// for their Jacobian's terms).
pub fn recursion(
    model: &ir::Model,
    sy: &Symbols,
    tape: &mut Tape,
) -> (
    Vec<crate::spatial_recursive::Link>,
    Vec<crate::spatial_recursive::Outward>,
    Vec<usize>,
    Vec<String>,
) {
    let (_, _, placed) = place_tree(model, sy, tape);
    let (masses, inertias) = masses_and_inertias(model, sy, tape);
    let (links, order, names) = links(model, &placed, &masses, &inertias, sy, tape);
    let ob = crate::spatial_recursive::outward(&links, &order, &names, sy, tape);
    (links, ob, order, names)
}

pub fn derive(model: &ir::Model, opts: &Options) -> Dynamics {
    let mut tape = Tape::new("bm");
    let mut sy = Symbols::new(model, &mut tape);
    // speeds (nv) index the equations; coordinates (nq) only the Jacobian's dq part
    let n = model.speeds.len();
    let nq = model.coordinates.len();

    let (frames, quats, placed) = place_tree(model, &sy, &mut tape);

    // --- points, partial velocities and angular velocities ------------------------------
    let mut coms = Vec::new();
    let mut named: Vec<Vec<Point3>> = Vec::new();
    let mut partial_w: Vec<Vec<V3>> = Vec::new();
    for (b, seg) in model.segments.iter().enumerate() {
        let f = &frames[b];
        let c = vec3(&seg.com, &sy, &mut tape);
        coms.push(point(&format!("{}_com", seg.name), f, &c, &sy, &mut tape));
        let pts = seg
            .points
            .iter()
            .map(|p| {
                let local = vec3(&p.pos, &sy, &mut tape);
                point(
                    &format!("{}_{}", seg.name, p.name),
                    f,
                    &local,
                    &sy,
                    &mut tape,
                )
            })
            .collect();
        named.push(pts);
        partial_w.push(
            (0..n)
                .map(|j| {
                    let d = sy.d_u(j);
                    std::array::from_fn(|i| tape.derive(&f.omega[i], &d))
                })
                .collect(),
        );
    }
    sy.points = coms
        .iter()
        .zip(&named)
        .map(|(c, pts)| {
            std::iter::once(c)
                .chain(pts)
                .map(|p| p.pos.iter().chain(&p.vel).cloned().collect())
                .collect()
        })
        .collect();
    sy.frames = frames
        .iter()
        .map(|f| {
            (
                f.origin.to_vec(),
                f.r.iter().map(|row| row.to_vec()).collect(),
            )
        })
        .collect();

    // --- generalized forces of the loads ----------------------------------------------
    let placement = Placement {
        frames: &frames,
        partial_w: &partial_w,
    };
    let (mut per_load, contacts, on_segments) =
        crate::loads::generalized_forces(model, &placement, &sy, &mut tape);
    // --- ligaments and muscles along their lengths or paths ----------------------------
    crate::muscles::path_loads(model, &sy, &mut tape, &mut per_load);
    let mut q_loads = crate::muscles::sum_loads(&per_load, n);
    let muscles = crate::muscles::derive(model, &sy, &mut tape, &mut q_loads);
    let applied = q_loads.clone();
    // --- joint reactions (models of the symbolic size) ----------------------------------
    let reactions = if opts.mass_forcing {
        let omegas: Vec<Vec<Atom>> = frames.iter().map(|f| f.omega.to_vec()).collect();
        crate::reactions::derive(model, &mut sy, &mut tape, &on_segments, &omegas)
    } else {
        Vec::new()
    };

    // --- masses, inertias, gravity, energies -------------------------------------------
    let g = vec3(&model.gravity, &sy, &mut tape);
    let (masses, inertias) = masses_and_inertias(model, &sy, &mut tape);
    let bodies: Vec<Body> = (0..model.segments.len())
        .map(|b| Body {
            mass: masses[b].clone(),
            inertia: inertias[b].clone(),
            omega: frames[b].omega.to_vec(),
            partial_omega: partial_w[b].iter().map(|w| w.to_vec()).collect(),
        })
        .collect();
    let mut fr = Frames::new(3);
    let mut centres: Vec<CentreOfMass> = if opts.frames {
        centres_in_frames(model, &frames, &placed, &mut fr, &sy, &mut tape)
    } else {
        model
            .segments
            .iter()
            .zip(&coms)
            .map(|(seg, c)| {
                CentreOfMass::ground(&format!("{}_com", seg.name), &c.pos, &c.vel, &c.partial)
            })
            .collect()
    };
    // gravity's generalized forces (an output: the accelerations gravity induces)
    let gravity = bodies::gravity_forces(&masses, &centres, &mut fr, &g, &mut tape);
    let kinetic = bodies::kinetic_energy(&bodies, &centres, &mut fr, &mut tape);
    let positions: Vec<&[Atom]> = coms.iter().map(|c| &c.pos[..]).collect();
    let potential = bodies::potential_energy(&masses, &positions, &g);
    let kinetic = tape.define("kinetic_energy", kinetic);
    let velocities: Vec<&[Atom]> = coms.iter().map(|c| &c.vel[..]).collect();
    let momentum = bodies::momentum(&bodies, &positions, &velocities, &sy.frames);
    let potential = tape.define("potential_energy", potential);

    // --- the articulated-body algorithm (the recursive form) ------------------------------
    let mut recursion = None;
    let (accelerations, inverse_dynamics) = if opts.recursive {
        let (links, order, names) = links(model, &placed, &masses, &inertias, &sy, &mut tape);
        let ob = crate::spatial_recursive::outward(&links, &order, &names, &sy, &mut tape);
        let udot = crate::spatial_recursive::accelerations(
            &links, &ob, &order, &names, &applied, &g, &mut tape,
        );
        let tau = crate::spatial_recursive::inverse_dynamics(
            &links, &ob, &order, &names, &sy.a, &g, &mut tape,
        );
        recursion = Some((links, ob, order, names));
        (udot, tau)
    } else {
        (Vec::new(), Vec::new())
    };

    // --- equations of motion -----------------------------------------------------------
    let (mass, forcing) = match opts.method {
        // too large for the symbolic forms: the recursions give M and f
        _ if !opts.mass_forcing => (Vec::new(), Vec::new()),
        Method::Lagrange => {
            lagrange::equations(model, &sy, &mut tape, &kinetic, &potential, &q_loads)
        }
        Method::Kane => {
            let q: Vec<Atom> = q_loads
                .iter()
                .zip(&gravity)
                .map(|(a, b)| a.clone() + b.clone())
                .collect();
            kane::equations(&bodies, &mut centres, &mut fr, &sy, &mut tape, &q)
        }
    };

    // --- the Jacobian's partials from tau = M a - f --------------------------------------
    // --- the Jacobian's partials: of the recursive inverse dynamics (tau = RNEA - Q),
    // and for small models also of M a - f, the generator keeping the smaller --------
    let (mut dtau_dq, mut dtau_du, mut taus) = (Vec::new(), Vec::new(), Vec::new());
    let mut dtau_dense = None;
    // the analytical derivatives where they hold (spatial_derivatives.rs); above the
    // forward-mode partials' size they are the only symbolic Jacobian
    let analytic = match &recursion {
        Some((links, ob, order, names)) if opts.jacobian => {
            let rec = crate::spatial_derivatives::Recursion {
                links,
                ob,
                order,
                names,
            };
            let minimal = model.minimal_coordinates();
            crate::spatial_derivatives::derive(&rec, minimal, &applied, &g, &sy, &mut tape)
        }
        _ => None,
    };
    let analytic_form = analytic.is_some();
    let (rnea_terms, rnea_applied, applied_dq, applied_du) = analytic
        .map(|a| (a.terms, a.applied, a.applied_dq, a.applied_du))
        .unwrap_or_default();
    let forward_mode = opts.jacobian
        && if analytic_form {
            n <= crate::dynamics::JACOBIAN_BOTH_MAX_COORDS
        } else {
            n <= crate::generate::JACOBIAN_MAX_COORDS
        };
    if forward_mode {
        let dense_tau = |j: usize, tape: &mut Tape| {
            let mut tau = -forcing[j].clone();
            for k in 0..n {
                tau = tau + mass[j][k].clone() * sy.a[k].clone();
            }
            tape.define(&format!("tau_{}", j + 1), tau)
        };
        let partials = |taus: &[Atom], tape: &mut Tape| -> (Vec<Vec<Atom>>, Vec<Vec<Atom>>) {
            let dq = taus
                .iter()
                .map(|t| (0..nq).map(|l| tape.derive(t, &sy.d_q(l))).collect())
                .collect();
            let du = taus
                .iter()
                .map(|t| (0..n).map(|l| tape.derive(t, &sy.d_u(l))).collect())
                .collect();
            (dq, du)
        };
        if inverse_dynamics.is_empty() {
            taus = (0..n).map(|j| dense_tau(j, &mut tape)).collect();
        } else {
            taus = (0..n)
                .map(|j| {
                    let e = inverse_dynamics[j].clone() - applied[j].clone();
                    tape.define(&format!("tau_rnea_{}", j + 1), e)
                })
                .collect();
            if n <= crate::dynamics::JACOBIAN_BOTH_MAX_COORDS && !mass.is_empty() {
                let dense: Vec<Atom> = (0..n).map(|j| dense_tau(j, &mut tape)).collect();
                dtau_dense = Some(partials(&dense, &mut tape));
            }
        }
        (dtau_dq, dtau_du) = partials(&taus, &mut tape);
    }
    let orientations = model
        .segments
        .iter()
        .enumerate()
        .map(|(b, seg)| {
            let qb: Vec<Atom> = quats[b].to_vec();
            (
                seg.name.clone(),
                frames[b]
                    .origin
                    .iter()
                    .cloned()
                    .chain(qb)
                    .chain(frames[b].omega.clone())
                    .collect(),
            )
        })
        .collect();
    // the kinematic equations, where they are not q' = u
    let (mut coordinate_rates, mut rates_dq, mut rates_du) = (Vec::new(), Vec::new(), Vec::new());
    if !model.minimal_coordinates() {
        coordinate_rates = sy.qdot.clone();
        if opts.jacobian {
            for r in &coordinate_rates {
                rates_dq.push((0..nq).map(|l| tape.derive(r, &sy.d_q(l))).collect());
                rates_du.push((0..n).map(|l| tape.derive(r, &sy.d_u(l))).collect());
            }
        }
    }
    Dynamics {
        out: Outputs {
            mass,
            forcing,
            kinetic,
            potential,
            dtau_dq,
            dtau_du,
            dtau_dense,
            applied,
            momentum,
            coordinate_rates,
            rates_dq,
            rates_du,
            orientations,
            accelerations,
            inverse_dynamics,
            rnea_terms,
            applied_dq,
            applied_du,
            rnea_applied,
            gravity_forces: gravity,
            load_forces: per_load,
            contacts,
            reactions,
            ..Outputs::common(model, &sy, &mut tape, muscles)
        },
        tape,
        symbols: sy,
        tau: taus,
    }
}
