//! Fixed-step runs end exactly at t_end: full steps labelled t0 + k h, then one
//! shortened step when h does not divide the span (a single step of the whole
//! span when h exceeds it).  States are checked against the exact solution of
//! each method on x' = -k x with the known step sizes: one step of size z = k h
//! multiplies x by the method's amplification factor.

use biomotion_runtime::test_problems::ExponentialDecay;
use biomotion_runtime::{simulate, SolverKind, SolverOptions, StopReason, Trajectory};

const FIXED: [SolverKind; 4] = [
    SolverKind::Euler,
    SolverKind::SemiImplicitEuler,
    SolverKind::Rk4,
    SolverKind::BackwardEuler,
];

/// Exact one-step factor of `solver` on x' = -k x with `z = k h`.  (Semi-implicit
/// Euler is forward Euler on a system without coordinates.)
fn factor(solver: SolverKind, z: f64) -> f64 {
    match solver {
        SolverKind::Euler | SolverKind::SemiImplicitEuler => 1.0 - z,
        SolverKind::Rk4 => 1.0 - z + z * z / 2.0 - z.powi(3) / 6.0 + z.powi(4) / 24.0,
        SolverKind::BackwardEuler => 1.0 / (1.0 + z),
        SolverKind::Dopri5 | SolverKind::Radau5 | SolverKind::Bdf => {
            unreachable!("fixed-step solvers only")
        }
    }
}

fn run(
    p: &ExponentialDecay,
    solver: SolverKind,
    t0: f64,
    opts: &SolverOptions,
) -> (Trajectory, biomotion_runtime::RunSummary) {
    let mut traj = Trajectory::new();
    let s = simulate(p, solver, &p.initial_state(), t0, opts, &mut traj)
        .unwrap_or_else(|e| panic!("{solver}: {e}"));
    (traj, s)
}

fn assert_close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= 1e-12 * want.abs().max(1e-300),
        "{what}: got {got:e}, exact {want:e}"
    );
}

#[test]
fn a_step_longer_than_the_span_is_one_step_of_the_span() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    // (h, t_end): h = 5 over 2 took no step, h = 200 over 120 ended at t = 200.
    for (h, t_end) in [(5.0, 2.0), (200.0, 120.0)] {
        for solver in FIXED {
            let (traj, s) = run(&p, solver, 0.0, &SolverOptions::new(h, t_end));
            let what = format!("{solver}, h = {h}, t_end = {t_end}");
            assert_eq!(traj.times, vec![0.0, t_end], "{what}");
            assert_eq!(
                (s.steps, s.t_final, s.stop.clone()),
                (1, t_end, StopReason::EndTime)
            );
            assert_eq!(s.shortened_last_step, Some(t_end), "{what}");
            assert_eq!((s.last_step, s.min_step, s.max_step), (t_end, t_end, t_end));
            assert_close(s.x_final[0], factor(solver, p.k * t_end), &what);
            assert_eq!(traj.states[1], s.x_final);
        }
    }
}

#[test]
fn a_step_that_does_not_divide_the_span_ends_with_a_shortened_step() {
    let p = ExponentialDecay { k: 1.3, x0: 0.7 };
    // (t0, t_end, h): 3 full steps of 0.3 and a last one of 0.1.
    for (t0, t_end, h) in [
        (0.0f64, 1.0f64, 0.3f64),
        (0.25, 1.25, 0.3),
        (-2.0, -0.5, 0.4),
    ] {
        let n_full = ((t_end - t0) / h).floor() as usize;
        let h_last = t_end - (t0 + n_full as f64 * h);
        assert!(h_last > 0.01 && h_last < h);
        for solver in FIXED {
            let what = format!("{solver}, t0 = {t0}, t_end = {t_end}, h = {h}");
            let (traj, s) = run(&p, solver, t0, &SolverOptions::new(h, t_end));
            let mut times: Vec<f64> = (0..=n_full).map(|k| t0 + k as f64 * h).collect();
            times.push(t_end);
            assert_eq!(traj.times, times, "{what}");
            assert_eq!((s.steps, s.t_final), (n_full + 1, t_end), "{what}");
            assert_eq!(s.shortened_last_step, Some(h_last), "{what}");
            assert_eq!((s.last_step, s.min_step, s.max_step), (h_last, h_last, h));
            // Every sample against the method's exact discrete solution.
            let mut x = p.x0;
            for (k, state) in traj.states.iter().enumerate() {
                assert_close(state[0], x, &format!("{what}, sample {k}"));
                let hk = if k < n_full { h } else { h_last };
                x *= factor(solver, p.k * hk);
            }
            let exact =
                p.x0 * factor(solver, p.k * h).powi(n_full as i32) * factor(solver, p.k * h_last);
            assert_close(s.x_final[0], exact, &what);
        }
    }
}

