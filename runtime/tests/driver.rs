//! The driver: step counts and times, failure reports with the samples before
//! them, stop events, progress, option validation, solver names.

mod common;

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    simulate, FnSink, LastSample, ModelError, OdeSystem, SimulationError, SinkError, SolverKind,
    SolverOptions, StepFailure, StopReason, Tee, Trajectory,
};
use common::run;
use std::sync::{Arc, Mutex};

#[test]
fn fixed_step_runs_take_t_end_over_h_steps_without_time_drift() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let h = 0.001;
    let opts = SolverOptions::new(h, 1.5);
    for solver in [
        SolverKind::Euler,
        SolverKind::SemiImplicitEuler,
        SolverKind::Rk4,
        SolverKind::BackwardEuler,
    ] {
        let mut traj = Trajectory::new();
        let s = simulate(&p, solver, &p.initial_state(), 0.5, &opts, &mut traj).unwrap();
        assert_eq!(s.steps, 1000, "{solver}");
        assert_eq!(traj.len(), 1001);
        for (k, t) in traj.times.iter().enumerate() {
            assert_eq!(*t, 0.5 + k as f64 * h, "{solver}, sample {k}");
        }
        assert!((s.t_final - 1.5).abs() < 1e-15);
        assert_eq!(s.stop, StopReason::EndTime);
    }
    // Accumulating t += h would have drifted by many ulps by now.
    let accumulated = (0..1000).fold(0.5, |t, _| t + h);
    assert!((accumulated - 1.5).abs() > 1e-14);
    // A span that is not a multiple of h ends with a shortened step at t_end
    // (tests/end_time.rs checks the states).
    let (traj, s) = run(&p, SolverKind::Euler, &[1.0], &SolverOptions::new(0.3, 1.0));
    assert_eq!((s.steps, traj.len()), (4, 5));
    assert_eq!(s.t_final, 1.0);
}

#[test]
fn output_interval_decimates_fixed_step_samples() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let opts = SolverOptions::new(0.001, 1.0).with_output_interval(0.01);
    let (traj, s) = run(&p, SolverKind::Rk4, &[1.0], &opts);
    assert_eq!(s.steps, 1000);
    assert_eq!((traj.len(), s.samples), (101, 101));
    for (j, t) in traj.times.iter().enumerate() {
        assert_eq!(*t, (10 * j) as f64 * 0.001);
    }
}

#[test]
fn a_blow_up_is_reported_with_time_step_and_state_and_earlier_samples_kept() {
    // Forward Euler on x' = x^2 overflows to infinity shortly after t = 1.
    let p = BlowUp { x0: 1.0 };
    let h = 0.01;
    let mut traj = Trajectory::new();
    let err = simulate(
        &p,
        SolverKind::Euler,
        &p.initial_state(),
        0.0,
        &SolverOptions::new(h, 2.0),
        &mut traj,
    )
    .expect_err("must blow up");
    let e = err.step_error().expect("a step error");
    let StepFailure::NonFinite {
        t: t_bad,
        state: bad,
    } = &e.cause
    else {
        panic!("expected a non-finite state, got {err}");
    };
    assert_eq!(e.solver, "euler");
    assert_eq!(e.h, h);
    assert_eq!(e.t, (e.step - 1) as f64 * h);
    assert_eq!(*t_bad, e.step as f64 * h);
    assert!(e.t > 1.0 && e.t < 2.0, "blew up at {}", e.t);
    assert!(bad.values[0].is_infinite() && bad.non_finite() == vec!["x"]);
    // Every sample before the failure is in the sink: the initial state and
    // the step - 1 successful steps, the last one being the reported state.
    assert_eq!(traj.len(), e.step);
    assert_eq!(traj.last().unwrap(), (e.t, e.state.values.as_slice()));
    assert!(traj.states.iter().all(|x| x[0].is_finite()));
    // Independent check of the Euler recursion up to the failure.
    let mut x = 1.0f64;
    for state in &traj.states {
        assert_eq!(state[0], x);
        x += h * (x * x);
    }
    assert!(x.is_infinite());
    let msg = err.to_string();
    for needle in [
        format!("step {}", e.step),
        format!("t = {}", e.t),
        "x = ".into(),
        "non-finite".into(),
    ] {
        assert!(msg.contains(&needle), "`{msg}` lacks `{needle}`");
    }
}

/// A system whose right-hand side fails once x exceeds a limit.
struct FailsAbove(f64);

impl OdeSystem for FailsAbove {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        if x[0] > self.0 {
            return Err(ModelError::Other(format!(
                "x = {} beyond the model's range",
                x[0]
            )));
        }
        dx[0] = 1.0;
        Ok(())
    }
    fn state_names(&self) -> Vec<String> {
        vec!["length".into()]
    }
}

