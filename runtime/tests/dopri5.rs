//! Adaptive Dormand-Prince 5(4): tolerances met against exact solutions, dense
//! output on a grid, FSAL bookkeeping, step-size underflow at a singularity.

mod common;

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    simulate, Inputs, ModelSystem, OdeSystem, SolverKind, SolverOptions, StepFailure, Trajectory,
};
use common::{max_error, run};

fn tight(t_end: f64, rtol: f64) -> SolverOptions {
    SolverOptions::new(0.0, t_end).with_tolerances(rtol * 1e-2, rtol)
}

#[test]
fn dopri5_meets_its_tolerance_against_exact_solutions() {
    let decay = ExponentialDecay { k: 2.0, x0: 1.0 };
    let osc = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.5,
    };
    let relax = StiffRelaxation {
        lambda: 1.0,
        x0: 0.2,
    };
    let act = ActivatedOscillator {
        tau: 0.5,
        q0: 0.3,
        u0: -0.2,
        a0: 0.0,
    };
    type Exact<'a> = &'a dyn Fn(f64) -> Vec<f64>;
    let cases: [(&dyn OdeSystem, Vec<f64>, Exact); 4] = [
        (&decay, decay.initial_state(), &|t| decay.exact(t)),
        (&osc, osc.initial_state(), &|t| osc.exact(t)),
        (&relax, relax.initial_state(), &|t| relax.exact(t)),
        (&act, act.initial_state(), &|t| act.exact(t)),
    ];
    for (i, (sys, x0, exact)) in cases.iter().enumerate() {
        let mut last = f64::INFINITY;
        for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
            let (traj, s) = run(*sys, SolverKind::Dopri5, x0, &tight(10.0, rtol));
            let err = max_error(&traj, exact);
            eprintln!(
                "case {i}: rtol {rtol:e}: max error {err:e} in {} steps ({} rejected)",
                s.steps, s.rejected_steps
            );
            // Global error: local tolerance accumulated over the run, solutions of order 1.
            assert!(err < 10.0 * rtol, "case {i}, rtol {rtol}: error {err}");
            assert!(err < last, "case {i}: error must shrink with the tolerance");
            last = err;
            assert_eq!(traj.last().unwrap().0, 10.0, "ends exactly at t_end");
        }
    }
}

#[test]
fn dopri5_dense_output_on_a_fixed_grid_is_accurate() {
    let osc = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.5,
    };
    let (steps_only, _) = run(
        &osc,
        SolverKind::Dopri5,
        &osc.initial_state(),
        &tight(20.0, 1e-6),
    );
    let step_err = max_error(&steps_only, |t| osc.exact(t));
    let opts = tight(20.0, 1e-6).with_output_interval(0.1);
    let (traj, s) = run(&osc, SolverKind::Dopri5, &osc.initial_state(), &opts);
    assert_eq!(traj.len(), 201);
    for (k, t) in traj.times.iter().enumerate() {
        assert!((t - k as f64 * 0.1).abs() < 1e-12, "sample {k} at {t}");
    }
    // Steps are longer than the grid interval, so most samples are interpolated.
    assert!(s.steps < 120, "{} steps", s.steps);
    let err = max_error(&traj, |t| osc.exact(t));
    eprintln!(
        "dense output error {err:e} vs error at steps {step_err:e}, {} steps",
        s.steps
    );
    // Fourth-order interpolation inside fifth-order steps: no worse than the steps.
    assert!(
        err < 2.0 * step_err,
        "dense output error {err} vs {step_err}"
    );
}

#[test]
fn dopri5_reuses_the_last_stage_fsal() {
    let osc = HarmonicOscillator {
        omega: 3.0,
        q0: 1.0,
        u0: 0.0,
    };
    let opts = SolverOptions::new(1e-3, 5.0).with_tolerances(1e-9, 1e-7);
    let (traj, s) = run(&osc, SolverKind::Dopri5, &osc.initial_state(), &opts);
    // One evaluation for the first stage, then six new ones per attempt.
    assert_eq!(s.rhs_evaluations, 1 + 6 * (s.steps + s.rejected_steps));
    // Every accepted step is sampled.
    assert_eq!(traj.len(), s.steps + 1);
    assert!(traj.times.windows(2).all(|w| w[1] > w[0]));
    assert!(
        s.min_step > 0.0 && s.max_step > 10.0 * opts.step,
        "the step grows from the initial guess"
    );
}

