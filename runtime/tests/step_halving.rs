//! The step-halving accuracy check against exact solutions.

mod common;

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    converged_step, estimate_order, step_halving, SolverKind, SolverOptions, StepHalvingError,
};
use common::{max_error_per_state, run};

#[test]
fn richardson_estimate_matches_the_true_error_of_the_finer_run() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let opts = SolverOptions::new(0.01, 2.0);
    for solver in [
        SolverKind::Euler,
        SolverKind::BackwardEuler,
        SolverKind::Rk4,
    ] {
        let r = step_halving(&p, solver, &p.initial_state(), 0.0, &opts).unwrap();
        assert_eq!(r.common_samples, 201);
        assert_eq!(r.t_last, 2.0);
        let (fine, _) = run(
            &p,
            solver,
            &p.initial_state(),
            &SolverOptions::new(0.005, 2.0),
        );
        let true_err = max_error_per_state(&fine, |t| p.exact(t))[0];
        let ratio = r.error_estimate[0] / true_err;
        eprintln!(
            "{solver}: estimate {:e}, true {true_err:e}, ratio {ratio:.4}",
            r.error_estimate[0]
        );
        assert!((ratio - 1.0).abs() < 0.05, "{solver}: ratio {ratio}");
        // Relative to the state's largest magnitude (1 here).
        assert!((r.max_rel_diff[0] - r.max_abs_diff[0]).abs() < 1e-15);
    }
}

#[test]
fn observed_orders_match_the_nominal_orders() {
    let decay = ExponentialDecay { k: 1.0, x0: 1.0 };
    let osc = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.5,
    };
    let act = ActivatedOscillator {
        tau: 0.5,
        q0: 0.3,
        u0: -0.2,
        a0: 0.0,
    };
    let cases = [
        (
            SolverKind::Euler,
            0.01,
            &decay as &dyn biomotion_runtime::OdeSystem,
            decay.initial_state(),
        ),
        (
            SolverKind::SemiImplicitEuler,
            0.004,
            &act,
            act.initial_state(),
        ),
        (
            SolverKind::BackwardEuler,
            0.01,
            &decay,
            decay.initial_state(),
        ),
        (SolverKind::Rk4, 0.1, &osc, osc.initial_state()),
        (SolverKind::Rk4, 0.05, &act, act.initial_state()),
    ];
    for (solver, h, sys, x0) in cases {
        let est = estimate_order(sys, solver, &x0, 0.0, &SolverOptions::new(h, 3.0)).unwrap();
        eprintln!(
            "{solver} (h = {h}): observed order {:.3}, per state {:?}",
            est.overall, est.per_state
        );
        let p = solver.order() as f64;
        assert!(
            (est.overall - p).abs() < 0.1 * p,
            "{solver}: {}",
            est.overall
        );
        for o in &est.per_state {
            assert!((o - p).abs() < 0.1 * p, "{solver}: per state {o}");
        }
    }
}

#[test]
fn converged_step_halves_until_the_runs_agree() {
    // Euler on decay: e(h) ~ (h/2) t e^{-t}, so the h vs h/2 difference is about
    // (h/4) max_t t e^{-t} = 0.092 h, and a relative tolerance of 1e-3 needs
    // h <= 0.0109: from 0.1 that is 4 halvings (h = 0.00625).
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let opts = SolverOptions::new(0.1, 3.0);
    let c = converged_step(&p, SolverKind::Euler, &[1.0], 0.0, &opts, 1e-3, 10).unwrap();
    assert_eq!(c.halvings, 4);
    assert_eq!(c.step, 0.1 / 16.0);
    assert!(c.report.max_rel() <= 1e-3);
    // The true error at that step is about twice the difference (first order).
    let (traj, _) = run(
        &p,
        SolverKind::Euler,
        &[1.0],
        &SolverOptions::new(c.step, 3.0),
    );
    let err = max_error_per_state(&traj, |t| p.exact(t))[0];
    assert!(err < 2.2e-3 && err > 1e-3, "true error {err}");
}

#[test]
fn converged_step_gives_up_after_the_allowed_halvings() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let opts = SolverOptions::new(0.1, 1.0);
    let e = converged_step(&p, SolverKind::Euler, &[1.0], 0.0, &opts, 1e-9, 3).unwrap_err();
    match e {
        StepHalvingError::NotConverged {
            halvings,
            last_h,
            last_rel_diff,
            tol,
        } => {
            assert_eq!((halvings, last_h, tol), (3, 0.1 / 8.0, 1e-9));
            assert!(last_rel_diff > 1e-3);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn step_halving_compares_on_the_output_grid_and_refuses_adaptive_solvers() {
    let p = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    let opts = SolverOptions::new(0.01, 2.0).with_output_interval(0.1);
    let r = step_halving(
        &p,
        SolverKind::SemiImplicitEuler,
        &p.initial_state(),
        0.0,
        &opts,
    )
    .unwrap();
    assert_eq!(r.common_samples, 21);
    assert_eq!(r.state_names, vec!["q", "q_dot"]);
    let e = step_halving(&p, SolverKind::Dopri5, &p.initial_state(), 0.0, &opts).unwrap_err();
    assert!(matches!(
        e,
        StepHalvingError::AdaptiveSolver(SolverKind::Dopri5)
    ));
}

#[test]
fn a_failing_run_is_reported_with_its_step() {
    let p = BlowUp { x0: 1.0 };
    let e = step_halving(
        &p,
        SolverKind::Euler,
        &[1.0],
        0.0,
        &SolverOptions::new(0.01, 2.0),
    )
    .unwrap_err();
    assert!(
        matches!(e, StepHalvingError::Simulation { h, .. } if h == 0.01),
        "{e}"
    );
}
