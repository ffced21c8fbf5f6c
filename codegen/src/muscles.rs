//! Muscles (and ligaments) acting along their lengths: each muscle-tendon length `L(q, t)` (an
//! expression, or a path's length through points), its moment arms `-dL/dq_k` (virtual
//! work, chapter eqs. 25-27) and the generalized forces `Q_k += r_k F` of its force,
//! which the runtime's muscle elements compute from the state.  The same for planar and
//! spatial models; with quaternion coordinates the arms are about the speeds,
//! `-dL'/du_k` (the length's rate per unit speed), which is `-dL/dq_k` where `q' = u`.

use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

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

    Muscles {
        lengths: muscle_lengths,
        moment_arms,
        excitations,
        fields: muscle_fields,
    }
}
