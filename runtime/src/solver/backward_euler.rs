//! Backward (implicit) Euler, chapter eq. 12: `x1 = x0 + h f(t1, x1)`.
//!
//! Each step solves `G(x1) = x1 - x0 - h f(t1, x1) = 0` by Newton's method,
//! `(I - h J(x1)) dx = -G(x1)`, recomputing the Jacobian every iteration (full
//! Newton: robust for the strongly nonlinear contact and muscle models, and the
//! systems are small).  The analytic Jacobian is used when the system has one,
//! otherwise central finite differences.  A-stable: stable for any `h` on decaying
//! linear problems, which is why it suits stiff systems; first order.

use super::{all_finite, check_derivative, FixedStepper, ImplicitStats};
use crate::error::StepFailure;
use crate::system::{finite_difference_jacobian, OdeSystem};
use nalgebra::{DMatrix, DVector};

/// Backward Euler with its Newton workspace and counters.
#[derive(Debug, Clone)]
pub struct BackwardEuler {
    max_iter: usize,
    tol: f64,
    f: Vec<f64>,
    jac: DMatrix<f64>,
    residual: DVector<f64>,
    x1: Vec<f64>,
    /// Newton iterations over all steps so far.
    pub newton_iterations: usize,
    /// Jacobians computed by finite differences (the system had no analytic one).
    pub fd_jacobians: usize,
    /// Analytic Jacobians.
    pub jacobian_evaluations: usize,
    /// LU factorisations of `I - h J` (one per Newton iteration).
    pub factorizations: usize,
}

impl BackwardEuler {
    /// `max_iter` Newton iterations per step; converged when every
    /// `|dx_i| <= tol * max(1, |x_i|)`.
    pub fn new(dim: usize, max_iter: usize, tol: f64) -> Self {
        BackwardEuler {
            max_iter,
            tol,
            f: vec![0.0; dim],
            jac: DMatrix::zeros(dim, dim),
            residual: DVector::zeros(dim),
            x1: vec![0.0; dim],
            newton_iterations: 0,
            fd_jacobians: 0,
            jacobian_evaluations: 0,
            factorizations: 0,
        }
    }
}

impl FixedStepper for BackwardEuler {
    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        h: f64,
        x: &mut [f64],
    ) -> Result<(), StepFailure> {
        let n = x.len();
        let t1 = t + h;
        // Start from the old state: an explicit predictor would overshoot wildly
        // on exactly the stiff problems this method is for.
        self.x1.copy_from_slice(x);
        let mut last_update = f64::INFINITY;
        for _ in 0..self.max_iter {
            self.newton_iterations += 1;
            // Residual G(x1) = x1 - x0 - h f(t1, x1).
            system.rhs(t1, &self.x1, &mut self.f)?;
            // A non-finite f would make the Newton update NaN and pass for
            // non-convergence; report it where it happened instead.
            check_derivative(system, t1, &self.x1, &self.f)?;
            for i in 0..n {
                self.residual[i] = -(self.x1[i] - x[i] - h * self.f[i]);
            }
            // Newton matrix I - h J.
            if system.jacobian(t1, &self.x1, &mut self.jac)? {
                self.jacobian_evaluations += 1;
            } else {
                finite_difference_jacobian(system, t1, &self.x1, &mut self.jac)?;
                self.fd_jacobians += 1;
            }
            let mut a = -h * &self.jac;
            for i in 0..n {
                a[(i, i)] += 1.0;
            }
            self.factorizations += 1;
            let dx = a.lu().solve(&self.residual);
            // f is finite here: a failed or non-finite update from a non-finite
            // Jacobian is reported as that, not as non-convergence.
            let dx_finite = dx.as_ref().is_some_and(|d| d.iter().all(|v| v.is_finite()));
            if !dx_finite {
                super::check_jacobian(system, t1, &self.x1, &self.jac)?;
            }
            let dx = dx.ok_or(StepFailure::SingularNewtonMatrix)?;
            // Convergence test on the update, scaled by the size of the state.
            last_update = 0.0;
            for i in 0..n {
                self.x1[i] += dx[i];
                last_update = f64::max(last_update, dx[i].abs() / self.x1[i].abs().max(1.0));
            }
            if !all_finite(&self.x1) || !last_update.is_finite() {
                last_update = f64::NAN;
                break;
            }
            if last_update <= self.tol {
                x.copy_from_slice(&self.x1);
                return Ok(());
            }
        }
        Err(StepFailure::NewtonNoConvergence {
            iterations: self.max_iter,
            last_update,
        })
    }
    fn implicit_stats(&self) -> ImplicitStats {
        ImplicitStats {
            newton_iterations: self.newton_iterations,
            factorizations: self.factorizations,
            jacobian_evaluations: self.jacobian_evaluations,
            fd_jacobians: self.fd_jacobians,
        }
    }
}
