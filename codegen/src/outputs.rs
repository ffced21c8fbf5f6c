//! Every output of a model's derivation in one place: the same fields hold the
//! derived expressions ([`Outputs<Atom>`], in [`crate::dynamics::Dynamics`]) and, once
//! lowered into the shared graph, their nodes ([`Outputs<NodeId>`], the emitters'
//! [`crate::rust_model::Roots`]).  A new output is one field here and one line in
//! [`Outputs::map`]; lowering follows from it, in this order (which fixes the graph's
//! node numbering, so regenerating gives the same bytes).

use crate::dag::NodeId;
use crate::symbols::Symbols;
use crate::tape::Tape;
use linkage_spec::ir;
use symbolica::atom::Atom;

/// The point outputs `segment.point` (each centre of mass first) from the kinematics
/// loads and stops use ([`crate::symbols::Symbols::points`]: per segment, the centre of
/// mass then each named point, position then velocity).
pub fn named_points(model: &ir::Model, points: &[Vec<Vec<Atom>>]) -> Vec<(String, Vec<Atom>)> {
    let mut out = Vec::new();
    for (seg, pts) in model.segments.iter().zip(points) {
        let names = std::iter::once("com").chain(seg.points.iter().map(|p| p.name.as_str()));
        for (pname, comps) in names.zip(pts) {
            out.push((format!("{}.{pname}", seg.name), comps.clone()));
        }
    }
    out
}

pub struct Outputs<T> {
    /// `M(q)` of `M q'' = f` (empty for models above the symbolic size: the recursions
    /// compute it)
    pub mass: Vec<Vec<T>>,
    pub forcing: Vec<T>,
    pub kinetic: T,
    pub potential: T,
    /// named points (`segment.point`, each centre of mass first): position then
    /// velocity, `[x, y, vx, vy]` or `[x, y, z, vx, vy, vz]`
    pub points: Vec<(String, Vec<T>)>,
    /// `d tau / d q` and `d tau / d u` of the inverse dynamics `tau = M a - f`
    pub dtau_dq: Vec<Vec<T>>,
    pub dtau_du: Vec<Vec<T>>,
    /// the same partials differentiated from `M a - f` (small models, where that can
    /// be the smaller form; the generator keeps the one with fewer operations)
    pub dtau_dense: Option<(Vec<Vec<T>>, Vec<Vec<T>>)>,
    /// per muscle: muscle-tendon length, excitation, moment arms `-dL/dq_k`, and the
    /// property values in `ir::Muscle::properties` order
    pub muscle_lengths: Vec<T>,
    pub excitations: Vec<T>,
    pub moment_arms: Vec<Vec<T>>,
    pub muscle_fields: Vec<Vec<T>>,
    /// declared stop conditions (a run stops when one is >= 0)
    pub stops: Vec<T>,
    /// generalized forces of the loads and muscles, without gravity
    pub applied: Vec<T>,
    /// the whole system's linear momentum, then its angular momentum about the ground
    /// origin, ground components: `[px, py, Hz]` (planar) or `[px, py, pz, Hx, Hy, Hz]`
    pub momentum: Vec<T>,
    /// models with quaternions: the kinematic equations `q' = N(q) u` (nq), and with a
    /// Jacobian their partials with respect to `q` (nq x nq) and `u` (nq x nv); empty
    /// where `q' = u`
    pub coordinate_rates: Vec<T>,
    pub rates_dq: Vec<Vec<T>>,
    pub rates_du: Vec<Vec<T>>,
    /// spatial models, per segment: its frame's origin `[x, y, z]` in the ground frame,
    /// its orientation as the unit quaternion `[w, x, y, z]` of its frame in the ground
    /// frame, then its angular velocity `[wx, wy, wz]` in its own frame's components
    pub orientations: Vec<(String, Vec<T>)>,
    /// spatial models: the speeds' rates `u'` by the articulated-body algorithm
    /// (`spatial_recursive.rs`), the recursive form; empty when not derived
    pub accelerations: Vec<T>,
    /// spatial models: the recursive Newton-Euler generalized forces `M a + b(q, u)`
    /// (gravity, not the loads), for the mass matrix and forcing of models too large
    /// for the symbolic forms
    pub inverse_dynamics: Vec<T>,
    /// trees where they hold (`spatial_derivatives.rs`): per speed, the terms of the
    /// analytical derivatives of the inverse dynamics, from which the runtime assembles
    /// the mass matrix, `d tau/d q` and `d tau/d u`; empty otherwise (then `dtau_dq` and
    /// `dtau_du` hold the partials)
    pub rnea_terms: Vec<Vec<T>>,
    /// with `rnea_terms`: the partials of the loads' generalized forces `-dQ/dq` and
    /// `-dQ/du` (nv x nq, nv x nv), which `tau = RNEA - Q` adds
    pub applied_dq: Vec<Vec<T>>,
    pub applied_du: Vec<Vec<T>>,
    /// with `rnea_terms`: the loads' generalized forces `Q` (nv), which the runtime
    /// subtracts from the inverse dynamics at rest for the accelerations the Jacobian's
    /// terms are corrected to
    pub rnea_applied: Vec<T>,
    /// gravity's generalized forces `sum_b m_b V_bj . g` (nv), and each declared load's
    /// (per load, nv): with the muscles' `r F` and the rest (velocity products), the
    /// parts of `f` whose accelerations `M^-1 f_part` the runtime reports
    pub gravity_forces: Vec<T>,
    pub load_forces: Vec<Vec<T>>,
    /// the muscle equations (`muscle_models/`), when every muscle has them: per muscle
    /// its force, the muscle states' rates, per muscle the 3 x 3 partials of (force,
    /// rates) by (length, states), and per muscle `dL/dq_k`; empty otherwise
    pub muscle_forces: Vec<T>,
    pub muscle_rates: Vec<T>,
    pub muscle_partials: Vec<Vec<T>>,
    pub length_dq: Vec<Vec<T>>,
    /// per muscle, the two terms of its implicit quantity (zeros where none)
    pub root_terms: Vec<Vec<T>>,
    /// per contact (by name): penetration, normal force, the force's ground components,
    /// the point's position
    pub contacts: Vec<(String, Vec<T>)>,
    /// declared events (reported at each zero crossing)
    pub events: Vec<T>,
    /// per joint (by name): its reaction on the child (`reactions.rs`, components in
    /// `reactions::components` order), a function of the state, the accelerations `u'`
    /// and the muscle forces; empty above the symbolic size
    pub reactions: Vec<(String, Vec<T>)>,
}