#[test]
fn a_right_hand_side_error_is_reported_for_every_solver() {
    for solver in SolverKind::ALL {
        let mut traj = Trajectory::new();
        let opts = SolverOptions::new(0.1, 5.0);
        let err = simulate(&FailsAbove(2.05), solver, &[0.0], 0.0, &opts, &mut traj)
            .expect_err("x = t passes 2.05");
        let e = err.step_error().expect("a step error");
        // Either the step's start state itself is refused (Euler stepped past
        // 2.05 without evaluating its end) or every shorter trial was, down to
        // the smallest step: both name the model's message.
        let refusal = match &e.cause {
            StepFailure::Model(m) => m,
            StepFailure::Refused { cause, .. } => cause.as_ref(),
            other => panic!("{solver}: {other}"),
        };
        assert!(matches!(refusal, ModelError::Other(_)), "{solver}: {err}");
        assert!(
            err.to_string().contains("beyond the model's range"),
            "{err}"
        );
        // The failing evaluation is at x > 2.05, within a step of t = 2.05
        // (dopri5's steps grow large on this trivial problem).
        let t_min = if solver.is_adaptive() { 0.0 } else { 1.9 };
        assert!(e.t > t_min && e.t <= 2.1 + 1e-9, "{solver}: t = {}", e.t);
        assert!(
            e.t + e.h > 2.05 - 1e-9,
            "{solver}: the failing step reaches past 2.05"
        );
        assert_eq!(traj.last().unwrap().0, e.t, "{solver}");
        assert!(err.to_string().contains("length = "), "{err}");
    }
}

#[test]
fn a_stop_event_ends_the_run_at_the_first_step_where_it_holds() {
    let p = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    let h = 1e-3;
    let opts = SolverOptions::new(h, 10.0).with_stop_event("q crosses zero", |_, x| x[0] <= 0.0);
    for solver in [
        SolverKind::Rk4,
        SolverKind::SemiImplicitEuler,
        SolverKind::Dopri5,
    ] {
        let (traj, s) = run(&p, solver, &p.initial_state(), &opts);
        let StopReason::Event { name, t } = &s.stop else {
            panic!("{solver}: stopped for {:?}", s.stop);
        };
        assert_eq!(name, "q crosses zero");
        assert_eq!(*t, s.t_final);
        assert_eq!(traj.last().unwrap().0, s.t_final);
        // Exact crossing at pi/2; the event is detected within one step.
        let max_step = if solver == SolverKind::Dopri5 {
            s.max_step
        } else {
            h
        };
        assert!(
            s.t_final >= std::f64::consts::FRAC_PI_2 - 1e-6,
            "{solver}: {}",
            s.t_final
        );
        assert!(
            s.t_final <= std::f64::consts::FRAC_PI_2 + max_step + 1e-9,
            "{solver}: {}",
            s.t_final
        );
        assert!(s.x_final[0] <= 0.0);
        let before = &traj.states[traj.len() - 2];
        assert!(
            before[0] > 0.0,
            "{solver}: the previous sample has not crossed"
        );
    }
}

#[test]
fn a_stop_event_true_at_the_start_takes_no_step() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let opts = SolverOptions::new(0.01, 1.0).with_stop_event("always", |_, _| true);
    let (traj, s) = run(&p, SolverKind::Euler, &[1.0], &opts);
    assert_eq!((s.steps, traj.len(), s.t_final), (0, 1, 0.0));
    assert!(matches!(s.stop, StopReason::Event { .. }));
}

#[test]
fn progress_is_reported_from_zero_to_one() {
    let seen = Arc::new(Mutex::new(Vec::new()));
    let log = seen.clone();
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    for solver in [SolverKind::Euler, SolverKind::Dopri5] {
        seen.lock().unwrap().clear();
        let log = log.clone();
        let opts =
            SolverOptions::new(1e-4, 2.0).with_progress(move |f| log.lock().unwrap().push(f));
        run(&p, solver, &[1.0], &opts);
        let v = seen.lock().unwrap().clone();
        assert_eq!(v.first(), Some(&0.0));
        assert_eq!(v.last(), Some(&1.0));
        assert!(v.windows(2).all(|w| w[1] > w[0]), "{solver}: increasing");
        assert!(
            v.len() <= 1002,
            "{solver}: throttled, got {} calls",
            v.len()
        );
    }
}

