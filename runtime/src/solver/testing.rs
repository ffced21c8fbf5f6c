//! What the adaptive methods' unit tests share: a run to an end time as the driver
//! takes it, with its counts, and the error measures.

use super::{AdaptiveStepper, StepFailure};
use crate::system::{Counted, OdeSystem};
use crate::test_problems::{NanJacobian, NanRhs};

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

/// A NaN in `f` (a model evaluated outside its domain) is reported as such, naming the
/// state at fault, from the first step's estimate and from a step.
pub fn reports_a_nan_derivative(solver: &mut dyn AdaptiveStepper) {
    let mut x = [0.5, 1.0];
    for e in [
        solver.initial_step(&NanRhs, 0.0, &x, 1.0).unwrap_err(),
        solver.step(&NanRhs, 0.0, &mut x, 0.1).unwrap_err(),
    ] {
        match e {
            StepFailure::NonFiniteDerivative { t, derivative, .. } => {
                assert_eq!(t, 0.0);
                assert_eq!(derivative.non_finite(), vec!["x1"]);
            }
            other => panic!("expected NonFiniteDerivative, got {other:?}"),
        }
    }
}

/// A NaN in the Jacobian is reported with its column, and the failed step leaves the
/// state alone.
pub fn reports_a_nan_jacobian(solver: &mut dyn AdaptiveStepper) {
    let mut x = [1.0, 2.0];
    match solver.step(&NanJacobian, 0.5, &mut x, 0.1) {
        Err(StepFailure::NonFiniteJacobian { t, columns, .. }) => {
            assert_eq!((t, columns), (0.5, vec!["x1".to_string()]));
        }
        other => panic!("expected NonFiniteJacobian, got {other:?}"),
    }
    assert_eq!(x, [1.0, 2.0], "a failed step leaves the state alone");
}
