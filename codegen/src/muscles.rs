//! Muscles (and ligaments) acting along their lengths: each muscle-tendon length `L(q, t)` (an
//! expression, or a path's length through points), its moment arms `-dL/dq_k` (virtual
//! work, chapter eqs. 25-27) and the generalized forces `Q_k += r_k F` of its force,
//! which the runtime's muscle elements compute from the state.  The same for planar and
//! spatial models; with quaternion coordinates the arms are about the speeds,
//! `-dL'/du_k` (the length's rate per unit speed), which is `-dL/dq_k` where `q' = u`.

use crate::dag::Leaf;
use crate::symbols::Symbols;
use crate::tape::{Dir, Tape};
use linkage_spec::ir;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomView};

/// What each moment arm is about: the coordinates where `q' = u`, else the speeds,
/// named by their coordinate where a speed is one's rate (`COORD_dot`).
pub fn arm_names(model: &ir::Model) -> Vec<String> {
    if model.minimal_coordinates() {
        return model.coordinates.clone();
    }
    model
        .speeds
        .iter()
        .map(|s| match s.strip_suffix("_dot") {
            Some(c) if model.coordinates.iter().any(|q| q == c) => c.to_string(),
            _ => s.clone(),
        })
        .collect()
}

/// The moment arms of a length `l` about each speed: `-dL/dq_k` where `q' = u`, else
/// `-dL'/du_k` (the length's rate per unit speed).
fn arms_of(model: &ir::Model, sy: &Symbols, tape: &mut Tape, name: &str, l: &Atom) -> Vec<Atom> {
    if model.minimal_coordinates() {
        (0..model.coordinates.len())
            .map(|k| {
                let dl = tape.derive(l, &sy.d_q(k));
                tape.define(&format!("r_{name}_{}", model.coordinates[k]), -dl)
            })
            .collect()
    } else {
        let rate = tape.derive(l, &sy.dt());
        let rate = tape.define(&format!("Ldot_{name}"), rate);
        arm_names(model)
            .iter()
            .enumerate()
            .map(|(k, about)| {
                let dl = tape.derive(&rate, &sy.d_u(k));
                tape.define(&format!("r_{name}_{about}"), -dl)
            })
            .collect()
    }
}

/// The generalized forces of tensions along paths (ligaments): `Q_k += r_k T`.
pub fn path_loads(model: &ir::Model, sy: &Symbols, tape: &mut Tape, per_load: &mut [Vec<Atom>]) {
    for (li, load) in model.loads.iter().enumerate() {
        if let ir::LoadKind::Path { length, tension } = &load.kind {
            let l = sy.expr(length, tape);
            let l = tape.define(&format!("L_{}", load.name), l);
            let t = sy.expr(tension, tape);
            let t = tape.define(&format!("T_{}", load.name), t);
            for (k, r) in arms_of(model, sy, tape, &load.name, &l)
                .into_iter()
                .enumerate()
            {
                per_load[li][k] = per_load[li][k].clone() + r * t.clone();
            }
        }
    }
}

/// The loads' generalized forces summed over the loads.
pub fn sum_loads(per_load: &[Vec<Atom>], n: usize) -> Vec<Atom> {
    (0..n)
        .map(|k| {
            per_load
                .iter()
                .fold(Atom::num(0), |acc, q| acc + q[k].clone())
        })
        .collect()
}

pub struct Muscles {
    pub lengths: Vec<Atom>,
    /// per muscle, about each speed: `-dL/dq_k` where `q' = u`, else `-dL'/du_k`
    pub moment_arms: Vec<Vec<Atom>>,
    pub excitations: Vec<Atom>,
    /// per muscle, the property values (`ir::Muscle::properties`)
    pub fields: Vec<Vec<Atom>>,
    /// the muscle equations, when every muscle's model has them in closed form
    pub dynamics: Option<MuscleDynamics>,
}

/// The muscles' equations as expressions of their own leaves (muscle-tendon lengths,
/// muscle states, excitations; [`Leaf::MuscleLength`], ...), and what the state
/// Jacobian composes them with.
#[derive(Default)]
pub struct MuscleDynamics {
    /// per muscle, the force along its path
    pub forces: Vec<Atom>,
    /// the muscle states' rates, in state order
    pub rates: Vec<Atom>,
    /// per muscle, 3 x 3 row-major: the partials of (force, its first state's rate, its
    /// second state's rate) with respect to (length, first state, second state); zero
    /// where the muscle has no second state
    pub partials: Vec<Vec<Atom>>,
    /// per muscle, `dL/dq_k` about each coordinate
    pub length_dq: Vec<Vec<Atom>>,
    /// per muscle, the two terms its implicit quantity is solved from (zeros where it
    /// has none; [`crate::muscle_models::Implicit`])
    pub root_terms: Vec<Vec<Atom>>,
}