impl Outputs<Atom> {
    /// The outputs every derivation fills the same way, whatever its dimension: the
    /// muscles', the declared stop conditions and events (derived here, last), and the
    /// named points; the rest empty, for the derivation to fill.
    pub fn common(
        model: &ir::Model,
        sy: &Symbols,
        tape: &mut Tape,
        muscles: crate::muscles::Muscles,
    ) -> Outputs<Atom> {
        let declared = |list: &[(String, ir::Expr)], tape: &mut Tape| -> Vec<Atom> {
            list.iter().map(|(_, e)| sy.expr(e, tape)).collect()
        };
        let stops = declared(&model.stops, tape);
        let events = declared(&model.events, tape);
        let d = muscles.dynamics.unwrap_or_default();
        Outputs {
            mass: Vec::new(),
            forcing: Vec::new(),
            kinetic: Atom::num(0),
            potential: Atom::num(0),
            points: named_points(model, &sy.points),
            dtau_dq: Vec::new(),
            dtau_du: Vec::new(),
            dtau_dense: None,
            muscle_lengths: muscles.lengths,
            excitations: muscles.excitations,
            moment_arms: muscles.moment_arms,
            muscle_fields: muscles.fields,
            stops,
            applied: Vec::new(),
            momentum: Vec::new(),
            coordinate_rates: Vec::new(),
            rates_dq: Vec::new(),
            rates_du: Vec::new(),
            orientations: Vec::new(),
            accelerations: Vec::new(),
            inverse_dynamics: Vec::new(),
            rnea_terms: Vec::new(),
            applied_dq: Vec::new(),
            applied_du: Vec::new(),
            rnea_applied: Vec::new(),
            gravity_forces: Vec::new(),
            load_forces: Vec::new(),
            muscle_forces: d.forces,
            muscle_rates: d.rates,
            muscle_partials: d.partials,
            length_dq: d.length_dq,
            root_terms: d.root_terms,
            contacts: Vec::new(),
            events,
            reactions: Vec::new(),
        }
    }
}

