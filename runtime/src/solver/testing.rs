//! What the adaptive methods' unit tests share: a run to an end time as the driver
//! takes it, with its counts, and the error measures.

use super::{AdaptiveStepper, StepFailure};
use crate::system::{Counted, OdeSystem};

#[derive(Debug)]
pub struct Run {
    pub x: Vec<f64>,
    pub steps: usize,
    pub rejected: usize,
    pub rhs_calls: usize,
    pub jacobian_calls: usize,
}

/// Integrate from `(0, x0)` to `t_end` as the driver does (automatic first step,
/// the last step stretched or shrunk to land on `t_end`); `each` sees every
/// accepted step `(solver, t_old, t_new, x_new)`.
pub fn run<S: AdaptiveStepper>(
    solver: &mut S,
    system: &dyn OdeSystem,
    x0: &[f64],
    t_end: f64,
    mut each: impl FnMut(&S, f64, f64, &[f64]),
) -> Result<Run, StepFailure> {
    let counted = Counted::new(system);
    let mut x = x0.to_vec();
    let mut t = 0.0;
    let mut h = solver.initial_step(&counted, t, &x, t_end)?;
    let (mut steps, mut rejected) = (0, 0);
    while t < t_end {
        let remaining = t_end - t;
        let last = h * 1.01 >= remaining;
        let h_try = if last { remaining } else { h };
        let acc = AdaptiveStepper::step(solver, &counted, t, &mut x, h_try)?;
        let t_new = if last && acc.h == h_try {
            t_end
        } else {
            t + acc.h
        };
        each(solver, t, t_new, &x);
        t = t_new;
        h = acc.h_next;
        steps += 1;
        rejected += acc.rejected;
        assert!(steps < 20_000_000, "runaway integration at t = {t}");
    }
    Ok(Run {
        x,
        steps,
        rejected,
        rhs_calls: counted.rhs_calls(),
        jacobian_calls: counted.jacobian_calls(),
    })
}

/// Largest `|x_i - ref_i| / (atol + rtol |ref_i|)`: the error in units of the tolerance.
pub fn mixed_error(x: &[f64], reference: &[f64], atol: f64, rtol: f64) -> f64 {
    x.iter()
        .zip(reference)
        .map(|(a, r)| (a - r).abs() / (atol + rtol * r.abs()))
        .fold(0.0, f64::max)
}

/// Largest `|x_i - ref_i|`.
pub fn max_error(x: &[f64], reference: &[f64]) -> f64 {
    x.iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}