#[test]
fn thinned_output_still_ends_with_the_shortened_step() {
    // 10 steps of 0.1 and one of 0.05; every second step is sampled, and the final
    // state (step 11, not a multiple of 2) is sampled too.
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    let (h, t_end) = (0.1, 1.05);
    let opts = SolverOptions::new(h, t_end).with_output_interval(0.2);
    let (traj, s) = run(&p, SolverKind::Euler, 0.0, &opts);
    let mut times: Vec<f64> = (0..=5).map(|j| (2 * j) as f64 * h).collect();
    times.push(t_end);
    assert_eq!(traj.times, times);
    assert_eq!((s.steps, s.samples), (11, 7));
    let h_last = t_end - 10.0 * h;
    assert_eq!(s.shortened_last_step, Some(h_last));
    assert_close(s.x_final[0], 0.9f64.powi(10) * (1.0 - h_last), "Euler");
    assert_eq!(traj.last().unwrap(), (t_end, s.x_final.as_slice()));
}

#[test]
fn labels_stay_t0_plus_k_h_and_no_sliver_step_appears_when_h_divides_the_span() {
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    // The chapter's grids; several quotients are not integers in floating point
    // (0.3 / 0.1 = 2.9999999999999996, 0.7 / 0.1 = 6.999999999999999).
    let divisible: [(f64, f64, f64); 9] = [
        (0.0, 2.0, 0.002),
        (0.0, 0.3, 0.1),
        (0.1, 0.4, 0.1),
        (0.0, 0.7, 0.1),
        (0.0, 2.3, 0.1),
        (0.5, 1.5, 0.001),
        (0.0, 10.0, 0.01),
        (0.0, 1.0, 1e-5),
        // A remainder of 1e-11 h is round-off, not a step.
        (0.0, 1.0 + 1e-12, 0.1),
    ];
    for (t0, t_end, h) in divisible {
        let n = ((t_end - t0) / h).round() as usize;
        let what = format!("t0 = {t0}, t_end = {t_end}, h = {h}");
        let (traj, s) = run(&p, SolverKind::Euler, t0, &SolverOptions::new(h, t_end));
        assert_eq!(s.steps, n, "{what}");
        assert_eq!(s.shortened_last_step, None, "{what}");
        assert_eq!((s.last_step, s.min_step, s.max_step), (h, h, h), "{what}");
        assert_eq!(traj.len(), n + 1, "{what}");
        for (k, t) in traj.times.iter().enumerate() {
            assert_eq!(*t, t0 + k as f64 * h, "{what}, sample {k}");
        }
        assert!((s.t_final - t_end).abs() <= 1e-9 * h, "{what}");
        // Round-off of n steps (and of 1 - h itself, raised to the n-th power).
        let exact = (1.0 - h).powi(n as i32);
        let err = (s.x_final[0] / exact - 1.0).abs();
        assert!(
            err <= 1e-15 * n as f64,
            "{what}: {} vs exact {exact}",
            s.x_final[0]
        );
    }
    // One millisecond more: the same 1000 labels, then a last step to 2.001.
    let (traj, s) = run(
        &p,
        SolverKind::Euler,
        0.0,
        &SolverOptions::new(0.002, 2.001),
    );
    assert_eq!(s.steps, 1001);
    for (k, t) in traj.times[..=1000].iter().enumerate() {
        assert_eq!(*t, k as f64 * 0.002, "sample {k}");
    }
    assert_eq!((traj.times[1001], s.t_final), (2.001, 2.001));
    let h_last = 2.001 - 1000.0 * 0.002;
    assert_eq!(s.shortened_last_step, Some(h_last));
    assert_close(s.x_final[0], 0.998f64.powi(1000) * (1.0 - h_last), "Euler");
}
