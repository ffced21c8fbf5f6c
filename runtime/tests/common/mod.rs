//! Helpers shared by the integration tests.
#![allow(dead_code)]

use biomotion_runtime::{simulate, OdeSystem, RunSummary, SolverKind, SolverOptions, Trajectory};

/// Run and keep every sample.
pub fn run(
    sys: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    opts: &SolverOptions,
) -> (Trajectory, RunSummary) {
    let mut traj = Trajectory::new();
    let summary = simulate(sys, solver, x0, 0.0, opts, &mut traj).expect("run succeeds");
    (traj, summary)
}

/// Largest |x(t) - exact(t)| over all samples and states.
pub fn max_error(traj: &Trajectory, exact: impl Fn(f64) -> Vec<f64>) -> f64 {
    traj.times
        .iter()
        .zip(&traj.states)
        .flat_map(|(t, x)| {
            let e = exact(*t);
            x.iter()
                .zip(e)
                .map(|(a, b)| (a - b).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// Error against the exact solution at steps h and h/2, and the observed order
/// log2(e(h) / e(h/2)).
pub fn observed_order(
    sys: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    h: f64,
    t_end: f64,
    exact: impl Fn(f64) -> Vec<f64> + Copy,
) -> (f64, f64, f64) {
    let (a, _) = run(sys, solver, x0, &SolverOptions::new(h, t_end));
    let (b, _) = run(sys, solver, x0, &SolverOptions::new(h / 2.0, t_end));
    let (ea, eb) = (max_error(&a, exact), max_error(&b, exact));
    let p = (ea / eb).log2();
    eprintln!(
        "{solver}: e({h}) = {ea:e}, e({}) = {eb:e}, observed order {p:.3}",
        h / 2.0
    );
    (ea, eb, p)
}

/// Largest |x_i(t) - exact_i(t)| over all samples, per state.
pub fn max_error_per_state(traj: &Trajectory, exact: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    let mut worst = vec![0.0f64; traj.states[0].len()];
    for (t, x) in traj.times.iter().zip(&traj.states) {
        for (i, e) in exact(*t).into_iter().enumerate() {
            worst[i] = worst[i].max((x[i] - e).abs());
        }
    }
    worst
}

/// Observed order per state from runs at h and h/2 against the exact solution.
pub fn observed_order_per_state(
    sys: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    h: f64,
    t_end: f64,
    exact: impl Fn(f64) -> Vec<f64> + Copy,
) -> Vec<f64> {
    let (a, _) = run(sys, solver, x0, &SolverOptions::new(h, t_end));
    let (b, _) = run(sys, solver, x0, &SolverOptions::new(h / 2.0, t_end));
    let (ea, eb) = (
        max_error_per_state(&a, exact),
        max_error_per_state(&b, exact),
    );
    let p: Vec<f64> = ea.iter().zip(&eb).map(|(a, b)| (a / b).log2()).collect();
    eprintln!(
        "{solver}: per-state e({h}) = {ea:?}, e({}) = {eb:?}, orders {p:?}",
        h / 2.0
    );
    p
}
