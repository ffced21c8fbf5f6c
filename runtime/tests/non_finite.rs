//! Blow-ups and non-finite values: every solver stops at the first non-finite
//! state or derivative with an error naming the time and the state; dopri5's
//! step-size underflow names a blown-up solution as such; the option checks run
//! on their own.

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    simulate, validate_options, ModelError, OdeSystem, SimulationError, SolverKind, SolverOptions,
    StepError, StepFailure, Trajectory,
};

/// Run and expect a step error; the last sample must be the reported state.
fn fails(
    sys: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    opts: &SolverOptions,
) -> (StepError, Trajectory, String) {
    let mut traj = Trajectory::new();
    let err =
        simulate(sys, solver, x0, 0.0, opts, &mut traj).expect_err(&format!("{solver} must fail"));
    let msg = err.to_string();
    let e = err
        .step_error()
        .unwrap_or_else(|| panic!("{solver}: not a step error: {msg}"))
        .clone();
    assert_eq!(e.solver, solver.name());
    assert_eq!(
        traj.last().unwrap(),
        (e.t, e.state.values.as_slice()),
        "{solver}: the last sample is the reported state"
    );
    assert!(
        e.state.values.iter().all(|v| v.is_finite()),
        "{solver}: {msg}"
    );
    let first = format!("{} = {:?}", e.state.names[0], e.state.values[0]);
    for needle in [format!("t = {}", e.t), first] {
        assert!(msg.contains(&needle), "{solver}: `{msg}` lacks `{needle}`");
    }
    (e, traj, msg)
}

#[test]
fn every_solver_reports_a_finite_time_blow_up_with_time_and_state() {
    // x' = x^2 from 1 reaches infinity at t = 1.  The explicit fixed-step methods
    // overflow to infinity; backward Euler's implicit equation loses its root
    // (4 h x > 1); dopri5 shrinks its step into the singularity.
    let p = BlowUp { x0: 1.0 };
    let h = 0.01;
    for solver in SolverKind::ALL {
        let opts = if solver.is_adaptive() {
            SolverOptions::new(0.0, 2.0).with_tolerances(1e-10, 1e-8)
        } else {
            SolverOptions::new(h, 2.0)
        };
        let (e, traj, msg) = fails(&p, solver, &p.initial_state(), &opts);
        assert!(e.t > 0.9 && e.t < 2.0, "{solver}: failed at t = {}", e.t);
        // Before the failure each method followed the exact solution's growth.
        assert!(traj.states.iter().all(|x| x[0] >= 1.0));
        match (solver, &e.cause) {
            (SolverKind::Euler | SolverKind::SemiImplicitEuler | SolverKind::Rk4, cause) => {
                let StepFailure::NonFinite { t, state } = cause else {
                    panic!("{solver}: {msg}")
                };
                assert_eq!(*t, e.t + h, "{solver}");
                assert_eq!(state.non_finite(), vec!["x"], "{solver}");
            }
            (SolverKind::BackwardEuler, cause) => {
                assert!(
                    matches!(cause, StepFailure::NewtonNoConvergence { .. }),
                    "{msg}"
                );
                // x1 = x0 + h x1^2 has no root once 4 h x0 > 1.
                assert!(4.0 * h * e.state.values[0] > 1.0, "{msg}");
            }
            (SolverKind::Dopri5, cause) => {
                let StepFailure::StepSizeUnderflow { max_abs_state, .. } = cause else {
                    panic!("{msg}")
                };
                assert!((e.t - p.blow_up_time()).abs() < 1e-3, "{msg}");
                assert_eq!(*max_abs_state, e.state.values[0].abs());
                // A true singularity with a moderate state: called that, with the size.
                assert!(*max_abs_state < 1e100, "{msg}");
                let size = format!("largest |state| = {max_abs_state:e}");
                assert!(msg.contains(&size) && msg.contains("singular"), "{msg}");
            }
            (SolverKind::Radau5 | SolverKind::Bdf, cause) => {
                // Newton fails ever closer to the singularity until the step underflows
                assert!(
                    matches!(cause, StepFailure::StepSizeUnderflow { .. }),
                    "{msg}"
                );
                assert!((e.t - p.blow_up_time()).abs() < 1e-3, "{msg}");
            }
        }
    }
}