/// The symbol of a leaf atom.
fn leaf_symbol(a: &Atom) -> symbolica::atom::Symbol {
    match a.as_view() {
        AtomView::Var(v) => v.get_symbol(),
        _ => unreachable!("a leaf is a symbol"),
    }
}

/// The equations of every muscle and their partials (`None` for a model without
/// muscles).
fn dynamics(
    model: &ir::Model,
    sy: &Symbols,
    tape: &mut Tape,
    lengths: &[Atom],
    fields: &[Vec<Atom>],
) -> Option<MuscleDynamics> {
    if model.muscles.is_empty() {
        return None;
    }
    let mut out = MuscleDynamics {
        forces: Vec::new(),
        rates: Vec::new(),
        partials: Vec::new(),
        length_dq: Vec::new(),
        root_terms: Vec::new(),
    };
    let mut state = 0;
    for (i, mu) in model.muscles.iter().enumerate() {
        let length = tape.leaf(&format!("ml{i}"), Leaf::MuscleLength(i));
        let states: Vec<Atom> = (0..mu.state_names().len())
            .map(|k| tape.leaf(&format!("mx{}", state + k), Leaf::MuscleState(state + k)))
            .collect();
        state += states.len();
        let excitation = tape.leaf(&format!("me{i}"), Leaf::Excitation(i));
        let root = tape.leaf(&format!("mr{i}"), Leaf::MuscleRoot(i));
        let inputs = crate::muscle_models::MuscleInputs {
            length: length.clone(),
            states: states.clone(),
            excitation,
            props: &fields[i],
            root: root.clone(),
        };
        let eq = crate::muscle_models::equations(mu, tape, &inputs);
        let wrt: Vec<Atom> = std::iter::once(length).chain(states).collect();
        let along = |x: &Atom, key: String| Dir {
            key,
            seeds: HashMap::from([(leaf_symbol(x), Atom::num(1))]),
            along_motion: false,
        };
        // an implicit quantity's partials: -(dR/dy) / (dR/droot)
        let root_dir = along(&root, format!("m{i}_root"));
        let root_partials: Vec<Atom> = match &eq.implicit {
            Some(imp) => {
                let dr = tape.derive(&imp.residual, &root_dir);
                let dr = tape.define(&format!("dR_droot_{}", mu.name), dr);
                (0..wrt.len())
                    .map(|c| {
                        let dy = tape.derive(&imp.residual, &along(&wrt[c], format!("m{i}_{c}")));
                        tape.define(&format!("droot_{}_{c}", mu.name), -dy / dr.clone())
                    })
                    .collect()
            }
            None => vec![Atom::num(0); wrt.len()],
        };
        let mut partials = Vec::new();
        for row in std::iter::once(&eq.force).chain(&eq.rates) {
            let by_root = tape.derive(row, &root_dir);
            for (c, x) in wrt.iter().enumerate() {
                let d = tape.derive(row, &along(x, format!("m{i}_{c}")));
                partials.push(d + by_root.clone() * root_partials[c].clone());
            }
            partials.extend((wrt.len()..3).map(|_| Atom::num(0)));
        }
        out.root_terms.push(match &eq.implicit {
            Some(imp) => imp.terms.to_vec(),
            None => vec![Atom::num(0), Atom::num(0)],
        });
        partials.extend((partials.len()..9).map(|_| Atom::num(0)));
        out.length_dq.push(
            (0..model.coordinates.len())
                .map(|k| tape.derive(&lengths[i], &sy.d_q(k)))
                .collect(),
        );
        out.forces.push(eq.force);
        out.rates.extend(eq.rates);
        out.partials.push(partials);
    }
    Some(out)
}

/// Every muscle's length, moment arms, excitation and properties; adds the muscles'
/// generalized forces to `q_loads`.
pub fn derive(model: &ir::Model, sy: &Symbols, tape: &mut Tape, q_loads: &mut [Atom]) -> Muscles {
    let mut muscle_lengths = Vec::new();
    let mut moment_arms = Vec::new();
    let mut excitations = Vec::new();
    let mut muscle_fields = Vec::new();
    for (i, mu) in model.muscles.iter().enumerate() {
        let l = sy.expr(&mu.length, tape);
        let l = tape.define(&format!("L_{}", mu.name), l);
        let arms = arms_of(model, sy, tape, &mu.name, &l);
        for (k, r) in arms.iter().enumerate() {
            q_loads[k] = q_loads[k].clone() + r.clone() * sy.muscle_force[i].clone();
        }
        muscle_lengths.push(l);
        moment_arms.push(arms);
        excitations.push(sy.expr(&mu.excitation, tape));
        let props = mu.properties();
        muscle_fields.push(props.iter().map(|e| sy.expr(e, tape)).collect());
    }

    let dynamics = dynamics(model, sy, tape, &muscle_lengths, &muscle_fields);
    Muscles {
        lengths: muscle_lengths,
        moment_arms,
        excitations,
        fields: muscle_fields,
        dynamics,
    }
}
