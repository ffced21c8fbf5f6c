//! Nelder–Mead simplex search (Matlab's `fmins` / `fminsearch`), over argmin's
//! `NelderMead` with its standard coefficients (reflection 1, expansion 2,
//! contraction 0.5, shrink 0.5: the same as Matlab's).

use super::{check_start, result_from_state, Counted, OptimResult, OptimizeError};
use argmin::core::{CostFunction, Executor, IterState};
use argmin::solver::neldermead::NelderMead;

/// How the first simplex is laid around the start point `x0`.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialSimplex {
    /// Matlab's `fmins`/`fminsearch`: `x0`, plus for each coordinate `i` a copy of
    /// `x0` whose entry `i` is multiplied by 1.05, or set to 0.00025 if it is zero.
    Matlab,
    /// `x0` and `x0 + step_i e_i` for each coordinate (each step finite, nonzero).
    Steps(Vec<f64>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct NelderMeadOptions {
    pub initial_simplex: InitialSimplex,
    /// Iteration cap (one iteration is one reflection step: 1 to `n + 2` evaluations).
    pub max_iterations: u64,
    /// Stop once the sample standard deviation of the objective over the simplex
    /// vertices falls below this (argmin's `sd_tolerance`). While some vertex is
    /// `+inf` the deviation is NaN, so the search cannot stop on it. Unlike
    /// Matlab (which also needs the simplex to be small, TolX) this is the only
    /// convergence test: on a piecewise-constant objective a simplex whose
    /// vertices share one value stops at once; use 0 to run `max_iterations`.
    pub f_tolerance: f64,
}

impl Default for NelderMeadOptions {
    /// Matlab's simplex, 1000 iterations (Matlab's `200 n` for `n` = 5), and a
    /// value spread of 1e-10: tight enough to place a smooth minimum to about
    /// 1e-5 in `x` when the curvature is of order one, and reached at once on
    /// a piecewise-constant objective such as the javelin's.
    fn default() -> Self {
        NelderMeadOptions {
            initial_simplex: InitialSimplex::Matlab,
            max_iterations: 1000,
            f_tolerance: 1e-10,
        }
    }
}

/// The `n + 1` vertices of the first simplex, `x0` first.
pub fn initial_simplex(x0: &[f64], kind: &InitialSimplex) -> Result<Vec<Vec<f64>>, OptimizeError> {
    check_start(x0)?;
    // Matlab's constants (fminsearch's usual_delta and zero_term_delta).
    const USUAL_DELTA: f64 = 0.05;
    const ZERO_TERM_DELTA: f64 = 0.00025;
    if let InitialSimplex::Steps(steps) = kind {
        if steps.len() != x0.len() {
            return Err(OptimizeError::LengthMismatch {
                what: "initial simplex steps",
                expected: x0.len(),
                got: steps.len(),
            });
        }
        if let Some(index) = steps.iter().position(|s| !s.is_finite() || *s == 0.0) {
            // A zero step gives a flat simplex that can never leave its hyperplane.
            return Err(OptimizeError::InvalidStep {
                index,
                value: steps[index],
                requirement: "nonzero",
            });
        }
    }
    let mut simplex = Vec::with_capacity(x0.len() + 1);
    simplex.push(x0.to_vec());
    for i in 0..x0.len() {
        let mut vertex = x0.to_vec();
        vertex[i] = match kind {
            InitialSimplex::Matlab if x0[i] != 0.0 => (1.0 + USUAL_DELTA) * x0[i],
            InitialSimplex::Matlab => ZERO_TERM_DELTA,
            InitialSimplex::Steps(steps) => x0[i] + steps[i],
        };
        simplex.push(vertex);
    }
    Ok(simplex)
}

struct Problem<'a>(Counted<'a>);

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.0.eval(x))
    }
}

/// Minimizes `objective` from `x0` with the Nelder–Mead simplex.
///
/// Values `+inf` or NaN mark infeasible points (see the [module](super) docs).
/// The result is the best vertex; `termination` tells whether the simplex
/// converged (`f_tolerance`) or ran out of iterations.
pub fn nelder_mead(
    objective: &(dyn Fn(&[f64]) -> f64 + Sync),
    x0: &[f64],
    options: &NelderMeadOptions,
) -> Result<OptimResult, OptimizeError> {
    let simplex = initial_simplex(x0, &options.initial_simplex)?;
    if !(options.f_tolerance >= 0.0) {
        return Err(OptimizeError::InvalidOption(format!(
            "f_tolerance must be >= 0, got {}",
            options.f_tolerance
        )));
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(options.f_tolerance)?;
    let max_iterations = options.max_iterations;
    let result = Executor::new(Problem(Counted::new(objective)), solver)
        .configure(|state: IterState<Vec<f64>, (), (), (), (), f64>| {
            state.max_iters(max_iterations)
        })
        .run()?;
    let evaluations = result
        .problem()
        .problem
        .as_ref()
        .map_or(0, |p| p.0.evaluations());
    Ok(result_from_state(result.state(), evaluations, x0))
}