#[test]
fn every_solver_stops_at_a_finite_state_whose_derivative_is_not_finite() {
    // x = 1e200 is finite, x' = x^2 is not.
    let p = BlowUp { x0: 1e200 };
    let h = 0.1;
    let runs = [
        (SolverKind::Euler, h),
        (SolverKind::SemiImplicitEuler, h),
        (SolverKind::Rk4, h),
        (SolverKind::BackwardEuler, h),
        (SolverKind::Dopri5, h),
        // dopri5 choosing its own first step.
        (SolverKind::Dopri5, 0.0),
    ];
    for (solver, step) in runs {
        let opts = SolverOptions::new(step, 1.0);
        let (e, traj, msg) = fails(&p, solver, &p.initial_state(), &opts);
        assert_eq!((e.step, e.t), (1, 0.0), "{solver}: {msg}");
        assert_eq!(e.state.values, vec![1e200]);
        assert_eq!(traj.len(), 1, "{solver}: only the initial sample");
        match &e.cause {
            // The explicit methods' new state is already infinite.
            StepFailure::NonFinite { t, state } => {
                assert!(!solver.is_adaptive() && solver != SolverKind::BackwardEuler);
                assert_eq!((*t, state.values[0]), (h, f64::INFINITY), "{solver}");
            }
            // No step size helps (dopri5), and Newton cannot start (backward Euler).
            StepFailure::NonFiniteDerivative {
                t,
                state,
                derivative,
            } => {
                assert!(
                    matches!(solver, SolverKind::Dopri5 | SolverKind::BackwardEuler),
                    "{solver}: {msg}"
                );
                // Backward Euler evaluates f at the end of the step, from the old state.
                let t_eval = if solver.is_adaptive() { 0.0 } else { h };
                assert_eq!(*t, t_eval, "{solver}");
                assert_eq!(state.values, vec![1e200], "{solver}");
                assert_eq!(derivative.values, vec![f64::INFINITY], "{solver}");
                assert_eq!(derivative.non_finite(), vec!["x"], "{solver}");
                assert!(msg.contains("right-hand side is not finite"), "{msg}");
            }
            _ => panic!("{solver}: {msg}"),
        }
    }
}

#[test]
fn dopri5_names_a_blown_up_solution_instead_of_a_singularity() {
    // With atol = rtol = 1 dopri5 takes steps far beyond its stability limit on a
    // stiff-ish oscillator; the amplitude grows geometrically
    // until the trial stages overflow and the step underflows.
    let p = HarmonicOscillator {
        omega: 10.0,
        q0: 1.0,
        u0: 0.0,
    };
    let opts = SolverOptions::new(0.0, 1000.0).with_tolerances(1.0, 1.0);
    let (e, traj, msg) = fails(&p, SolverKind::Dopri5, &p.initial_state(), &opts);
    let StepFailure::StepSizeUnderflow {
        max_abs_state,
        error_estimate,
        ..
    } = e.cause
    else {
        panic!("{msg}")
    };
    // The exact solution stays within |q| <= 1, |q_dot| <= 10.
    let largest = e.state.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert_eq!(max_abs_state, largest);
    assert!(max_abs_state > 1e100, "{msg}");
    assert!(traj.states[..traj.len() - 1]
        .iter()
        .all(|x| x.iter().all(|v| v.abs() <= largest)));
    assert_eq!(error_estimate, f64::INFINITY, "the trial stages overflowed");
    let size = format!("largest |state| = {max_abs_state:e}");
    assert!(msg.contains("blew up") && msg.contains(&size), "{msg}");
    assert!(!msg.contains("singular"), "not a singularity: {msg}");
}

/// x' = -x with a Jacobian that is NaN (as `0 * inf` in generated code would give).
struct NanJacobian;

impl OdeSystem for NanJacobian {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = -x[0];
        Ok(())
    }
    fn jacobian(
        &self,
        _t: f64,
        _x: &[f64],
        jac: &mut nalgebra::DMatrix<f64>,
    ) -> Result<bool, ModelError> {
        jac[(0, 0)] = f64::NAN;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
}

#[test]
fn backward_euler_names_a_non_finite_jacobian() {
    let opts = SolverOptions::new(0.1, 1.0);
    let (e, _, msg) = fails(&NanJacobian, SolverKind::BackwardEuler, &[0.5], &opts);
    assert_eq!((e.step, e.t), (1, 0.0));
    let StepFailure::NonFiniteJacobian { t, state, columns } = &e.cause else {
        panic!("{msg}")
    };
    assert_eq!(
        (*t, state.values.clone(), columns.clone()),
        (0.1, vec![0.5], vec!["x".to_string()])
    );
    assert!(msg.contains("Jacobian is not finite"), "{msg}");
}

#[test]
fn options_are_checked_without_running() {
    let p = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    let x0 = p.initial_state();
    let ok = SolverOptions::new(0.1, 1.0);
    for solver in SolverKind::ALL {
        validate_options(&p, solver, &x0, 0.0, &ok).unwrap();
    }
    // Each bad case is rejected by validate_options exactly as simulate rejects it.
    let loose = SolverOptions::new(0.1, 1.0).with_tolerances(0.0, 0.0);
    let cases: [(SolverKind, &[f64], SolverOptions); 5] = [
        (SolverKind::Rk4, &x0, SolverOptions::new(0.0, 1.0)),
        (SolverKind::Euler, &x0, SolverOptions::new(0.1, -1.0)),
        (SolverKind::Rk4, &[1.0], ok.clone()),
        (SolverKind::Euler, &[f64::NAN, 0.0], ok.clone()),
        (SolverKind::Dopri5, &x0, loose),
    ];
    for (solver, x0, opts) in &cases {
        let checked = validate_options(&p, *solver, x0, 0.0, opts).unwrap_err();
        let mut traj = Trajectory::new();
        let run = simulate(&p, *solver, x0, 0.0, opts, &mut traj).unwrap_err();
        assert_eq!(checked.to_string(), run.to_string());
        assert!(
            matches!(
                checked,
                SimulationError::InvalidOptions(_)
                    | SimulationError::StateLength { .. }
                    | SimulationError::NonFiniteInitialState { .. }
            ),
            "{checked}"
        );
        assert!(traj.is_empty());
    }
}
