//! The chapter's accuracy check: rerun with half the step and compare.
//!
//! If halving `h` hardly changes the result, `h` is small enough.  For a method of
//! order `p` the global error is `e(h) ~ C h^p`, so the difference of the two runs
//! `d = x_h - x_{h/2} ~ C h^p (1 - 2^-p)` estimates the error of the finer run as
//! `d / (2^p - 1)` (Richardson).  With a third run at `h/4`, the ratio of
//! successive differences gives the observed order `log2(d(h) / d(h/2))`.
//!
//! Only fixed-step solvers: halving an adaptive solver's initial step changes
//! nothing meaningful (tighten its tolerances instead).

use crate::error::SimulationError;
use crate::integrate::{simulate, Trajectory};
use crate::solver::{SolverKind, SolverOptions};
use crate::system::OdeSystem;
use thiserror::Error;

/// Why a step-halving study could not be done.
#[derive(Debug, Error)]
pub enum StepHalvingError {
    #[error("step halving needs a fixed-step solver, `{0}` is adaptive")]
    AdaptiveSolver(SolverKind),
    #[error("run with h = {h} failed: {source}")]
    Simulation {
        h: f64,
        #[source]
        source: SimulationError,
    },
    #[error("runs with h = {h} and h/2 have no sample times in common")]
    NoCommonSamples { h: f64 },
    #[error(
        "no step down to h = {last_h} met the tolerance {tol} after {halvings} halvings \
         (last relative difference {last_rel_diff:e})"
    )]
    NotConverged {
        halvings: usize,
        last_h: f64,
        last_rel_diff: f64,
        tol: f64,
    },
}

/// Comparison of a run with step `h` against one with `h / 2`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepHalvingReport {
    pub solver: SolverKind,
    /// The coarser step.
    pub h: f64,
    pub state_names: Vec<String>,
    /// Per state: largest `|x_h(t) - x_{h/2}(t)|` over the common sample times.
    pub max_abs_diff: Vec<f64>,
    /// Per state: `max_abs_diff` relative to the largest `|x_{h/2}|` of that state
    /// over the run (0 for a state that stays exactly zero).  Relative to the
    /// state's range rather than pointwise, so states passing through zero do not
    /// produce meaningless huge ratios.
    pub max_rel_diff: Vec<f64>,
    /// Per state: Richardson estimate `max_abs_diff / (2^p - 1)` of the error of
    /// the `h/2` run, with `p` the solver's nominal order.
    pub error_estimate: Vec<f64>,
    /// Number of sample times compared.
    pub common_samples: usize,
    /// Last common sample time.
    pub t_last: f64,
}

impl StepHalvingReport {
    /// Largest absolute difference over all states.
    pub fn max_abs(&self) -> f64 {
        self.max_abs_diff.iter().copied().fold(0.0, f64::max)
    }
    /// Largest relative difference over all states.
    pub fn max_rel(&self) -> f64 {
        self.max_rel_diff.iter().copied().fold(0.0, f64::max)
    }
}

/// Observed order of convergence from runs at `h`, `h/2` and `h/4`.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderEstimate {
    pub solver: SolverKind,
    pub h: f64,
    /// Per state: `log2(d(h) / d(h/2))`; NaN when both differences are zero.
    pub per_state: Vec<f64>,
    /// From the largest difference over all states.
    pub overall: f64,
    /// The two comparisons.
    pub coarse: StepHalvingReport,
    pub fine: StepHalvingReport,
}

/// A step that passed the step-halving test.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergedStep {
    /// The largest tried step `h` whose run agrees with the `h/2` run within the
    /// tolerance (the chapter's criterion; the `h/2` run is about `2^p` times more
    /// accurate).
    pub step: f64,
    /// How many times the starting step was halved.
    pub halvings: usize,
    pub report: StepHalvingReport,
}

fn run(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
    h: f64,
) -> Result<Trajectory, StepHalvingError> {
    let mut o = opts.clone();
    o.step = h;
    o.progress = None;
    let mut traj = Trajectory::new();
    simulate(system, solver, x0, t0, &o, &mut traj)
        .map_err(|source| StepHalvingError::Simulation { h, source })?;
    Ok(traj)
}

