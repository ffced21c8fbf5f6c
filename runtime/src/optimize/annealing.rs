//! Simulated annealing over argmin's `SimulatedAnnealing`, with the move argmin
//! leaves to the user: every coordinate is perturbed by a uniform random step in
//! `[-step_i s, step_i s]`, `s = sqrt(T / T0)` (or 1 without shrinking), then
//! clamped to its bounds.
//!
//! argmin accepts a worse point with probability `1 / (1 + exp(df / T))` (at most
//! one half), so `initial_temperature` should be about the objective differences
//! between neighbouring points that the search must still be willing to climb.

use super::{check_start, result_from_state, Counted, OptimResult, OptimizeError};
use argmin::core::{CostFunction, Executor, IterState};
use argmin::solver::simulatedannealing::{Anneal, SATempFunc, SimulatedAnnealing};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::sync::Mutex;

/// Temperature after `k` moves (argmin's `SATempFunc`; `k` restarts at reannealing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cooling {
    /// `T0 / (k + 1)`.
    Fast,
    /// `T0 / ln(k + 1)`: very slow, for long runs.
    Boltzmann,
    /// `T0 q^(k + 1)` with `0 < q < 1`.
    Exponential(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub struct AnnealingOptions {
    /// Seeds both the move and argmin's acceptance draws: the same seed gives
    /// the same result bit for bit.
    pub seed: u64,
    /// `T0 > 0`, in units of the objective.
    pub initial_temperature: f64,
    /// Moves to make (each costs one evaluation; the start costs one more).
    pub max_iterations: u64,
    /// Move scale per coordinate (finite, >= 0; 0 freezes a coordinate). Empty:
    /// a tenth of the bound width where both bounds are finite, otherwise 1.
    pub step: Vec<f64>,
    /// `(lower, upper)` per coordinate; moves are clamped into the box, and the
    /// start must lie inside it. Infinite bounds are allowed.
    pub bounds: Option<Vec<(f64, f64)>>,
    pub cooling: Cooling,
    /// Multiply the move scale by `sqrt(T / T0)`: wide exploration while hot,
    /// local refinement when cold.
    pub shrink_step: bool,
    /// Reheat to `T0` every this many moves.
    pub reanneal_fixed: Option<u64>,
    /// Reheat after this many moves in a row without an accepted point.
    pub reanneal_accepted: Option<u64>,
    /// Reheat after this many moves without a new best point.
    pub reanneal_best: Option<u64>,
    /// Stop after this many moves in a row without an accepted point.
    pub stall_accepted: Option<u64>,
    /// Stop after this many moves without a new best point.
    pub stall_best: Option<u64>,
}

impl Default for AnnealingOptions {
    /// Seed 0, `T0 = 1`, 10 000 moves, steps derived from the bounds (see
    /// [`AnnealingOptions::step`]), no bounds, exponential cooling by 0.999 a
    /// move (T falls to about 5e-5 T0 over the run) with shrinking steps,
    /// reheating after 1000 moves without a new best, and no stall stop.
    fn default() -> Self {
        AnnealingOptions {
            seed: 0,
            initial_temperature: 1.0,
            max_iterations: 10_000,
            step: Vec::new(),
            bounds: None,
            cooling: Cooling::Exponential(0.999),
            shrink_step: true,
            reanneal_fixed: None,
            reanneal_accepted: None,
            reanneal_best: Some(1000),
            stall_accepted: None,
            stall_best: None,
        }
    }
}

struct Problem<'a> {
    objective: Counted<'a>,
    step: Vec<f64>,
    bounds: Option<Vec<(f64, f64)>>,
    initial_temperature: f64,
    shrink_step: bool,
    // Anneal::anneal takes &self; a Mutex (not RefCell) keeps the problem Sync.
    rng: Mutex<Xoshiro256PlusPlus>,
}

/// Uniform in [-1, 1) from the top 53 bits, so the sequence depends on the
/// generator alone (no distribution code that could change between versions).
fn symmetric_unit(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let unit = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    2.0 * unit - 1.0
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.objective.eval(x))
    }
}

impl Anneal for Problem<'_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    type Float = f64;

    fn anneal(&self, x: &Vec<f64>, temperature: f64) -> Result<Vec<f64>, argmin::core::Error> {
        let scale = if self.shrink_step {
            (temperature / self.initial_temperature).sqrt().min(1.0)
        } else {
            1.0
        };
        let mut rng = self.rng.lock().unwrap_or_else(|e| e.into_inner());
        let mut next = x.clone();
        for (i, xi) in next.iter_mut().enumerate() {
            *xi += self.step[i] * scale * symmetric_unit(&mut rng);
            if let Some(bounds) = &self.bounds {
                *xi = xi.clamp(bounds[i].0, bounds[i].1);
            }
        }
        Ok(next)
    }
}