impl<T> Outputs<T> {
    /// Every output through `f`, field by field in declaration order.
    pub fn map<U>(&self, f: &mut impl FnMut(&T) -> U) -> Outputs<U> {
        let mat = |m: &Vec<Vec<T>>, f: &mut dyn FnMut(&T) -> U| -> Vec<Vec<U>> {
            m.iter().map(|r| r.iter().map(&mut *f).collect()).collect()
        };
        let mass = mat(&self.mass, f);
        let forcing = self.forcing.iter().map(&mut *f).collect();
        let kinetic = f(&self.kinetic);
        let potential = f(&self.potential);
        let points = self
            .points
            .iter()
            .map(|(name, p)| (name.clone(), p.iter().map(&mut *f).collect()))
            .collect();
        let dtau_dq = mat(&self.dtau_dq, f);
        let dtau_du = mat(&self.dtau_du, f);
        let dtau_dense = self
            .dtau_dense
            .as_ref()
            .map(|(dq, du)| (mat(dq, f), mat(du, f)));
        let muscle_lengths = self.muscle_lengths.iter().map(&mut *f).collect();
        let excitations = self.excitations.iter().map(&mut *f).collect();
        let moment_arms = mat(&self.moment_arms, f);
        let muscle_fields = mat(&self.muscle_fields, f);
        let stops = self.stops.iter().map(&mut *f).collect();
        let applied = self.applied.iter().map(&mut *f).collect();
        // last, so that adding it left the numbering of the others as it was
        let momentum = self.momentum.iter().map(&mut *f).collect();
        let coordinate_rates = self.coordinate_rates.iter().map(&mut *f).collect();
        let rates_dq = mat(&self.rates_dq, f);
        let rates_du = mat(&self.rates_du, f);
        let orientations = self
            .orientations
            .iter()
            .map(|(name, o)| (name.clone(), o.iter().map(&mut *f).collect()))
            .collect();
        let accelerations = self.accelerations.iter().map(&mut *f).collect();
        let inverse_dynamics = self.inverse_dynamics.iter().map(&mut *f).collect();
        let rnea_terms = mat(&self.rnea_terms, f);
        let applied_dq = mat(&self.applied_dq, f);
        let applied_du = mat(&self.applied_du, f);
        // last, so that the others keep their numbering
        let gravity_forces = self.gravity_forces.iter().map(&mut *f).collect();
        let load_forces = mat(&self.load_forces, f);
        let muscle_forces = self.muscle_forces.iter().map(&mut *f).collect();
        let muscle_rates = self.muscle_rates.iter().map(&mut *f).collect();
        let muscle_partials = mat(&self.muscle_partials, f);
        let length_dq = mat(&self.length_dq, f);
        let root_terms = mat(&self.root_terms, f);
        let contacts = self
            .contacts
            .iter()
            .map(|(name, c)| (name.clone(), c.iter().map(&mut *f).collect()))
            .collect();
        let events = self.events.iter().map(&mut *f).collect();
        let reactions = self
            .reactions
            .iter()
            .map(|(name, r)| (name.clone(), r.iter().map(&mut *f).collect()))
            .collect();
        // last, so that the others keep their numbering
        let rnea_applied = self.rnea_applied.iter().map(&mut *f).collect();
        Outputs {
            mass,
            forcing,
            kinetic,
            potential,
            points,
            dtau_dq,
            dtau_du,
            dtau_dense,
            muscle_lengths,
            excitations,
            moment_arms,
            muscle_fields,
            stops,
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
            gravity_forces,
            load_forces,
            muscle_forces,
            muscle_rates,
            muscle_partials,
            length_dq,
            root_terms,
            contacts,
            events,
            reactions,
        }
    }

    /// Whether the muscle equations are symbolic (so the state Jacobian covers them).
    pub fn has_muscle_equations(&self) -> bool {
        !self.muscle_forces.is_empty()
    }

    /// Whether the model has a symbolic Jacobian (by either form of the partials).
    pub fn has_jacobian(&self) -> bool {
        !self.dtau_dq.is_empty() || !self.rnea_terms.is_empty() || self.muscles_only()
    }

    /// A model of muscles alone (no coordinates): its Jacobian is the muscle equations'.
    pub fn muscles_only(&self) -> bool {
        self.forcing.is_empty() && self.has_muscle_equations()
    }
}

impl Outputs<NodeId> {
    /// A model too large for the symbolic mass matrix and forcing, which the
    /// recursions of `recursive.rs` compute instead.
    pub fn recursive_only(&self) -> bool {
        self.mass.is_empty() && !self.applied.is_empty()
    }

    /// A spatial model too large for the symbolic forms: its mass matrix and forcing
    /// come from the recursive inverse dynamics.
    pub fn spatial_recursive_only(&self) -> bool {
        self.recursive_only() && !self.inverse_dynamics.is_empty()
    }
}