/// Compare two trajectories at the times they share (matched within a
/// millionth of the coarse step).
fn compare(
    solver: SolverKind,
    h: f64,
    names: Vec<String>,
    coarse: &Trajectory,
    fine: &Trajectory,
) -> Result<StepHalvingReport, StepHalvingError> {
    let dim = names.len();
    let mut max_abs = vec![0.0; dim];
    let mut max_mag = vec![0.0f64; dim];
    let (mut i, mut j, mut common, mut t_last) = (0, 0, 0, f64::NAN);
    let tol = 1e-6 * h;
    while i < coarse.len() && j < fine.len() {
        let (tc, tf) = (coarse.times[i], fine.times[j]);
        if (tc - tf).abs() <= tol {
            for k in 0..dim {
                let d = (coarse.states[i][k] - fine.states[j][k]).abs();
                max_abs[k] = f64::max(max_abs[k], d);
                max_mag[k] = max_mag[k].max(fine.states[j][k].abs());
            }
            common += 1;
            t_last = tc;
            i += 1;
            j += 1;
        } else if tc < tf {
            i += 1;
        } else {
            j += 1;
        }
    }
    // The initial sample is shared trivially; a real comparison needs another one.
    if common < 2 {
        return Err(StepHalvingError::NoCommonSamples { h });
    }
    let max_rel = max_abs
        .iter()
        .zip(&max_mag)
        .map(|(d, m)| if *m > 0.0 { d / m } else { *d })
        .collect();
    let denom = 2f64.powi(solver.order() as i32) - 1.0;
    Ok(StepHalvingReport {
        solver,
        h,
        error_estimate: max_abs.iter().map(|d| d / denom).collect(),
        state_names: names,
        max_abs_diff: max_abs,
        max_rel_diff: max_rel,
        common_samples: common,
        t_last,
    })
}

fn check_fixed(solver: SolverKind) -> Result<(), StepHalvingError> {
    if solver.is_adaptive() {
        Err(StepHalvingError::AdaptiveSolver(solver))
    } else {
        Ok(())
    }
}

/// Run with `opts.step` and `opts.step / 2` and compare at common sample times.
pub fn step_halving(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
) -> Result<StepHalvingReport, StepHalvingError> {
    check_fixed(solver)?;
    let h = opts.step;
    let coarse = run(system, solver, x0, t0, opts, h)?;
    let fine = run(system, solver, x0, t0, opts, h / 2.0)?;
    compare(solver, h, system.state_names(), &coarse, &fine)
}

/// Observed order from runs at `opts.step`, `/2` and `/4`.
pub fn estimate_order(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
) -> Result<OrderEstimate, StepHalvingError> {
    check_fixed(solver)?;
    let h = opts.step;
    let r1 = run(system, solver, x0, t0, opts, h)?;
    let r2 = run(system, solver, x0, t0, opts, h / 2.0)?;
    let r4 = run(system, solver, x0, t0, opts, h / 4.0)?;
    let names = system.state_names();
    let coarse = compare(solver, h, names.clone(), &r1, &r2)?;
    let fine = compare(solver, h / 2.0, names, &r2, &r4)?;
    let order = |a: f64, b: f64| {
        if a == 0.0 && b == 0.0 {
            f64::NAN
        } else {
            (a / b).log2()
        }
    };
    let per_state = coarse
        .max_abs_diff
        .iter()
        .zip(&fine.max_abs_diff)
        .map(|(a, b)| order(*a, *b))
        .collect();
    Ok(OrderEstimate {
        solver,
        h,
        per_state,
        overall: order(coarse.max_abs(), fine.max_abs()),
        coarse,
        fine,
    })
}

/// Halve the step, starting from `opts.step`, until the runs at `h` and `h/2`
/// agree to within `rel_tol` (largest [`StepHalvingReport::max_rel`]).  At most
/// `max_halvings` halvings; not reaching the tolerance is an error.
pub fn converged_step(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
    rel_tol: f64,
    max_halvings: usize,
) -> Result<ConvergedStep, StepHalvingError> {
    check_fixed(solver)?;
    let mut h = opts.step;
    // Each level's fine run is the next level's coarse run: reuse it.
    let mut coarse = run(system, solver, x0, t0, opts, h)?;
    let names = system.state_names();
    let mut last_rel = f64::NAN;
    for halvings in 0..=max_halvings {
        let fine = run(system, solver, x0, t0, opts, h / 2.0)?;
        let report = compare(solver, h, names.clone(), &coarse, &fine)?;
        last_rel = report.max_rel();
        if last_rel <= rel_tol {
            return Ok(ConvergedStep {
                step: h,
                halvings,
                report,
            });
        }
        coarse = fine;
        h /= 2.0;
    }
    Err(StepHalvingError::NotConverged {
        halvings: max_halvings,
        last_h: h * 2.0,
        last_rel_diff: last_rel,
        tol: rel_tol,
    })
}
