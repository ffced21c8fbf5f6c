//! The muscle equations generated symbolically (codegen `muscle_models/`) against the
//! runtime's muscle elements (the reference: Thelen's equals OpenSim 4.6, the Hill
//! muscle the chapter's listings), and the state Jacobian they give (skeleton, muscle
//! lengths through `q`, fiber lengths and activations) against central finite
//! differences of the state derivative, at states along a run of each model.

mod common;

use biomotion::linkage;
use biomotion::models;
use biomotion::runtime::muscle::EvalMode;
use biomotion::runtime::{
    simulate, Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory,
};

#[path = "models/degroote_knee.rs"]
#[allow(dead_code)]
mod degroote_knee;

/// The shipped models with muscles (Hill, Thelen 2003; De Groote 2016 in
/// `degroote_knee`), arm26 with a path over an ellipsoid.
const MODELS: [&str; 8] = [
    "knee_extension",
    "knee_extension_path",
    "knee_activation",
    "muscle_eccentric",
    "muscle_ramp",
    "leg6dof9musc_pelvis_locked",
    "leg6dof9musc",
    // BIClong over an ellipsoid: its jet's Hessian in the Jacobian
    "arm26",
];

/// Excitations of 0.3 where a model has inputs (the leg's `e_NAME`), so its muscles
/// are active; the chapter models drive their own.
fn inputs(m: &dyn Model) -> Vec<f64> {
    vec![0.3; m.input_names().len()]
}

/// States along a short run from the model's default state (equilibrated muscles).
fn states(name: &str, m: &dyn Model) -> Vec<(f64, Vec<f64>)> {
    let inputs = inputs(m);
    let mut x0 = m.default_state();
    // activations rising towards the excitation (an undamped De Groote muscle has no
    // fiber velocity at zero activation; at the excitation itself Thelen's activation
    // rate switches time constants, a kink)
    for (v, n) in x0.iter_mut().zip(m.state_names()) {
        if n == "A" || n.ends_with("_A") {
            *v = 0.2;
        }
    }
    m.equilibrate_muscles(0.0, &mut x0, &inputs)
        .expect("equilibrium");
    let sys = ModelSystem::new(m, Inputs::Constant(inputs)).expect("system");
    // the chapter models over their declared runs (the ramps start at 1 s)
    let t_end = if name.contains("leg") || name == "arm26" {
        0.1
    } else {
        m.default_settings().t_end
    };
    let mut opts = SolverOptions::new(0.0, t_end)
        .with_tolerances(1e-9, 1e-9)
        .with_output_interval(t_end.min(1.0) / 40.0);
    // the knee models end at full extension
    opts.events = biomotion::simulation::stop_events(m);
    let mut traj = Trajectory::new();
    simulate(&sys, SolverKind::Dopri5, &x0, 0.0, &opts, &mut traj).expect("run");
    traj.times.into_iter().zip(traj.states).collect()
}

#[test]
fn generated_jacobians_equal_finite_differences() {
    let mut all: Vec<(&str, Box<dyn Model>)> = MODELS
        .iter()
        .map(|&n| (n, models::by_name(n).expect("model")))
        .collect();
    all.push(("degroote_knee", Box::new(degroote_knee::Model::default())));
    for (name, m) in all {
        let ins = inputs(m.as_ref());
        let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(ins.clone())).unwrap();
        let mut worst = 0.0f64;
        // not where a muscle is (nearly) isometric: at rest it sits exactly at the
        // force-velocity curve's switch from shortening to lengthening, where differences
        // straddle the kink (they give the mean of the two slopes)
        let v_ce: Vec<usize> = m
            .output_names()
            .iter()
            .enumerate()
            .filter(|(_, n)| n.ends_with("V_CE"))
            .map(|(i, _)| i)
            .collect();
        let mut out = vec![0.0; m.output_names().len()];
        let mut checked = 0;
        for (t, x) in states(name, m.as_ref()) {
            // (NaN: the listing's abort, a muscle just past isometric)
            m.outputs(t, &x, &ins, &mut out).unwrap();
            if v_ce.iter().any(|&i| !(out[i].abs() >= 1e-4)) {
                continue;
            }
            checked += 1;
            let err = common::jacobian::jacobian_error(&sys, t, &x)
                .unwrap_or_else(|| panic!("{name}: no generated Jacobian"));
            // the free leg's differences are noisy near 1e-6 (its pelvis translations,
            // on which nothing depends, and the conditioning of its mass matrix)
            let tol = if name == "leg6dof9musc" { 1e-5 } else { 1e-6 };
            assert!(
                err < tol,
                "{name}: Jacobian off by {err:e} at t = {t}, x = {x:?}"
            );
            worst = worst.max(err);
        }
        assert!(checked >= 3, "{name}: only {checked} states away from rest");
        eprintln!("{name}: {checked} states, worst scaled Jacobian difference {worst:e}");
    }
}