#[test]
fn invalid_inputs_are_rejected_before_any_step() {
    let p = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    let x0 = p.initial_state();
    let mut sink = Trajectory::new();
    let mut go = |solver, x0: &[f64], opts: &SolverOptions| {
        simulate(&p, solver, x0, 0.0, opts, &mut sink).unwrap_err()
    };
    let e = go(SolverKind::Rk4, &x0, &SolverOptions::new(0.0, 1.0));
    assert!(matches!(e, SimulationError::InvalidOptions(_)), "{e}");
    let e = go(SolverKind::Rk4, &x0, &SolverOptions::new(0.1, -1.0));
    assert!(matches!(e, SimulationError::InvalidOptions(_)), "{e}");
    let e = go(SolverKind::Rk4, &[1.0], &SolverOptions::new(0.1, 1.0));
    assert!(
        matches!(
            e,
            SimulationError::StateLength {
                expected: 2,
                got: 1
            }
        ),
        "{e}"
    );
    let e = go(
        SolverKind::Rk4,
        &[f64::NAN, 0.0],
        &SolverOptions::new(0.1, 1.0),
    );
    assert!(
        matches!(e, SimulationError::NonFiniteInitialState { .. }),
        "{e}"
    );
    assert!(e.to_string().contains("q = NaN"), "{e}");
    let e = go(
        SolverKind::Dopri5,
        &x0,
        &SolverOptions::new(0.1, 1.0).with_tolerances(0.0, 0.0),
    );
    assert!(matches!(e, SimulationError::InvalidOptions(_)), "{e}");
    let mut o = SolverOptions::new(0.1, 1.0);
    o.max_newton_iter = 0;
    let e = go(SolverKind::BackwardEuler, &x0, &o);
    assert!(matches!(e, SimulationError::InvalidOptions(_)), "{e}");
    assert!(sink.is_empty(), "nothing sampled for rejected runs");
}

#[test]
fn a_failing_sink_stops_the_run_with_the_time() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let mut n = 0;
    let mut sink = FnSink(|_t: f64, _x: &[f64]| {
        n += 1;
        if n == 5 {
            Err(SinkError::Other("disk full".into()))
        } else {
            Ok(())
        }
    });
    let err = simulate(
        &p,
        SolverKind::Euler,
        &[1.0],
        0.0,
        &SolverOptions::new(0.1, 1.0),
        &mut sink,
    )
    .unwrap_err();
    match err {
        SimulationError::Sink { t, .. } => assert!((t - 0.4).abs() < 1e-12),
        other => panic!("{other}"),
    }
}

#[test]
fn tee_and_last_sample_see_the_same_samples() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let (mut traj, mut last) = (Trajectory::new(), LastSample::default());
    let s = simulate(
        &p,
        SolverKind::Rk4,
        &[1.0],
        0.0,
        &SolverOptions::new(0.1, 1.0),
        &mut Tee(&mut traj, &mut last),
    )
    .unwrap();
    assert_eq!(traj.len(), 11);
    assert_eq!(last.count, 11);
    assert_eq!((last.t, last.x.as_slice()), traj.last().unwrap());
    assert_eq!(last.x, s.x_final);
}

#[test]
fn solver_names_parse_in_both_spellings() {
    assert_eq!(
        SolverKind::from_name("semi-implicit-euler").unwrap(),
        SolverKind::SemiImplicitEuler
    );
    assert_eq!(
        SolverKind::from_name("semi_implicit_euler").unwrap(),
        SolverKind::SemiImplicitEuler
    );
    assert_eq!(
        SolverKind::from_name("Backward-Euler").unwrap(),
        SolverKind::BackwardEuler
    );
    assert_eq!("dopri5".parse::<SolverKind>().unwrap(), SolverKind::Dopri5);
    for k in SolverKind::ALL {
        assert_eq!(SolverKind::from_name(k.name()).unwrap(), k);
        assert_eq!(
            SolverKind::from_name(&k.name().replace('_', "-")).unwrap(),
            k
        );
    }
    let err = SolverKind::from_name("runge-kutta").unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("runge-kutta"), "{msg}");
    for k in SolverKind::ALL {
        assert!(msg.contains(k.name()), "`{msg}` lists {k}");
    }
    assert!(SolverKind::from_name("").is_err());
    // A model's declared settings become a solver and options.
    let settings = biomotion_runtime::SimSettings {
        solver: "semi_implicit_euler",
        step: 0.002,
        t_end: 2.0,
    };
    let (kind, opts) = SolverOptions::from_settings(&settings).unwrap();
    assert_eq!(
        (kind, opts.step, opts.t_end),
        (SolverKind::SemiImplicitEuler, 0.002, 2.0)
    );
    let bad = biomotion_runtime::SimSettings {
        solver: "leapfrog",
        ..settings
    };
    assert!(SolverOptions::from_settings(&bad).is_err());
}
