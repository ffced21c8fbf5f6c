//! Fixed-step solvers against exact solutions: one-step amplification factors,
//! observed convergence orders, energy behaviour, stiff stability.

mod common;

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{simulate, SolverKind, SolverOptions, StepFailure, Trajectory};
use common::{max_error, observed_order, observed_order_per_state, run};

// ---- forward Euler ----

#[test]
fn euler_one_step_multiplies_by_one_minus_kh() {
    let p = ExponentialDecay { k: 3.0, x0: 2.0 };
    let (traj, summary) = run(
        &p,
        SolverKind::Euler,
        &p.initial_state(),
        &SolverOptions::new(0.1, 0.1),
    );
    assert_eq!(summary.steps, 1);
    assert!((traj.states[1][0] - 2.0 * (1.0 - 0.3)).abs() < 1e-15);
}

#[test]
fn euler_is_first_order() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let (ea, _, order) =
        observed_order(&p, SolverKind::Euler, &p.initial_state(), 0.01, 2.0, |t| {
            p.exact(t)
        });
    assert!((order - 1.0).abs() < 0.05, "order {order}");
    // Leading error term of Euler on decay: h t e^{-t} / 2, largest at t = 1.
    let predicted = 0.01 * (-1.0f64).exp() / 2.0;
    assert!(
        (ea / predicted - 1.0).abs() < 0.05,
        "error {ea} vs predicted {predicted}"
    );
}

#[test]
fn euler_energy_grows_by_one_plus_w2h2_every_step() {
    let p = HarmonicOscillator {
        omega: 2.0,
        q0: 1.0,
        u0: 0.5,
    };
    let h = 0.01;
    let (traj, summary) = run(
        &p,
        SolverKind::Euler,
        &p.initial_state(),
        &SolverOptions::new(h, 10.0),
    );
    let e0 = p.energy(&traj.states[0]);
    let growth = (1.0 + (p.omega * h).powi(2)).powi(summary.steps as i32);
    let e_end = p.energy(traj.last().unwrap().1);
    assert!(
        (e_end / e0 / growth - 1.0).abs() < 1e-9,
        "ratio {} vs {growth}",
        e_end / e0
    );
    assert!(growth > 1.4, "forward Euler must visibly gain energy here");
}

// ---- semi-implicit Euler ----

#[test]
fn semi_implicit_euler_matches_the_listing_loop_exactly() {
    // The chapter's update written out by hand: accelerations and the first-order
    // derivative from the old state, speed first, position with the new speed.
    let p = ActivatedOscillator {
        tau: 0.05,
        q0: 0.3,
        u0: -0.2,
        a0: 0.1,
    };
    let h = 0.002;
    let (traj, _) = run(
        &p,
        SolverKind::SemiImplicitEuler,
        &p.initial_state(),
        &SolverOptions::new(h, 1.0),
    );
    let (mut q, mut u, mut a) = (p.q0, p.u0, p.a0);
    for (k, x) in traj.states.iter().enumerate() {
        assert_eq!(x, &vec![q, u, a], "step {k}");
        let acc = -q + a;
        let adot = (1.0 - a) / p.tau;
        u += h * acc;
        q += h * u;
        a += h * adot;
    }
    assert_eq!(traj.len(), 501);
}

#[test]
fn semi_implicit_euler_is_first_order_in_every_state() {
    // Per state, so the first-order activation cannot mask the coordinates.
    let p = ActivatedOscillator {
        tau: 0.5,
        q0: 0.3,
        u0: -0.2,
        a0: 0.0,
    };
    let orders = observed_order_per_state(
        &p,
        SolverKind::SemiImplicitEuler,
        &p.initial_state(),
        0.004,
        3.0,
        |t| p.exact(t),
    );
    for (i, o) in orders.iter().enumerate() {
        assert!((o - 1.0).abs() < 0.05, "state {i}: order {o}");
    }
}

#[test]
fn semi_implicit_euler_keeps_energy_bounded_where_forward_euler_does_not() {
    let p = HarmonicOscillator {
        omega: 2.0,
        q0: 1.0,
        u0: 0.0,
    };
    let h = 0.01;
    let opts = SolverOptions::new(h, 100.0); // 10 000 steps, ~318 periods
    let (traj, _) = run(&p, SolverKind::SemiImplicitEuler, &p.initial_state(), &opts);
    let e0 = p.energy(&traj.states[0]);
    let worst = traj
        .states
        .iter()
        .map(|x| (p.energy(x) / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    // Symplectic Euler conserves a modified energy; the true energy oscillates
    // with relative amplitude about w h, and does not drift.
    assert!(worst <= p.omega * h, "energy error {worst}");
    let (fe, _) = run(&p, SolverKind::Euler, &p.initial_state(), &opts);
    let fe_growth = p.energy(fe.last().unwrap().1) / e0;
    assert!(fe_growth > 50.0, "forward Euler growth {fe_growth}");
}

// ---- RK4 ----

#[test]
fn rk4_one_step_is_the_fourth_order_taylor_polynomial() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let z: f64 = 0.5;
    let (traj, _) = run(
        &p,
        SolverKind::Rk4,
        &p.initial_state(),
        &SolverOptions::new(z, z),
    );
    let taylor = 1.0 - z + z * z / 2.0 - z.powi(3) / 6.0 + z.powi(4) / 24.0;
    assert!((traj.states[1][0] - taylor).abs() < 1e-15);
}

#[test]
fn rk4_is_fourth_order() {
    let p = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.5,
    };
    let (_, _, order) = observed_order(&p, SolverKind::Rk4, &p.initial_state(), 0.1, 10.0, |t| {
        p.exact(t)
    });
    assert!((order - 4.0).abs() < 0.1, "order {order}");
}

