//! Derivative-free optimization of simulation outcomes, over argmin 0.11.
//!
//! The chapter optimizes the javelin release with Matlab's `fmins` (a Nelder–Mead
//! simplex) from `[0.5, 0, 0.1]` and names simulated annealing as the method for
//! global optima. Both are here, minimizing `objective(&x)`:
//!
//! - [`nelder_mead`]: the simplex search, with Matlab's initial simplex
//!   ([`InitialSimplex::Matlab`]) or explicit steps. Unbounded: put bounds into
//!   the objective (return `+inf` outside) or transform the parameters.
//! - [`simulated_annealing`]: a seeded, reproducible annealing with a
//!   per-coordinate random move, optional box bounds, cooling and reannealing.
//!
//! # Infeasible points
//!
//! An objective value of `+inf` or NaN means "infeasible point" (for instance a
//! simulation that failed). NaN is mapped to `+inf` before the optimizer sees it:
//! NaN compares false with everything, which would make argmin's Nelder–Mead
//! reach its "unreachable" branch (an error) and would leave its sort order
//! arbitrary. `+inf` is simply worse than every feasible value: the simplex
//! contracts away from it and annealing never accepts it. `-inf` is passed on
//! unchanged; argmin treats it as reaching the target cost and stops.
//!
//! # Counting
//!
//! [`OptimResult::evaluations`] counts every call of the objective, including
//! the initial simplex or the start point; [`OptimResult::iterations`] counts
//! argmin iterations (one reflection step, or one annealing move).

mod annealing;
mod nelder_mead;

pub use annealing::{simulated_annealing, AnnealingOptions, Cooling};
pub use nelder_mead::{initial_simplex, nelder_mead, InitialSimplex, NelderMeadOptions};

use std::sync::atomic::{AtomicU64, Ordering};
use thiserror::Error;

/// The objective both optimizers take: a point to a value, `+inf`/NaN if infeasible.
pub(crate) type Objective<'a> = &'a (dyn Fn(&[f64]) -> f64 + Sync);

/// The best point found and how the search ended.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimResult {
    /// Best point evaluated.
    pub x: Vec<f64>,
    /// Objective at `x` (NaN already mapped to `+inf`).
    pub f: f64,
    /// Iterations argmin ran.
    pub iterations: u64,
    /// Calls of the objective.
    pub evaluations: u64,
    /// argmin's termination reason, e.g. "Solver converged" or
    /// "Maximum number of iterations reached".
    pub termination: String,
}

#[derive(Debug, Error, Clone, PartialEq)]
pub enum OptimizeError {
    #[error("the start point is empty")]
    EmptyStart,
    #[error("start point entry {index} is not finite: {value}")]
    NonFiniteStart { index: usize, value: f64 },
    #[error("{what} has {got} entries, the start point has {expected}")]
    LengthMismatch {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("step {index} must be finite and {requirement}, got {value}")]
    InvalidStep {
        index: usize,
        value: f64,
        requirement: &'static str,
    },
    #[error("bounds {index} are inverted or not numbers: ({lower}, {upper})")]
    InvertedBounds {
        index: usize,
        lower: f64,
        upper: f64,
    },
    #[error("start point entry {index} = {value} lies outside its bounds ({lower}, {upper})")]
    StartOutsideBounds {
        index: usize,
        value: f64,
        lower: f64,
        upper: f64,
    },
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// argmin rejected a setting or failed while running (message kept as text:
    /// argmin's error type is `anyhow::Error`, neither `Clone` nor `PartialEq`).
    #[error("argmin: {0}")]
    Argmin(String),
}

impl From<argmin::core::Error> for OptimizeError {
    fn from(e: argmin::core::Error) -> Self {
        OptimizeError::Argmin(format!("{e:#}"))
    }
}

/// NaN poisons comparisons; an infeasible point is just infinitely bad.
pub(crate) fn sanitize(value: f64) -> f64 {
    if value.is_nan() {
        f64::INFINITY
    } else {
        value
    }
}

pub(crate) fn check_start(x0: &[f64]) -> Result<(), OptimizeError> {
    if x0.is_empty() {
        return Err(OptimizeError::EmptyStart);
    }
    match x0.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(OptimizeError::NonFiniteStart {
            index,
            value: x0[index],
        }),
        None => Ok(()),
    }
}

/// The objective with an evaluation counter and the NaN mapping, shared by both
/// argmin problems. Atomic rather than `Cell` so the problem stays `Sync` even
/// if something in the build enables argmin's `rayon` feature.
pub(crate) struct Counted<'a> {
    objective: Objective<'a>,
    evaluations: AtomicU64,
}

impl<'a> Counted<'a> {
    pub(crate) fn new(objective: Objective<'a>) -> Self {
        Counted {
            objective,
            evaluations: AtomicU64::new(0),
        }
    }

    pub(crate) fn eval(&self, x: &[f64]) -> f64 {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        sanitize((self.objective)(x))
    }

    pub(crate) fn evaluations(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }
}

/// Reads the result out of argmin's final state.
pub(crate) fn result_from_state(
    state: &argmin::core::IterState<Vec<f64>, (), (), (), (), f64>,
    evaluations: u64,
    x0: &[f64],
) -> OptimResult {
    use argmin::core::State;
    let x = state
        .get_best_param()
        .cloned()
        .unwrap_or_else(|| x0.to_vec());
    OptimResult {
        x,
        f: state.get_best_cost(),
        iterations: state.get_iter(),
        evaluations,
        termination: state.get_termination_status().to_string(),
    }
}
