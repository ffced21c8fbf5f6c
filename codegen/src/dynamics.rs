//! One model's symbolic dynamics: `M(q) q'' = f(q, u, inputs)`, energies, point
//! kinematics, and the derivatives of the inverse dynamics that the state
//! Jacobian is assembled from.

use crate::kinematics;
use crate::outputs::Outputs;
use crate::symbols::Symbols;
use crate::tape::Tape;
use crate::{bodies, inverse_dynamics, kane, lagrange, loads};
use linkage_spec::ir::{self, Method};
use symbolica::atom::Atom;

pub struct Dynamics {
    pub tape: Tape,
    pub symbols: Symbols,
    /// every output, as expressions of the tape
    pub out: Outputs<Atom>,
    /// `tau = M a - f` from the recursion the partials differentiate (with the Jacobian)
    pub tau: Vec<Atom>,
}

/// Up to this many coordinates the Jacobian's partials are also derived from
/// `M a - f`: for short chains its few dense entries beat the recursion's
/// bookkeeping (nlink2: 100 operations against 244); beyond, the recursion wins
/// (nlink10: 5499 operations) and deriving the dense form would only cost time.
pub const JACOBIAN_BOTH_MAX_COORDS: usize = 6;

pub struct Options {
    pub method: Method,
    /// derive the Jacobian of the state derivative
    pub jacobian: bool,
    /// form mass matrix, forcing and kinetic energy from vectors kept in their
    /// frames ([`crate::frames`]) instead of ground components
    pub frames: bool,
    /// derive the symbolic mass matrix and forcing (false for models too large for
    /// them: the generated code then uses the recursions of `recursive.rs`)
    pub mass_forcing: bool,
    /// spatial models: derive the articulated-body algorithm too
    pub recursive: bool,
}