/// Generated muscle forces and state rates against the runtime's elements at the
/// states of a run.
macro_rules! equations_match_elements {
    ($test:ident, $m:path) => {
        #[test]
        fn $test() {
            use $m as g;
            let model = g::Model::default();
            let p = &model.params;
            let ins = inputs(&model);
            let mut inputs_arr = [0.0; g::NI];
            inputs_arr.copy_from_slice(&ins);
            let (mut worst_f, mut worst_r, mut n) = (0.0f64, 0.0f64, 0);
            for (t, x) in states(stringify!($test), &model) {
                let xs: [f64; g::NS] = x.clone().try_into().unwrap();
                let (q, _) = g::split_state(&xs);
                let l = g::muscle_lengths(t, p, &q, &inputs_arr);
                let e = g::excitations(t, p, &inputs_arr);
                let mut xm = [0.0; g::NMS];
                xm.copy_from_slice(&xs[g::NX..]);
                let vr = g::muscle_roots(p, &l, &xm, &e).unwrap();
                let (f, r) = g::muscle_dynamics(p, &l, &xm, &e, &vr);
                // the form with partials shares subexpressions differently: round-off
                let (f2, r2, _) = g::muscle_dynamics_partials(p, &l, &xm, &e, &vr);
                for (a, b) in f.iter().chain(&r).zip(f2.iter().chain(&r2)) {
                    assert!((a - b).abs() <= 1e-12 * b.abs().max(1e-3), "{a} vs {b}");
                }
                let ms = g::muscle_states(p, t, &xs, &inputs_arr, EvalMode::Trial).unwrap();
                let el = g::muscle_elements(p);
                for i in 0..g::NM {
                    let (lce, act) = g::MUSCLE_STATES[i];
                    // relative, but velocities near rest are differences of O(1) terms
                    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
                    let ef = rel(f[i], ms[i].force);
                    let ev = rel(r[lce - g::NX], ms[i].v_ce);
                    assert!(
                        ef < 1e-12 && ev < 1e-12,
                        "muscle {i} at t = {t}: F {} vs {}, V_CE {} vs {}",
                        f[i],
                        ms[i].force,
                        r[lce - g::NX],
                        ms[i].v_ce
                    );
                    worst_f = worst_f.max(ef);
                    worst_r = worst_r.max(ev);
                    if let Some(a) = act {
                        let want = el[i].activation_rate(e[i], xs[a]);
                        let ea = rel(r[a - g::NX], want);
                        assert!(
                            ea < 1e-12,
                            "muscle {i} at t = {t}: dA/dt {} vs {want}",
                            r[a - g::NX]
                        );
                        worst_r = worst_r.max(ea);
                    }
                    n += 1;
                }
            }
            eprintln!(
                "{}: {n} muscle states, worst relative force {worst_f:e}, rate {worst_r:e}",
                stringify!($m)
            );
        }
    };
}

equations_match_elements!(
    knee_extension_equations_match_the_hill_element,
    models::knee_extension
);
equations_match_elements!(
    knee_activation_equations_match_the_hill_element,
    models::knee_activation
);
equations_match_elements!(
    muscle_eccentric_equations_match_the_hill_element,
    models::muscle_eccentric
);
equations_match_elements!(
    muscle_ramp_equations_match_the_hill_element,
    models::muscle_ramp
);
equations_match_elements!(
    leg_equations_match_the_thelen_elements,
    models::leg6dof9musc_pelvis_locked
);
equations_match_elements!(
    degroote_equations_match_the_degroote_elements,
    degroote_knee
);