#[test]
fn rk4_is_fourth_order_in_every_state_of_a_mixed_system() {
    let p = ActivatedOscillator {
        tau: 0.5,
        q0: 0.3,
        u0: -0.2,
        a0: 0.0,
    };
    let orders =
        observed_order_per_state(&p, SolverKind::Rk4, &p.initial_state(), 0.05, 3.0, |t| {
            p.exact(t)
        });
    for (i, o) in orders.iter().enumerate() {
        assert!((o - 4.0).abs() < 0.15, "state {i}: order {o}");
    }
}

#[test]
fn rk4_is_fourth_order_on_a_time_dependent_system() {
    // Wrong stage times would drop the order on a non-autonomous problem.
    let p = StiffRelaxation {
        lambda: 1.0,
        x0: 0.2,
    };
    let (_, _, order) = observed_order(&p, SolverKind::Rk4, &p.initial_state(), 0.1, 5.0, |t| {
        p.exact(t)
    });
    assert!((order - 4.0).abs() < 0.15, "order {order}");
}

// ---- backward Euler ----

#[test]
fn backward_euler_one_step_divides_by_one_plus_kh() {
    let p = ExponentialDecay { k: 3.0, x0: 2.0 };
    let (traj, s) = run(
        &p,
        SolverKind::BackwardEuler,
        &p.initial_state(),
        &SolverOptions::new(0.1, 0.1),
    );
    assert!((traj.states[1][0] - 2.0 / 1.3).abs() < 1e-14);
    // Linear problem: Newton lands on the solution in one iteration, the second confirms.
    assert_eq!(s.newton_iterations, 2);
}

#[test]
fn backward_euler_is_first_order() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let (_, _, o1) = observed_order(
        &p,
        SolverKind::BackwardEuler,
        &p.initial_state(),
        0.01,
        2.0,
        |t| p.exact(t),
    );
    assert!((o1 - 1.0).abs() < 0.05, "order {o1}");
    let q = ActivatedOscillator {
        tau: 0.5,
        q0: 0.3,
        u0: -0.2,
        a0: 0.0,
    };
    let orders = observed_order_per_state(
        &q,
        SolverKind::BackwardEuler,
        &q.initial_state(),
        0.004,
        3.0,
        |t| q.exact(t),
    );
    for (i, o) in orders.iter().enumerate() {
        assert!((o - 1.0).abs() < 0.05, "state {i}: order {o}");
    }
}

#[test]
fn backward_euler_is_stable_far_above_the_explicit_limit() {
    // lambda h = 50: 25 times the forward-Euler stability limit h < 2 / lambda.
    let p = StiffRelaxation {
        lambda: 1000.0,
        x0: 0.0,
    };
    let opts = SolverOptions::new(0.05, 10.0);
    let (traj, summary) = run(&p, SolverKind::BackwardEuler, &p.initial_state(), &opts);
    assert_eq!(summary.steps, 200);
    // After the initial transient the solution tracks cos t closely.
    let late = Trajectory {
        times: traj.times[4..].to_vec(),
        states: traj.states[4..].to_vec(),
    };
    let err = max_error(&late, |t| p.exact(t));
    eprintln!("backward Euler, lambda h = 50: max error after t = 0.2: {err:e}");
    assert!(err < 1e-4, "error {err}");
    // Forward Euler at the same step multiplies the error by -49 per step.
    let err = simulate(
        &p,
        SolverKind::Euler,
        &p.initial_state(),
        0.0,
        &opts,
        &mut Trajectory::new(),
    )
    .expect_err("forward Euler must blow up");
    assert!(
        matches!(err.step_failure(), Some(StepFailure::NonFinite { .. })),
        "{err}"
    );
}

#[test]
fn backward_euler_falls_back_to_finite_differences() {
    let vdp = VanDerPol { mu: 5.0 };
    let opts = SolverOptions::new(0.01, 5.0);
    let x0 = [2.0, 0.0];
    let (a, sa) = run(&vdp, SolverKind::BackwardEuler, &x0, &opts);
    let (b, sb) = run(&NoJacobian(vdp), SolverKind::BackwardEuler, &x0, &opts);
    assert!(sa.jacobian_evaluations > 0 && sa.fd_jacobians == 0);
    assert!(sb.jacobian_evaluations == 0 && sb.fd_jacobians > 0);
    let diff = a
        .states
        .iter()
        .zip(&b.states)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(diff < 1e-8, "analytic vs FD Jacobian runs differ by {diff}");
}

#[test]
fn backward_euler_reports_newton_failure() {
    // x' = x^2 from 1 with h = 0.6: x1 = 1 + 0.6 x1^2 has no real root.
    let p = BlowUp { x0: 1.0 };
    let mut opts = SolverOptions::new(0.6, 1.2);
    opts.max_newton_iter = 30;
    let mut traj = Trajectory::new();
    let err = simulate(
        &p,
        SolverKind::BackwardEuler,
        &p.initial_state(),
        0.0,
        &opts,
        &mut traj,
    )
    .expect_err("no solution to converge to");
    let step = err.step_error().expect("a step error");
    assert_eq!((step.step, step.t, step.h), (1, 0.0, 0.6));
    assert!(
        matches!(
            step.cause,
            StepFailure::NewtonNoConvergence { iterations: 30, .. }
        ),
        "{err}"
    );
    assert_eq!(traj.len(), 1, "the initial sample is kept");
}