pub fn derive(model: &ir::Model, opts: &Options) -> Dynamics {
    if model.dim == 3 {
        return crate::spatial::derive(model, opts);
    }
    let mut tape = Tape::new("bm");
    let mut sy = Symbols::new(model, &mut tape);
    let n = model.coordinates.len();

    // --- kinematics outward along the tree ----------------------------------------
    let mut kin = kinematics::build(model, &sy, &mut tape, opts.frames);
    // point positions and velocities, which loads and stop conditions may use
    sy.points = kin
        .segments
        .iter()
        .map(|s| {
            std::iter::once(&s.com)
                .chain(&s.points)
                .map(|p| p.pos.iter().chain(&p.vel).cloned().collect())
                .collect()
        })
        .collect();
    sy.frames = kin
        .segments
        .iter()
        .map(|s| {
            let f = &s.frame;
            (
                f.origin.to_vec(),
                vec![
                    vec![f.cos.clone(), -f.sin.clone()],
                    vec![f.sin.clone(), f.cos.clone()],
                ],
            )
        })
        .collect();

    // --- generalized active forces of the loads -------------------------------------
    let (mut per_load, contacts, on_segments) =
        loads::generalized_forces(model, &kin, &sy, &mut tape);

    // --- muscles: length, moment arms -dL/dq (virtual work, eqs. 25-27), Q += r F --------
    crate::muscles::path_loads(model, &sy, &mut tape, &mut per_load);
    let mut q_loads = crate::muscles::sum_loads(&per_load, n);
    let muscles = crate::muscles::derive(model, &sy, &mut tape, &mut q_loads);

    let applied = q_loads.clone();
    // --- joint reactions (models of the symbolic size) ----------------------------------
    let reactions = if opts.mass_forcing {
        let omegas: Vec<Vec<Atom>> = kin.segments.iter().map(|s| vec![s.omega.clone()]).collect();
        crate::reactions::derive(model, &mut sy, &mut tape, &on_segments, &omegas)
    } else {
        Vec::new()
    };

    // --- energies ------------------------------------------------------------------
    let bodies = kin.bodies(model, &sy, &mut tape);
    let masses: Vec<Atom> = bodies.iter().map(|b| b.mass.clone()).collect();
    let kinetic = bodies::kinetic_energy(&bodies, &kin.coms, &mut kin.frames, &mut tape);
    let kinetic = tape.define("kinetic_energy", kinetic);
    let g = sy.vec2(&model.gravity, &mut tape);
    let positions: Vec<&[Atom]> = kin.segments.iter().map(|k| &k.com.pos[..]).collect();
    let potential = bodies::potential_energy(&masses, &positions, &g);
    let potential = tape.define("potential_energy", potential);
    let velocities: Vec<&[Atom]> = kin.segments.iter().map(|k| &k.com.vel[..]).collect();
    let momentum = bodies::momentum(&bodies, &positions, &velocities, &sy.frames);

    // gravity's generalized forces (Kane's equations add them to the loads'; an output
    // either way, for the accelerations each force induces)
    let gravity = bodies::gravity_forces(&masses, &kin.coms, &mut kin.frames, &g, &mut tape);

    // --- equations of motion ---------------------------------------------------------
    let (mass, forcing) = match opts.method {
        _ if !opts.mass_forcing => (Vec::new(), Vec::new()),
        Method::Kane => {
            let g = gravity.clone();
            let q: Vec<Atom> = q_loads
                .iter()
                .zip(&g)
                .map(|(a, b)| a.clone() + b.clone())
                .collect();
            kane::equations(&bodies, &mut kin.coms, &mut kin.frames, &sy, &mut tape, &q)
        }
        Method::Lagrange => {
            lagrange::equations(model, &sy, &mut tape, &kinetic, &potential, &q_loads)
        }
    };

    // --- inverse-dynamics derivatives for the Jacobian ---------------------------------
    // tau = M a - f, built recursively (inverse_dynamics.rs) so that its 2n
    // derivatives cost O(n^2) rather than the O(n^3) of differentiating M a - f
    // planar trees of relative revolute and prismatic joints: the analytical
    // derivatives of the spatial recursion, on the model lifted to three dimensions
    // (embed.rs); their zeros out of the plane fold away
    let lifted = (opts.jacobian && n >= crate::spatial_derivatives::MIN_SPEEDS)
        .then(|| crate::embed::spatial(model))
        .flatten();
    let analytic = lifted.and_then(|lifted| {
        let (links, ob, order, names) = crate::spatial::recursion(&lifted, &sy, &mut tape);
        let g: [Atom; 3] = std::array::from_fn(|i| sy.expr(&lifted.gravity[i], &mut tape));
        let rec = crate::spatial_derivatives::Recursion {
            links: &links,
            ob: &ob,
            order: &order,
            names: &names,
        };
        crate::spatial_derivatives::derive(&rec, true, &applied, &g, &sy, &mut tape)
    });
    let (rnea_terms, rnea_applied, applied_dq, applied_du) = analytic
        .map(|a| (a.terms, a.applied, a.applied_dq, a.applied_du))
        .unwrap_or_default();
    let forward_mode = opts.jacobian
        && if rnea_terms.is_empty() {
            n <= crate::generate::JACOBIAN_MAX_COORDS
        } else {
            n <= JACOBIAN_BOTH_MAX_COORDS
        };
    let (mut dtau_dq, mut dtau_du, mut taus) = (Vec::new(), Vec::new(), Vec::new());
    if forward_mode {
        let inertial = inverse_dynamics::inertial_forces(model, &kin, &sy, &mut tape);
        for (j, t) in inertial.into_iter().enumerate() {
            let tau = t - applied[j].clone();
            let tau = tape.define(&format!("tau_{}", j + 1), tau);
            taus.push(tau.clone());
            dtau_dq.push((0..n).map(|l| tape.derive(&tau, &sy.d_q(l))).collect());
            dtau_du.push((0..n).map(|l| tape.derive(&tau, &sy.d_u(l))).collect());
        }
    }
    let mut dtau_dense = None;
    if forward_mode && n <= JACOBIAN_BOTH_MAX_COORDS {
        let (mut dq, mut du) = (Vec::new(), Vec::new());
        for j in 0..n {
            let mut tau = -forcing[j].clone();
            for k in 0..n {
                tau = tau + mass[j][k].clone() * sy.a[k].clone();
            }
            let tau = tape.define(&format!("tau_dense_{}", j + 1), tau);
            dq.push((0..n).map(|l| tape.derive(&tau, &sy.d_q(l))).collect());
            du.push((0..n).map(|l| tape.derive(&tau, &sy.d_u(l))).collect());
        }
        dtau_dense = Some((dq, du));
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
