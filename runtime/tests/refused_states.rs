//! Trial states the model refuses: every solver answers a refused stage or Newton
//! iterate with a shorter step (an adaptive method) or sub-steps (a fixed-step
//! one), so a run whose solution stays where the model is defined completes and
//! equals the exact solution; a run that must leave that region fails naming the
//! model's refusal, the time and the state.

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{simulate, SolverKind, SolverOptions, StepFailure, Trajectory};

/// `x' = -10 x` from 1, refusing a negative state.  With `h k >= 1.5` the fourth
/// stage of a Runge-Kutta step lands below zero (rk4: `1 - 1.5 (1 - 0.75 (1 - 0.75))`),
/// while the solution never does.
fn decay() -> Refusing<ExponentialDecay> {
    Refusing::new(ExponentialDecay { k: 10.0, x0: 1.0 }, 0, 0.0, f64::INFINITY)
}

fn relative_error(got: f64, exact: f64) -> f64 {
    (got - exact).abs() / exact.abs()
}

#[test]
fn a_refused_stage_splits_a_fixed_step_into_the_sub_steps_it_takes() {
    // rk4 at h = 0.15 is refused in every step and crosses it as two halves, so
    // it must equal rk4 at h = 0.075 on the same problem without the bound.
    let sys = decay();
    let mut traj = Trajectory::new();
    let split = simulate(
        &sys,
        SolverKind::Rk4,
        &[1.0],
        0.0,
        &SolverOptions::new(0.15, 0.6),
        &mut traj,
    )
    .expect("rk4 with refused stages");
    assert!(
        sys.refusals.get() >= 4,
        "refused {} stages",
        sys.refusals.get()
    );
    assert_eq!(
        traj.len(),
        5,
        "samples at the steps' ends, not the sub-steps'"
    );
    let plain = ExponentialDecay { k: 10.0, x0: 1.0 };
    let mut half = Trajectory::new();
    let reference = simulate(
        &plain,
        SolverKind::Rk4,
        &[1.0],
        0.0,
        &SolverOptions::new(0.075, 0.6),
        &mut half,
    )
    .unwrap();
    let (a, b) = (split.x_final[0], reference.x_final[0]);
    assert!(relative_error(a, b) < 1e-12, "split {a:e}, h/2 {b:e}");
    assert!(traj.states.iter().all(|x| x[0] > 0.0));
}

#[test]
fn a_refused_stage_shortens_an_adaptive_step() {
    // dopri5 given a first step of 0.5 (h k = 5): its stages go negative, the
    // step is rejected and retried shorter rather than ending the run.
    for solver in [SolverKind::Dopri5, SolverKind::Radau5, SolverKind::Bdf] {
        let sys = decay();
        let opts = SolverOptions::new(0.5, 1.0).with_tolerances(1e-12, 1e-10);
        let mut traj = Trajectory::new();
        let summary = simulate(&sys, solver, &[1.0], 0.0, &opts, &mut traj)
            .unwrap_or_else(|e| panic!("{solver}: {e}"));
        assert_eq!(summary.t_final, 1.0, "{solver}");
        if solver == SolverKind::Dopri5 {
            assert!(sys.refusals.get() > 0, "{solver}: no stage was refused");
        }
        assert!(traj.states.iter().all(|x| x[0] >= 0.0), "{solver}");
        let exact = sys.inner.exact(1.0)[0];
        let got = summary.x_final[0];
        assert!(
            relative_error(got, exact) < 1e-6,
            "{solver}: x(1) = {got:e}, exact {exact:e}"
        );
    }
}

#[test]
fn implicit_methods_retry_refused_newton_iterates() {
    // x' = -tanh x from 3: Newton's first iterate for h >= 4 lands near -0.8 and
    // below (the Jacobian at 3 is -0.0099), refused below -0.5; the solution
    // decays monotonically to 0.18 at t = 4 and stays positive.
    for solver in [
        SolverKind::BackwardEuler,
        SolverKind::Radau5,
        SolverKind::Bdf,
    ] {
        let sys = Refusing::new(TanhDecay { k: 1.0, x0: 3.0 }, 0, -0.5, f64::INFINITY);
        let opts = SolverOptions::new(4.0, 4.0).with_tolerances(1e-10, 1e-10);
        let mut traj = Trajectory::new();
        let summary = simulate(&sys, solver, &[3.0], 0.0, &opts, &mut traj)
            .unwrap_or_else(|e| panic!("{solver}: {e}"));
        assert_eq!(summary.t_final, 4.0, "{solver}");
        assert!(
            sys.refusals.get() > 0,
            "{solver}: no Newton iterate was refused"
        );
        let got = summary.x_final[0];
        // Backward Euler's refused step of 4 is crossed as two of 2 (the second
        // half is the rest of the step): it equals the method at h = 2 unbounded.
        let expected = if solver.is_adaptive() {
            sys.inner.exact(4.0)[0]
        } else {
            let mut plain = Trajectory::new();
            simulate(
                &sys.inner,
                solver,
                &[3.0],
                0.0,
                &SolverOptions::new(2.0, 4.0),
                &mut plain,
            )
            .unwrap()
            .x_final[0]
        };
        let tol = if solver.is_adaptive() { 1e-6 } else { 1e-12 };
        assert!(
            relative_error(got, expected) < tol,
            "{solver}: x(4) = {got}, expected {expected}"
        );
        assert!(got > 0.0, "{solver}");
    }
}

#[test]
fn a_solution_that_must_leave_the_region_fails_naming_the_refusal() {
    // x' = -x refusing x < 0.5: the solution itself crosses 0.5 at t = ln 2.
    for solver in SolverKind::ALL {
        let sys = Refusing::new(ExponentialDecay { k: 1.0, x0: 1.0 }, 0, 0.5, f64::INFINITY);
        let opts = SolverOptions::new(0.01, 2.0).with_tolerances(1e-8, 1e-8);
        let mut traj = Trajectory::new();
        let err = simulate(&sys, solver, &[1.0], 0.0, &opts, &mut traj)
            .expect_err(&format!("{solver} must fail"));
        let msg = err.to_string();
        let step = err
            .step_error()
            .unwrap_or_else(|| panic!("{solver}: {msg}"));
        // Euler evaluates accepted states only: it stepped past the bound and its
        // next start is refused; the others retried ever shorter steps.
        match &step.cause {
            StepFailure::Model(cause) => {
                assert!(
                    matches!(solver, SolverKind::Euler | SolverKind::SemiImplicitEuler),
                    "{solver}: {msg}"
                );
                assert!(cause.to_string().contains("outside [0.5, inf]"), "{msg}");
            }
            StepFailure::Refused { cause, h, h_min } => {
                assert!(cause.to_string().contains("outside [0.5, inf]"), "{msg}");
                assert!(
                    h < h_min,
                    "{solver}: gave up at h = {h:e} above the minimum {h_min:e}"
                );
                assert!(msg.contains("refused"), "{msg}");
            }
            other => panic!("{solver}: {other}"),
        }
        // it fails where the solution reaches the bound, not before
        let t_cross = std::f64::consts::LN_2;
        assert!(
            (step.t - t_cross).abs() <= 0.011,
            "{solver}: failed at t = {} (the solution reaches 0.5 at {t_cross})",
            step.t
        );
        assert!(
            msg.contains(&format!("t = {}", step.t)),
            "{solver}: `{msg}`"
        );
    }
}