fn check_options(x0: &[f64], options: &AnnealingOptions) -> Result<Vec<f64>, OptimizeError> {
    check_start(x0)?;
    let n = x0.len();
    if !(options.initial_temperature > 0.0 && options.initial_temperature.is_finite()) {
        return Err(OptimizeError::InvalidOption(format!(
            "initial_temperature must be finite and > 0, got {}",
            options.initial_temperature
        )));
    }
    if let Cooling::Exponential(q) = options.cooling {
        if !(q > 0.0 && q < 1.0) {
            return Err(OptimizeError::InvalidOption(format!(
                "exponential cooling factor must lie in (0, 1), got {q}"
            )));
        }
    }
    if let Some(bounds) = &options.bounds {
        if bounds.len() != n {
            return Err(OptimizeError::LengthMismatch {
                what: "bounds",
                expected: n,
                got: bounds.len(),
            });
        }
        for (index, &(lower, upper)) in bounds.iter().enumerate() {
            // `!(<=)` also rejects NaN bounds, on which clamp would panic.
            if !(lower <= upper) {
                return Err(OptimizeError::InvertedBounds {
                    index,
                    lower,
                    upper,
                });
            }
            let value = x0[index];
            if !(lower..=upper).contains(&value) {
                return Err(OptimizeError::StartOutsideBounds {
                    index,
                    value,
                    lower,
                    upper,
                });
            }
        }
    }
    if options.step.is_empty() {
        return Ok((0..n)
            .map(|i| match &options.bounds {
                Some(b) if (b[i].1 - b[i].0).is_finite() => 0.1 * (b[i].1 - b[i].0),
                _ => 1.0,
            })
            .collect());
    }
    if options.step.len() != n {
        return Err(OptimizeError::LengthMismatch {
            what: "annealing steps",
            expected: n,
            got: options.step.len(),
        });
    }
    if let Some(index) = options
        .step
        .iter()
        .position(|s| !(s.is_finite() && *s >= 0.0))
    {
        return Err(OptimizeError::InvalidStep {
            index,
            value: options.step[index],
            requirement: ">= 0",
        });
    }
    Ok(options.step.clone())
}

/// Minimizes `objective` from `x0` by simulated annealing; returns the best
/// point evaluated. Reproducible: everything random comes from `options.seed`.
///
/// Values `+inf` or NaN mark infeasible points: they are never accepted (see the
/// [module](super) docs).
pub fn simulated_annealing(
    objective: &(dyn Fn(&[f64]) -> f64 + Sync),
    x0: &[f64],
    options: &AnnealingOptions,
) -> Result<OptimResult, OptimizeError> {
    let step = check_options(x0, options)?;
    // Two streams from one seed: argmin's acceptance draws, and the move's
    // draws 2^128 values further on, so they never overlap.
    let accept_rng = Xoshiro256PlusPlus::seed_from_u64(options.seed);
    let mut move_rng = accept_rng.clone();
    move_rng.jump();

    let limit = |o: Option<u64>| o.unwrap_or(u64::MAX);
    let solver = SimulatedAnnealing::new_with_rng(options.initial_temperature, accept_rng)?
        .with_temp_func(match options.cooling {
            Cooling::Fast => SATempFunc::TemperatureFast,
            Cooling::Boltzmann => SATempFunc::Boltzmann,
            Cooling::Exponential(q) => SATempFunc::Exponential(q),
        })
        .with_reannealing_fixed(limit(options.reanneal_fixed))
        .with_reannealing_accepted(limit(options.reanneal_accepted))
        .with_reannealing_best(limit(options.reanneal_best))
        .with_stall_accepted(limit(options.stall_accepted))
        .with_stall_best(limit(options.stall_best));

    let problem = Problem {
        objective: Counted::new(objective),
        step,
        bounds: options.bounds.clone(),
        initial_temperature: options.initial_temperature,
        shrink_step: options.shrink_step,
        rng: Mutex::new(move_rng),
    };
    let max_iterations = options.max_iterations;
    let start = x0.to_vec();
    let result = Executor::new(problem, solver)
        .configure(|state: IterState<Vec<f64>, (), (), (), (), f64>| {
            state.param(start).max_iters(max_iterations)
        })
        .run()?;
    let evaluations = result
        .problem()
        .problem
        .as_ref()
        .map_or(0, |p| p.objective.evaluations());
    Ok(result_from_state(result.state(), evaluations, x0))
}