#[test]
fn dopri5_reports_step_size_underflow_at_a_singularity() {
    let p = BlowUp { x0: 1.0 };
    let mut traj = Trajectory::new();
    let err = simulate(
        &p,
        SolverKind::Dopri5,
        &p.initial_state(),
        0.0,
        &tight(2.0, 1e-8),
        &mut traj,
    )
    .expect_err("x' = x^2 reaches infinity at t = 1");
    let step = err.step_error().expect("a step error");
    assert!(
        matches!(step.cause, StepFailure::StepSizeUnderflow { .. }),
        "{err}"
    );
    assert!(
        (step.t - p.blow_up_time()).abs() < 1e-3,
        "failed at t = {}",
        step.t
    );
    // Samples before the failure are kept, and the last one is the reported state.
    let (t_last, x_last) = traj.last().unwrap();
    assert_eq!(t_last, step.t);
    assert_eq!(x_last, step.state.values.as_slice());
    // The numerical singularity is shifted by about the tolerance.
    assert!(traj.times.iter().all(|t| *t < p.blow_up_time() + 1e-6));
    // Away from the singularity the solution is accurate.
    let rel = traj
        .times
        .iter()
        .zip(&traj.states)
        .filter(|(t, _)| **t < 0.99)
        .map(|(t, x)| (x[0] / p.exact(*t)[0] - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(rel < 1e-5, "relative error before the blow-up {rel}");
    let msg = err.to_string();
    assert!(msg.contains("x = ") && msg.contains("underflow"), "{msg}");
}

#[test]
fn dopri5_on_a_model_with_time_dependent_input() {
    let model = SpringModel::default();
    let sys = ModelSystem::new(&model, Inputs::time(|t, u| u[0] = t)).unwrap();
    let (traj, _) = run(&sys, SolverKind::Dopri5, &[0.0, 0.0], &tight(5.0, 1e-9));
    let err = max_error(&traj, |t| model.exact_ramp_response(t));
    assert!(err < 1e-8, "error {err}");
}

#[test]
fn dopri5_agrees_with_fine_rk4_on_van_der_pol() {
    let vdp = VanDerPol { mu: 1.0 };
    let x0 = [2.0, 0.0];
    let (a, _) = run(
        &vdp,
        SolverKind::Dopri5,
        &x0,
        &tight(10.0, 1e-10).with_output_interval(0.5),
    );
    let (b, _) = run(
        &vdp,
        SolverKind::Rk4,
        &x0,
        &SolverOptions::new(1e-3, 10.0).with_output_interval(0.5),
    );
    assert_eq!(a.times.len(), b.times.len());
    for (xa, xb) in a.states.iter().zip(&b.states) {
        for (p, q) in xa.iter().zip(xb) {
            assert!((p - q).abs() < 1e-8, "{p} vs {q}");
        }
    }
}

#[test]
fn dopri5_is_stability_limited_on_a_stiff_problem() {
    // Explicit methods need h < ~3.3 / lambda here no matter the tolerance;
    // backward Euler needs a handful of steps for the same accuracy after the transient.
    let p = StiffRelaxation {
        lambda: 1000.0,
        x0: 0.0,
    };
    let (traj, s) = run(
        &p,
        SolverKind::Dopri5,
        &p.initial_state(),
        &tight(2.0, 1e-4),
    );
    assert!(s.steps > 500, "{} steps", s.steps);
    // Dopri5's real stability interval is about [-3.3, 0]; the controller hovers near it.
    assert!(s.max_step < 5.0 / p.lambda, "max step {}", s.max_step);
    assert!(max_error(&traj, |t| p.exact(t)) < 1e-3);
}
