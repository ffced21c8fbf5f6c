//! The generator's entry point: one checked model in, Rust source and readable
//! equations out, with the figures the build reports (time, operation counts).

use crate::dynamics::{self, Options};
use crate::lower::Lowerer;
use crate::rust_model::{self, Roots};
use crate::{equations, tape::Tape};
use linkage_spec::ir;
use std::time::Instant;
use symbolica::atom::{Atom, AtomCore};

pub struct Generated {
    pub rust: String,
    pub text: String,
    pub latex: String,
    pub ops_mass_forcing: usize,
    pub ops_jacobian: usize,
    /// named quantities on the derivation tape
    pub quantities: usize,
    pub seconds: f64,
}

/// Models up to this many coordinates also get their fully substituted equations.
pub const EXPANDED_MAX_COORDS: usize = 3;
/// Above this many degrees of freedom the symbolic Jacobian is not derived (the
/// runtime then uses finite differences): its partials grow as n^2
/// (inverse_dynamics.rs), the solve with the mass matrix as n^3, and the generated
/// code's compile time with both.  24 covers the 21 speeds of `gait3d` (1.8 s to
/// derive, 4.8 MB of code).
pub const JACOBIAN_MAX_COORDS: usize = 24;
/// Trees of revolute and prismatic joints with more degrees of freedom than this get
/// their mass matrix and forcing from the recursions alone (`recursive.rs`), not the
/// symbolic forms, whose code grows as n^3 and more.
pub const RECURSIVE_ONLY_ABOVE: usize = 20;
/// Up to this many degrees of freedom the model is derived both with vectors kept in
/// their frames ([`crate::frames`], which folds `cos^2 + sin^2`, angle differences
/// and, in 3-D, the rotations between frames composed from the joints' own) and with
/// ground components, and the form whose mass matrix, forcing and Jacobian's partials
/// take fewer operations is kept (the partials count too: the frame parts can shrink
/// `M` and `f` and grow the partials, as for `custom_knee`).  Frame parts pair
/// up as n^2 per dot product, so for long chains ground components (whose velocities
/// are shared quantities) are smaller: planar, by 5 links they already are; spatial,
/// `chain3d_4` still gains (735 -> 615 operations), `chain3d_6` does not.
pub const FRAME_ALGEBRA_MAX_COORDS: usize = 6;
/// Models up to this many coordinates are also derived by the other method.
pub const CROSS_CHECK_MAX_COORDS: usize = 10;

/// What the analytical derivatives' per-speed work in the runtime is worth in emitted
/// operations, when the generator weighs them against the forward-mode partials.
const RUNTIME_OPS_PER_SPEED: usize = 150;

/// Operations of the code the emitter would write for `ids`.
fn emitted_ops(lw: &Lowerer, ids: Vec<u32>) -> usize {
    crate::emit::emit(&lw.dag, &ids, crate::emit::Syntax::Rust, &|_| "x".into()).ops
}

fn lower_roots(lw: &mut Lowerer, d: &dynamics::Dynamics, map: &dyn Fn(&Atom) -> Atom) -> Roots {
    let mut r = d.out.map(&mut |a| lw.lower(&map(a)));
    // the mass matrix with forward-mode partials, as the emitted Jacobian computes them
    let forward = |r: &Roots, dq: &Vec<Vec<u32>>, du: &Vec<Vec<u32>>| {
        let ids = r
            .mass
            .iter()
            .chain(dq)
            .chain(du)
            .flatten()
            .copied()
            .collect();
        emitted_ops(lw, ids)
    };
    if !r.rnea_terms.is_empty() && !r.dtau_dq.is_empty() {
        // both forms of the partials (small trees): keep the one that costs less, the
        // analytical one's pair products (`36 nv^2` multiply-adds in the runtime)
        // counted as one operation each, and its per-speed dynamics in the runtime
        // (about 550 multiply-adds per speed, side by side across speeds) as
        // RUNTIME_OPS_PER_SPEED (measured: nlink5 is faster in the forward mode,
        // chain3d_4 in the analytical form)
        let nv = r.rnea_terms.len();
        let terms = r
            .rnea_terms
            .iter()
            .chain(&r.applied_dq)
            .chain(&r.applied_du)
            .flatten()
            .chain(&r.rnea_applied)
            .copied()
            .collect();
        let analytic = emitted_ops(lw, terms) + 36 * nv * nv + RUNTIME_OPS_PER_SPEED * nv;
        let mut forward_ops = forward(&r, &r.dtau_dq, &r.dtau_du);
        if let Some((dq, du)) = &r.dtau_dense {
            forward_ops = forward_ops.min(forward(&r, dq, du));
        }
        if analytic < forward_ops {
            r.dtau_dq.clear();
            r.dtau_du.clear();
            r.dtau_dense = None;
        } else {
            r.rnea_terms.clear();
            r.rnea_applied.clear();
            r.applied_dq.clear();
            r.applied_du.clear();
        }
    }
    if let Some((dq, du)) = r.dtau_dense.take() {
        // keep whichever form of the partials the emitted Jacobian computes faster
        if forward(&r, &dq, &du) < forward(&r, &r.dtau_dq, &r.dtau_du) {
            (r.dtau_dq, r.dtau_du) = (dq, du);
        }
    }
    r
}

/// `a` expanded, with `sin(x)^2 = 1 - cos(x)^2` applied (and expanded again) until it
/// no longer changes anything, at most `rounds` times: a normal form for polynomials in
/// the sines and cosines of the coordinates.
pub fn trig_normal(a: &Atom, rounds: usize) -> Atom {
    let lhs = symbolica::parse!("sin(x_)^2");
    let rhs = symbolica::parse!("1 - cos(x_)^2");
    let mut cur = a.expand();
    for _ in 0..rounds {
        let next = cur
            .replace(lhs.to_pattern())
            .with(rhs.to_pattern())
            .expand();
        if next == cur {
            break;
        }
        cur = next;
    }
    cur
}

/// Fully substituted and expanded form of an expression of the tape, in
/// [`trig_normal`] form.
pub fn expanded(tape: &Tape, a: &Atom) -> Atom {
    trig_normal(&tape.inline(a), 8)
}

/// Operations of mass matrix + forcing as the emitter would write them.
fn ops_mass_forcing(lw: &Lowerer, roots: &Roots) -> usize {
    let ids = roots
        .mass
        .iter()
        .flatten()
        .chain(&roots.forcing)
        .copied()
        .collect();
    emitted_ops(lw, ids)
}

/// Operations of mass matrix + forcing and the Jacobian's partials of a derivation, as
/// the emitter counts them for the stats.
fn form_ops(model: &ir::Model, d: &dynamics::Dynamics) -> usize {
    let (lw, roots) = lower_best(d, &|a| a.clone());
    let (_, stats) = rust_model::generate(model, &lw, &roots, "");
    stats.ops_mass_forcing + stats.ops_jacobian
}

/// The roots lowered with and without common factors taken out of sums
/// ([`Lowerer::factoring`]), whichever gives mass matrix + forcing and the Jacobian's
/// partials fewer operations (factoring can split products that were shared across
/// entries; the two can disagree, so both count).
fn lower_best<'t>(d: &'t dynamics::Dynamics, map: &dyn Fn(&Atom) -> Atom) -> (Lowerer<'t>, Roots) {
    let mut plain = Lowerer::new(&d.tape);
    let rp = lower_roots(&mut plain, d, map);
    let mut fact = Lowerer::factoring(&d.tape);
    let rf = lower_roots(&mut fact, d, map);
    let cost = |lw: &Lowerer, r: &Roots| {
        let partials: Vec<u32> = r
            .mass
            .iter()
            .chain(&r.dtau_dq)
            .chain(&r.dtau_du)
            .chain(&r.rnea_terms)
            .chain(&r.applied_dq)
            .chain(&r.applied_du)
            .flatten()
            .chain(&r.rnea_applied)
            .copied()
            .collect();
        let jacobian = if partials.len() > r.mass.iter().flatten().count() {
            emitted_ops(lw, partials)
        } else {
            0
        };
        ops_mass_forcing(lw, r) + jacobian
    };
    if cost(&fact, &rf) < cost(&plain, &rp) {
        (fact, rf)
    } else {
        (plain, rp)
    }
}

/// The model with each muscle's undeclared initial contractile-element length filled in
/// as the length with the tendon just slack (`L(q0) - l_slack`, the listings' rule), where the declaration could not evaluate
/// `L` because it is the length of a path through points: here, from the derived
/// length at the declared initial state and the parameters' defaults.
fn initial_muscle_lengths(model: &ir::Model, lw: &Lowerer, roots: &Roots) -> ir::Model {
    let mut out = model.clone();
    let (nq, nv) = (model.coordinates.len(), model.speeds.len());
    let params: Vec<f64> = model.params.iter().map(|p| p.default).collect();
    let mut k = nq + nv;
    for (i, mu) in model.muscles.iter().enumerate() {
        if out.initial[k].is_nan() {
            let init = &model.initial;
            let leaf = |l: &crate::dag::Leaf| match l {
                crate::dag::Leaf::Param(j) => params[*j],
                crate::dag::Leaf::Coord(j) => init[*j],
                crate::dag::Leaf::Speed(j) => init[nq + *j],
                crate::dag::Leaf::Pi => std::f64::consts::PI,
                _ => 0.0,
            };
            let l = lw.dag.eval(roots.muscle_lengths[i], &leaf);
            out.initial[k] = mu.slack_tendon_fiber_length(l, &params);
        }
        k += mu.state_names().len();
    }
    out
}

pub fn generate(model: &ir::Model, source: &str) -> Generated {
    let t0 = Instant::now();
    // the size that matters is the degrees of freedom (speeds; a quaternion's four
    // coordinates are three of them)
    let n = model.speeds.len();
    // above the Jacobian's limit the dense forms cost more than they are worth: the
    // mass matrix and forcing come from the recursions (code size n^2, not n^3 or more)
    // (spatial models: the articulated-body algorithm and recursive Newton-Euler cover
    // every tree, above the Jacobian's limit)
    // (a joint moved by another joint's coordinate takes that joint's speed, which the
    // recursions, one joint's speeds per body, do not cover: Kane's method alone)
    let spatial_recursive = model.dim == 3 && !model.has_coupled_joints();
    let large = if model.dim == 3 {
        n > JACOBIAN_MAX_COORDS && model.muscles.is_empty() && spatial_recursive
    } else {
        n > RECURSIVE_ONLY_ABOVE && crate::recursive::supported(model)
    };
    let options = |frames: bool| Options {
        frames,
        method: model.method,
        // with muscles the state Jacobian composes the skeleton's partials at given
        // muscle forces with the muscle equations' (`muscle_models/`)
        // (trees the analytical derivatives cover, spatial or planar lifted to 3-D,
        // have no size limit; the forward-mode partials stop at JACOBIAN_MAX_COORDS,
        // spatial.rs and dynamics.rs)
        jacobian: true,
        mass_forcing: !large,
        // spatial models: the articulated-body algorithm as well; the emitter keeps
        // whichever form of the accelerations costs fewer operations
        recursive: spatial_recursive,
    };
    // small models: derived both ways, the form with fewer operations kept
    let (d, frames) = if !large && n <= FRAME_ALGEBRA_MAX_COORDS {
        let in_frames = dynamics::derive(model, &options(true));
        let in_ground = dynamics::derive(model, &options(false));
        if form_ops(model, &in_frames) < form_ops(model, &in_ground) {
            (in_frames, true)
        } else {
            (in_ground, false)
        }
    } else {
        (dynamics::derive(model, &options(false)), false)
    };
    let (lw, roots) = lower_best(&d, &|a| a.clone());
    let filled = initial_muscle_lengths(model, &lw, &roots);
    let model = &filled;
    // small models: also the fully substituted, trig-reduced form; the generated
    // code uses whichever form needs fewer operations
    // (not with point kinematics in muscle paths, loads (contacts included) or stops: the
    // square roots of distances, the splines and the contacts' exponentials, substituted
    // and expanded with their derivatives, grow past any memory or patience: 394 s for
    // the drop landing)
    // (nor with splines in the joints' transforms: their pieces, multiplied out through
    // the kinematics, grow the same way)
    let paths = model.uses_point_kinematics() || model.has_piecewise_joints();
    let expanded_form =
        (n <= EXPANDED_MAX_COORDS && !paths).then(|| lower_best(&d, &|a| expanded(&d.tape, a)));
    let (text, latex) = equations::render(
        model,
        &lw,
        &roots,
        expanded_form.as_ref().map(|(l, r)| (l, r)),
    );
    let use_expanded = expanded_form
        .as_ref()
        .is_some_and(|(lx, r)| ops_mass_forcing(lx, r) < ops_mass_forcing(&lw, &roots));
    let (mut rust, stats) = match (&expanded_form, use_expanded) {
        (Some((lx, r)), true) => rust_model::generate(model, lx, r, source),
        _ => rust_model::generate(model, &lw, &roots, source),
    };
    let seconds_main = t0.elapsed().as_secs_f64();
    // Lagrange's equations need minimal coordinates (no quaternions)
    if n <= CROSS_CHECK_MAX_COORDS && model.minimal_coordinates() {
        let other = match model.method {
            ir::Method::Kane => ir::Method::Lagrange,
            ir::Method::Lagrange => ir::Method::Kane,
        };
        let d2 = dynamics::derive(
            model,
            &Options {
                method: other,
                jacobian: false,
                frames,
                mass_forcing: true,
                recursive: false,
            },
        );
        let mut l2 = Lowerer::new(&d2.tape);
        let r2 = lower_roots(&mut l2, &d2, &|a| a.clone());
        rust.push_str(&rust_model::cross_check_module(model, &l2, &r2, other));
    }
    // the reported time is that of the model's own method, as a user would run it
    let seconds = seconds_main;
    Generated {
        rust,
        text,
        latex,
        ops_mass_forcing: stats.ops_mass_forcing,
        ops_jacobian: stats.ops_jacobian,
        quantities: d.tape.quantities.len(),
        seconds,
    }
}
