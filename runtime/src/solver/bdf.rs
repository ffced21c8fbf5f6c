//! Variable-order (1 to 5), variable-step BDF for stiff systems, in the
//! quasi-constant step-size, backward-difference form of L. F. Shampine and
//! M. W. Reichelt, "The MATLAB ODE Suite", *SIAM J. Sci. Comput.* 18 (1997) 1-22,
//! section 2 (the formulation of `ode15s`).
//!
//! Why: a BDF step costs one right-hand side per Newton iteration (Radau IIA costs
//! three), and with the iteration matrix kept from step to step most steps converge
//! in one or two iterations; on stiff problems at moderate accuracy that is several
//! times fewer evaluations than [`super::Radau5`].
//!
//! # The formula
//! The history is the array of backward differences `D[j] = nabla^j y_n`,
//! `j = 0..=k+2`, on an equally spaced grid of step `h`.  The order-`k` formula is
//! `sum_{m=1..k} (1/m) nabla^m y_{n+1} - kappa_k gamma_k (y_{n+1} - y0) = h f(t_{n+1}, y_{n+1})`
//! with `gamma_k = sum_{m=1..k} 1/m`, the predictor `y0 = sum_{j=0..k} D[j]` and
//! `kappa_k = 0` (plain BDF, the default) or the NDF values of the paper's Table 1
//! (`-0.1850, -1/9, -0.0823, -0.0415, 0`, with [`Bdf::with_ndf`]).  With the
//! correction `d = y_{n+1} - y0` (which is `nabla^{k+1} y_{n+1}`) it becomes
//! `(1 - kappa_k) gamma_k d - h f(t_{n+1}, y0 + d) + psi = 0`,
//! `psi = sum_{j=1..k} gamma_j D[j]`,
//! solved by simplified Newton with the matrix `I - (h / alpha_k) J`,
//! `alpha_k = (1 - kappa_k) gamma_k`.
//! The local error is `(kappa_k gamma_k + 1/(k+1)) d`; the same formula at orders
//! `k - 1` and `k + 1` (with `nabla^k y_{n+1}` and `nabla^{k+2} y_{n+1}`) gives the
//! estimates that choose the next order.  After an accepted step the differences
//! are updated by `D[k+2] = d - D[k+1]`, `D[k+1] = d`, `D[j] += D[j+1]` (`j = k..0`).
//!
//! # Step and order changes
//! A new step `rho h` is taken by interpolation: the differences `D[1..=k]`, as the
//! columns of a matrix, are multiplied by `R(rho) U`, where
//! `R_jr = (1/j!) prod_{m=0..j-1} (m - r rho)` and `U = R(1)` (`U^2 = I`).  The
//! step may grow, and the order change, only `k + 1` steps after the last change (so
//! that the differences are those of equal steps again and the variable-step formula
//! stays stable); within those steps an accepted step whose estimate is near the
//! limit (`safety * err^(-1/(k+1)) < 1`) shrinks the next one at once rather than
//! wait for a rejection.  After that, after each accepted step, the order among `k - 1, k, k + 1` whose
//! estimate allows the largest step is taken, and the step is
//! `h * clamp(safety * err^(-1/(order+1)), min_factor, max_factor)`; an increase of
//! less than 20% at the same order is not made (it would cost a factorisation for
//! little gain).  A rejected step shrinks by `safety * err^(-1/(k+1))` (clamped to
//! `[min_factor, 0.9]`), or drops to order `k - 1` when that allows a larger step.
//!
//! # Newton and the Jacobian
//! The Jacobian is evaluated at the start of a step when there is none, and again
//! only when Newton fails with a stale one (from an earlier step); a Newton failure
//! with the step's own Jacobian shrinks the step by 0.3 (0.25 when it diverged).
//! The LU of `I - (h / alpha_k) J` is reused for as long as `h / alpha_k` and `J`
//! are unchanged (so across the steps between step or order changes).  The iteration
//! (at most 4 iterations) stops when the estimated remaining error
//! `rate / (1 - rate) |delta|` is below [`NEWTON_TOL`] (in units of the tolerance;
//! `rate` is the contraction factor, carried over from earlier steps while the
//! Jacobian is the same, so that a step may converge after one iteration, then
//! against a bound three times tighter), and fails when the iterates contract by less
//! than 0.9 per iteration or cannot reach the bound in the iterations left.
//!
//! # Tolerances, dense output, changed states
//! Errors are scaled RMS norms with `atol + rtol max(|y_n|, |y_{n+1}|)`, the user's
//! tolerances as given (as for dopri5; the estimate is of the local error of the
//! propagated order).  The dense output is the backward-difference interpolating
//! polynomial of the last accepted step, `sum_{j=0..k} D[j] prod_{m<j} (s + m)/(m + 1)`,
//! `s = (t - t_{n+1}) / h`.  When a step starts from a state other than the last
//! accepted one (the driver renormalised quaternions, [`Bdf::state_changed`]), by at
//! most the tolerance, the newest history point is replaced by it: the change is
//! added to every difference (each has `y_n` with coefficient 1), which keeps the
//! order and the older points.  A larger change, or a step that does not continue
//! the last one in time, restarts at order 1 from `f(t, x)`.
//!
//! Failures: an error of the right-hand side at a state the method restarts from, a
//! non-finite `f` there, and a non-finite Jacobian are hard errors; non-finite values
//! during Newton, Newton iterates the model refuses
//! ([`crate::ModelError::is_state_refusal`]) and singular iteration matrices shrink
//! the step; a step below `h_min` is a [`StepFailure::StepSizeUnderflow`], or
//! [`StepFailure::Refused`] naming the model's refusal where that was the last cause.  A step does not allocate: the
//! LU is computed in place in a preallocated matrix.

use super::{all_finite, check_derivative, underflow, AcceptedStep, SolverOptions};
use crate::error::StepFailure;
use crate::system::{finite_difference_jacobian, OdeSystem};
use nalgebra::DMatrix;

/// Highest order.
pub const MAX_ORDER: usize = 5;
/// Most Newton iterations per attempt.
const NEWTON_MAXITER: usize = 4;
/// Newton stops when its estimated remaining error is below this (in units of the
/// tolerance, scaled RMS); a third of it when the rate is carried from earlier steps.
pub const NEWTON_TOL: f64 = 0.3;
/// The NDF coefficients kappa_k of Shampine & Reichelt, Table 1 (index = order).
const KAPPA_NDF: [f64; MAX_ORDER + 2] = [0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0, 0.0];
/// Each step raises the carried Newton rate to this power (Hairer's RADAU5 does the
/// same with its convergence factor).
const CARRY_EXPONENT: f64 = 0.8;
/// Singular iteration matrices tolerated in one step before giving up.
const MAX_SINGULAR: usize = 5;
/// An accepted step's proposed growth below this factor (same order) is not made.
const MIN_GROWTH: f64 = 1.2;

/// How one Newton solve ended.
enum Newton {
    Converged,
    /// `diverged`: non-finite iterates or derivatives (else: too slow).
    Failed {
        diverged: bool,
    },
}

/// The variable-order BDF (or NDF) with its history, Newton workspace and counters.
pub struct Bdf {
    n: usize,
    atol: f64,
    rtol: f64,
    h_min: f64,
    h_max: f64,
    safety: f64,
    min_factor: f64,
    max_factor: f64,
    max_order: usize,
    ndf: bool,
    /// `gamma[k] = sum_{m=1..k} 1/m`, `alpha[k] = (1 - kappa_k) gamma_k`,
    /// `err_const[k] = kappa_k gamma_k + 1/(k+1)`.
    gamma: [f64; MAX_ORDER + 2],
    alpha: [f64; MAX_ORDER + 2],
    err_const: [f64; MAX_ORDER + 2],

    /// Backward differences `D[j] = nabla^j y_n`, `j = 0..=MAX_ORDER + 2`.
    diff: Vec<Vec<f64>>,
    /// The order of the history (used on the last accepted step).
    order: usize,
    /// The order and step proposed for the next step.
    next_order: usize,
    /// The spacing of the history's grid (the last accepted step, or the one tried).
    h: f64,
    /// The time of `D[0]`.
    t: f64,
    have_history: bool,
    /// Steps accepted since the last change of step or order.
    n_equal: usize,

    jac: DMatrix<f64>,
    jac_valid: bool,
    /// `jac` was evaluated at the start of the current step.
    jac_fresh: bool,
    /// Row-major LU factors of `I - gamma J` and the row pivots.
    lu: Vec<f64>,
    piv: Vec<usize>,
    /// The `h / alpha_k` the LU was built for, with the current `jac`.
    lu_gamma: Option<f64>,
    /// Newton's contraction factor from earlier steps (with the current Jacobian).
    rate: Option<f64>,

    /// `f(t, x)` from `initial_step`, for the first step.
    f0: Vec<f64>,
    x_f0: Vec<f64>,
    t_f0: f64,
    f0_valid: bool,
    y_pred: Vec<f64>,
    psi: Vec<f64>,
    corr: Vec<f64>,
    y: Vec<f64>,
    fbuf: Vec<f64>,
    delta: Vec<f64>,
    scale: Vec<f64>,
    /// Test hook: accept every attempt and never change the step or the order.
    accept_all: bool,

    /// Newton iterations over all steps (one right-hand side each).
    pub newton_iterations: usize,
    /// LU factorisations of the iteration matrix.
    pub factorizations: usize,
    /// Jacobians computed (analytic or finite-difference).
    pub jacobian_evaluations: usize,
    /// Of those, the ones computed by finite differences.
    pub fd_jacobians: usize,
    /// Attempts abandoned because Newton failed or the matrix was singular.
    pub newton_failures: usize,
    /// Attempts rejected by the error test.
    pub error_rejections: usize,
    /// Restarts at order 1 after the first step (a changed state or time).
    pub restarts: usize,
    /// The model's refusal of a Newton iterate in the current attempt, if any.
    refused: Option<crate::ModelError>,
}

impl std::fmt::Debug for Bdf {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bdf")
            .field("dim", &self.n)
            .field("order", &self.order)
            .field("h", &self.h)
            .field("newton_iterations", &self.newton_iterations)
            .field("factorizations", &self.factorizations)
            .field("jacobian_evaluations", &self.jacobian_evaluations)
            .field("fd_jacobians", &self.fd_jacobians)
            .field("newton_failures", &self.newton_failures)
            .field("error_rejections", &self.error_rejections)
            .finish_non_exhaustive()
    }
}

impl Bdf {
    /// Plain BDF (`kappa = 0`) of orders 1 to 5.
    pub fn new(dim: usize, opts: &SolverOptions) -> Self {
        let z = || vec![0.0; dim];
        let mut s = Bdf {
            n: dim,
            atol: opts.atol,
            rtol: opts.rtol,
            h_min: opts.h_min,
            h_max: opts.h_max,
            safety: opts.safety,
            min_factor: opts.min_factor,
            max_factor: opts.max_factor,
            max_order: MAX_ORDER,
            ndf: false,
            gamma: [0.0; MAX_ORDER + 2],
            alpha: [0.0; MAX_ORDER + 2],
            err_const: [0.0; MAX_ORDER + 2],
            diff: (0..MAX_ORDER + 3).map(|_| z()).collect(),
            order: 1,
            next_order: 1,
            h: 0.0,
            t: f64::NAN,
            have_history: false,
            n_equal: 0,
            jac: DMatrix::zeros(dim, dim),
            jac_valid: false,
            jac_fresh: false,
            lu: vec![0.0; dim * dim],
            piv: vec![0; dim],
            lu_gamma: None,
            rate: None,
            f0: z(),
            x_f0: z(),
            t_f0: f64::NAN,
            f0_valid: false,
            y_pred: z(),
            psi: z(),
            corr: z(),
            y: z(),
            fbuf: z(),
            delta: z(),
            scale: z(),
            accept_all: false,
            newton_iterations: 0,
            factorizations: 0,
            jacobian_evaluations: 0,
            fd_jacobians: 0,
            newton_failures: 0,
            error_rejections: 0,
            restarts: 0,
            refused: None,
        };
        s.set_coefficients();
        s
    }

    /// Cap the order at `max_order` (1 to 5): `with_max_order(1)` is an adaptive
    /// backward Euler.
    pub fn with_max_order(mut self, max_order: usize) -> Self {
        assert!(
            (1..=MAX_ORDER).contains(&max_order),
            "BDF orders are 1 to {MAX_ORDER}, got {max_order}"
        );
        self.max_order = max_order;
        self
    }

    /// Use the NDFs (Shampine & Reichelt's `kappa`) instead of the BDFs.
    pub fn with_ndf(mut self, ndf: bool) -> Self {
        self.ndf = ndf;
        self.set_coefficients();
        self
    }

    /// The order of the last accepted step.
    pub fn order(&self) -> usize {
        self.order
    }

    fn set_coefficients(&mut self) {
        let mut g = 0.0;
        for k in 0..MAX_ORDER + 2 {
            if k > 0 {
                g += 1.0 / k as f64;
            }
            let kappa = if self.ndf { KAPPA_NDF[k] } else { 0.0 };
            self.gamma[k] = g;
            self.alpha[k] = (1.0 - kappa) * g;
            self.err_const[k] = kappa * g + 1.0 / (k + 1) as f64;
        }
    }

    /// Starting step (Hairer's heuristic, as radau5's, with the exponent 1/2 of the
    /// order-1 error estimate the method starts with).
    pub fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        let n = x0.len();
        self.eval_f0(system, t0, x0)?;
        let sc = |v: f64| self.atol + self.rtol * v.abs();
        let rms = |v: &mut dyn Iterator<Item = f64>| -> f64 {
            let (s, c) = v.fold((0.0, 0usize), |(s, c), e| (s + e * e, c + 1));
            (s / c.max(1) as f64).sqrt()
        };
        let d0 = rms(&mut (0..n).map(|i| x0[i] / sc(x0[i])));
        let d1 = rms(&mut (0..n).map(|i| self.f0[i] / sc(x0[i])));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(span).min(self.h_max);
        for i in 0..n {
            self.y[i] = x0[i] + h0 * self.f0[i];
        }
        if let Err(e) = system.rhs(t0 + h0, &self.y, &mut self.fbuf) {
            return super::first_step_after(e, h0.max(self.h_min));
        }
        let d2 = rms(&mut (0..n).map(|i| (self.fbuf[i] - self.f0[i]) / sc(x0[i]))) / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 || !dmax.is_finite() {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).sqrt()
        };
        Ok((100.0 * h0)
            .min(h1)
            .max(self.h_min)
            .min(span)
            .min(self.h_max))
    }

    /// The caller changed the state between steps (quaternion renormalisation).
    /// Nothing to do here: the next step compares its starting state with the
    /// history's newest point and shifts the differences (small change) or restarts.
    pub fn state_changed(&mut self) {
        self.f0_valid = false;
    }

    /// `f(t, x)` into `f0`, checked for finiteness.
    fn eval_f0(&mut self, system: &dyn OdeSystem, t: f64, x: &[f64]) -> Result<(), StepFailure> {
        self.f0_valid = false;
        system.rhs(t, x, &mut self.f0)?;
        check_derivative(system, t, x, &self.f0)?;
        self.x_f0.copy_from_slice(x);
        self.t_f0 = t;
        self.f0_valid = true;
        Ok(())
    }

    /// Scaled RMS of `v / scale`.
    fn norm(&self, v: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..self.n {
            let e = v[i] / self.scale[i];
            s += e * e;
        }
        (s / self.n.max(1) as f64).sqrt()
    }

    /// Start the history at order 1 from `(t, x)` with step `h`.
    fn start(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<(), StepFailure> {
        let cached = self.f0_valid && self.t_f0 == t && self.x_f0.as_slice() == x;
        if !cached {
            self.eval_f0(system, t, x)?;
        }
        self.f0_valid = false;
        for row in self.diff.iter_mut() {
            row.fill(0.0);
        }
        for i in 0..self.n {
            self.diff[0][i] = x[i];
            self.diff[1][i] = h * self.f0[i];
        }
        self.order = 1;
        self.next_order = 1;
        self.h = h;
        self.t = t;
        self.n_equal = 0;
        self.have_history = true;
        // A Jacobian from before a restart is of another state.
        self.jac_valid = false;
        self.lu_gamma = None;
        self.rate = None;
        Ok(())
    }

    /// Does the history continue into a step from `(t, x)`?  Shifts the differences
    /// for a small change of the state (see the module doc); `false`: restart.
    fn continue_history(&mut self, t: f64, x: &[f64]) -> bool {
        if !self.have_history {
            return false;
        }
        let close = (t - self.t).abs() <= 1e-9 * self.h.abs().max(self.t.abs());
        if !close {
            return false;
        }
        if x == self.diff[0].as_slice() {
            return true;
        }
        let n = self.n;
        for i in 0..n {
            self.delta[i] = x[i] - self.diff[0][i];
            self.scale[i] = self.atol + self.rtol * x[i].abs().max(self.diff[0][i].abs());
        }
        let change = self.norm(&self.delta);
        if change.is_nan() || change > 1.0 {
            return false;
        }
        let top = (self.order + 2).min(MAX_ORDER + 2);
        for j in 0..=top {
            for i in 0..n {
                self.diff[j][i] += self.delta[i];
            }
        }
        true
    }

    /// Rescale the differences `D[1..=order]` from step `h` to `h_new` (R U).
    fn change_step(&mut self, h_new: f64) {
        let rho = h_new / self.h;
        self.h = h_new;
        self.n_equal = 0;
        if rho == 1.0 {
            return;
        }
        let k = self.order;
        // R(rho) and U = R(1), rows j = 1..=k (difference order), columns r = 1..=k.
        let r_matrix = |rho: f64| {
            let mut m = [[0.0; MAX_ORDER]; MAX_ORDER];
            for r in 1..=k {
                let mut v = 1.0;
                for j in 1..=k {
                    v *= ((j - 1) as f64 - r as f64 * rho) / j as f64;
                    m[j - 1][r - 1] = v;
                }
            }
            m
        };
        let (rm, um) = (r_matrix(rho), r_matrix(1.0));
        let mut ru = [[0.0; MAX_ORDER]; MAX_ORDER];
        for a in 0..k {
            for b in 0..k {
                ru[a][b] = (0..k).map(|c| rm[a][c] * um[c][b]).sum();
            }
        }
        let mut old = [0.0; MAX_ORDER];
        for i in 0..self.n {
            for r in 0..k {
                old[r] = self.diff[r + 1][i];
            }
            for j in 0..k {
                self.diff[j + 1][i] = (0..k).map(|r| old[r] * ru[r][j]).sum();
            }
        }
    }

    /// The Jacobian at `(t, x)`, analytic if the system has one.
    fn compute_jacobian(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
    ) -> Result<(), StepFailure> {
        if !system.jacobian(t, x, &mut self.jac)? {
            finite_difference_jacobian(system, t, x, &mut self.jac)?;
            self.fd_jacobians += 1;
        }
        self.jacobian_evaluations += 1;
        self.lu_gamma = None;
        self.rate = None;
        if let Err(e) = super::check_jacobian(system, t, x, &self.jac) {
            self.jac_valid = false;
            return Err(e);
        }
        self.jac_valid = true;
        self.jac_fresh = true;
        Ok(())
    }

    /// LU of `I - gamma J` in place; `false` if singular.
    fn factorize(&mut self, gamma: f64) -> bool {
        let n = self.n;
        for i in 0..n {
            for j in 0..n {
                let id = if i == j { 1.0 } else { 0.0 };
                self.lu[i * n + j] = id - gamma * self.jac[(i, j)];
            }
        }
        self.factorizations += 1;
        let ok = lu_factor(&mut self.lu, n, &mut self.piv);
        self.lu_gamma = if ok { Some(gamma) } else { None };
        ok
    }

    /// Predictor `y0 = sum_{j<=k} D[j]` and `psi = sum_{1<=j<=k} gamma_j D[j] / alpha_k`.
    fn predict(&mut self) {
        let k = self.order;
        let a = self.alpha[k];
        for i in 0..self.n {
            let mut y = self.diff[0][i];
            let mut p = 0.0;
            for j in 1..=k {
                y += self.diff[j][i];
                p += self.gamma[j] * self.diff[j][i];
            }
            self.y_pred[i] = y;
            self.psi[i] = p / a;
        }
    }

    /// Simplified Newton for the correction `d` (into `corr`, and `y = y0 + d`).
    fn newton(
        &mut self,
        system: &dyn OdeSystem,
        t_new: f64,
        h: f64,
    ) -> Result<Newton, StepFailure> {
        let n = self.n;
        let c = h / self.alpha[self.order];
        self.corr.fill(0.0);
        self.y.copy_from_slice(&self.y_pred);
        let y_size = self.norm(&self.y_pred);
        // The carried rate drifts towards 1 with every step it is not measured, so
        // one-iteration steps cannot go on for ever on a Jacobian that has gone stale.
        let carried = self.rate.map(|r| r.max(f64::EPSILON).powf(CARRY_EXPONENT));
        self.rate = carried;
        let mut rate = 0.0;
        let mut dy_old = 0.0;
        for iter in 1..=NEWTON_MAXITER {
            if let Err(e) = system.rhs(t_new, &self.y, &mut self.fbuf) {
                // a refused iterate: retried shorter, as a diverged iteration
                self.refused = Some(StepFailure::from(e).refusal()?);
                return Ok(Newton::Failed { diverged: true });
            }
            if !all_finite(&self.fbuf) {
                return Ok(Newton::Failed { diverged: true });
            }
            for i in 0..n {
                self.delta[i] = c * self.fbuf[i] - self.psi[i] - self.corr[i];
            }
            lu_solve(&self.lu, n, &self.piv, &mut self.delta);
            self.newton_iterations += 1;
            let dy = self.norm(&self.delta);
            if !dy.is_finite() {
                return Ok(Newton::Failed { diverged: true });
            }
            for i in 0..n {
                self.corr[i] += self.delta[i];
                self.y[i] = self.y_pred[i] + self.corr[i];
            }
            if dy <= 100.0 * f64::EPSILON * y_size {
                return Ok(Newton::Converged);
            }
            if iter == 1 {
                if let Some(r) = carried {
                    if r < 1.0 && dy * r / (1.0 - r) <= 0.3 * NEWTON_TOL {
                        return Ok(Newton::Converged);
                    }
                }
            } else {
                let q = dy / dy_old;
                if q > 0.9 {
                    return Ok(Newton::Failed { diverged: false });
                }
                // Measured in this step: the latest contraction, not below 0.9 times
                // the one before (a lucky small ratio does not end the iteration).
                rate = if iter == 2 { q } else { q.max(0.9 * rate) };
                self.rate = Some(rate);
                let remaining = dy * rate / (1.0 - rate);
                if remaining <= NEWTON_TOL {
                    return Ok(Newton::Converged);
                }
                let left = (NEWTON_MAXITER - iter) as i32;
                if left == 0 || remaining * rate.powi(left) > NEWTON_TOL {
                    return Ok(Newton::Failed { diverged: false });
                }
            }
            dy_old = dy;
        }
        Ok(Newton::Failed { diverged: false })
    }

    /// Take one accepted step from `(t, x)`, trying `h` first and shrinking it on
    /// rejection.  On success `x` holds the state at `t + returned.h`.
    pub fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        let n = self.n;
        let mut h = h.min(self.h_max);
        if self.continue_history(t, x) {
            self.t = t;
            if self.next_order != self.order {
                self.order = self.next_order;
                self.n_equal = 0;
            }
            if h != self.h {
                self.change_step(h);
            }
        } else {
            if self.have_history {
                self.restarts += 1;
            }
            self.start(system, t, x, h)?;
        }
        self.jac_fresh = false;
        let mut rejected = 0usize;
        let mut singular = 0usize;
        let mut last_error = f64::NAN;
        self.refused = None;
        loop {
            if h.is_nan() || h < self.h_min || 0.1 * h <= t.abs() * f64::EPSILON {
                return Err(underflow(h, self.h_min, last_error, x, self.refused.take()));
            }
            if !self.jac_valid {
                self.compute_jacobian(system, t, x)?;
            }
            let k = self.order;
            let gamma = h / self.alpha[k];
            if self.lu_gamma != Some(gamma) && !self.factorize(gamma) {
                singular += 1;
                if singular >= MAX_SINGULAR {
                    return Err(StepFailure::SingularNewtonMatrix);
                }
                self.newton_failures += 1;
                rejected += 1;
                last_error = f64::NAN;
                if self.jac_fresh {
                    h *= 0.5;
                    self.change_step(h);
                } else {
                    self.jac_valid = false;
                }
                continue;
            }
            self.predict();
            self.refused = None;
            for i in 0..n {
                self.scale[i] = self.atol + self.rtol * self.y_pred[i].abs().max(x[i].abs());
            }
            if let Newton::Failed { diverged } = self.newton(system, t + h, h)? {
                self.newton_failures += 1;
                rejected += 1;
                last_error = if diverged { f64::INFINITY } else { f64::NAN };
                if self.jac_fresh {
                    h *= if diverged { 0.25 } else { 0.3 };
                    self.change_step(h);
                } else {
                    self.jac_valid = false;
                }
                continue;
            }
            for i in 0..n {
                self.scale[i] = self.atol + self.rtol * self.y[i].abs().max(x[i].abs());
            }
            let err = self.err_const[k] * self.norm(&self.corr);
            if err > 1.0 && !self.accept_all {
                self.error_rejections += 1;
                rejected += 1;
                last_error = err;
                let mut factor = self.safety * err.powf(-1.0 / (k + 1) as f64);
                if k > 1 {
                    // Order k - 1's estimate uses nabla^k y_{n+1} = D[k] + d.
                    for i in 0..n {
                        self.delta[i] = self.diff[k][i] + self.corr[i];
                    }
                    let e = self.err_const[k - 1] * self.norm(&self.delta);
                    let f_lower = self.safety * e.powf(-1.0 / k as f64);
                    if f_lower > factor {
                        factor = f_lower;
                        self.order = k - 1;
                        self.next_order = k - 1;
                    }
                }
                h *= factor.clamp(self.min_factor, 0.9);
                self.change_step(h);
                continue;
            }
            return Ok(self.accept(x, h, err, rejected));
        }
    }

    /// Update the differences with the accepted correction, move `x` to the new
    /// state and propose the next step and order.
    fn accept(&mut self, x: &mut [f64], h: f64, err: f64, rejected: usize) -> AcceptedStep {
        let n = self.n;
        let k = self.order;
        {
            let (low, high) = self.diff.split_at_mut(k + 1);
            let (d_k1, d_k2) = high.split_at_mut(1);
            for i in 0..n {
                d_k2[0][i] = self.corr[i] - d_k1[0][i];
                d_k1[0][i] = self.corr[i];
                let mut above = self.corr[i];
                for j in (0..=k).rev() {
                    low[j][i] += above;
                    above = low[j][i];
                }
            }
        }
        x.copy_from_slice(&self.diff[0]);
        self.t += h;
        self.n_equal += 1;
        self.jac_fresh = false;

        let mut order = k;
        let mut factor = 1.0;
        let grow = |e: f64, q: usize| {
            if e > 0.0 {
                e.powf(-1.0 / (q + 1) as f64)
            } else {
                f64::INFINITY
            }
        };
        if self.accept_all {
        } else if self.n_equal <= k {
            // Held: the step may only shrink (ahead of a rejection), at the same order.
            let shrink = self.safety * grow(err, k);
            if shrink < 1.0 {
                factor = shrink.max(self.min_factor);
            }
        } else {
            // Error estimates at orders k - 1, k, k + 1 (scale of the accepted step).
            let mut best = grow(err, k);
            if k > 1 {
                let e = self.err_const[k - 1] * self.norm(&self.diff[k]);
                let f = grow(e, k - 1);
                if f > best {
                    best = f;
                    order = k - 1;
                }
            }
            if k < self.max_order {
                let e = self.err_const[k + 1] * self.norm(&self.diff[k + 2]);
                let f = grow(e, k + 1);
                if f > best {
                    best = f;
                    order = k + 1;
                }
            }
            factor = (self.safety * best).clamp(self.min_factor, self.max_factor);
            if rejected > 0 {
                factor = factor.min(1.0);
            }
            if order == k && (1.0..MIN_GROWTH).contains(&factor) {
                factor = 1.0;
            }
        }
        self.next_order = order;
        AcceptedStep {
            h,
            h_next: (h * factor).min(self.h_max),
            rejected,
            error: err,
        }
    }

    /// The interpolating polynomial of the last accepted step at `t`.
    pub fn dense_output(&self, t: f64, out: &mut [f64]) {
        debug_assert!(self.have_history, "dense output before the first step");
        let s = (t - self.t) / self.h;
        let mut coef = [0.0; MAX_ORDER + 1];
        coef[0] = 1.0;
        for j in 1..=self.order {
            coef[j] = coef[j - 1] * (s + (j - 1) as f64) / j as f64;
        }
        for i in 0..out.len() {
            let mut v = 0.0;
            for j in (0..=self.order).rev() {
                v += coef[j] * self.diff[j][i];
            }
            out[i] = v;
        }
    }
}

/// In-place LU with partial pivoting of the row-major `n x n` matrix `a` (unit lower
/// triangle below the diagonal, upper triangle on and above); `false` if a pivot is
/// zero or not finite.
fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    for k in 0..n {
        let mut p = k;
        let mut big = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > big {
                big = v;
                p = i;
            }
        }
        piv[k] = p;
        if !(big > 0.0 && big.is_finite()) {
            return false;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] * inv;
            a[i * n + k] = l;
            if l != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= l * a[k * n + j];
                }
            }
        }
    }
    true
}

/// Solve `A z = b` in place with the factors of [`lu_factor`].
fn lu_solve(a: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    for k in 0..n {
        if piv[k] != k {
            b.swap(k, piv[k]);
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
}

impl super::AdaptiveStepper for Bdf {
    fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        Bdf::initial_step(self, system, t0, x0, span)
    }

    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        Bdf::step(self, system, t, x, h)
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) {
        Bdf::dense_output(self, t, out)
    }

    fn state_changed(&mut self) {
        Bdf::state_changed(self)
    }

    fn implicit_stats(&self) -> super::ImplicitStats {
        super::ImplicitStats {
            newton_iterations: self.newton_iterations,
            factorizations: self.factorizations,
            jacobian_evaluations: self.jacobian_evaluations,
            fd_jacobians: self.fd_jacobians,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::testing::{self, max_error, mixed_error, run};
    use crate::solver::{AdaptiveStepper, Dopri5, Radau5};
    use crate::system::Counted;
    use crate::test_problems::{
        ActivatedOscillator, BlowUp, ExponentialDecay, HarmonicOscillator, NoJacobian, Robertson,
        StiffRelaxation, StiffVanDerPol, ZeroJacobian,
    };

    /// Start `b` at order `k` from the exact solution at `0, -h, .., -k h` (backward
    /// differences of exact values), accepting every step as given.
    fn start_exact(b: &mut Bdf, exact: impl Fn(f64) -> Vec<f64>, k: usize, h: f64) -> Vec<f64> {
        let n = b.n;
        let mut pts: Vec<Vec<f64>> = (0..=k).map(|j| exact(-(j as f64) * h)).collect();
        for row in b.diff.iter_mut() {
            row.fill(0.0);
        }
        // nabla^j y_0 = the j-th difference of the newest j + 1 points.
        for j in 0..=k {
            b.diff[j].copy_from_slice(&pts[0]);
            for m in 0..k - j {
                for i in 0..n {
                    pts[m][i] -= pts[m + 1][i];
                }
            }
        }
        b.order = k;
        b.next_order = k;
        b.h = h;
        b.t = 0.0;
        b.have_history = true;
        b.accept_all = true;
        b.diff[0].clone()
    }

    #[test]
    fn the_difference_recursion_of_start_exact_is_right() {
        // nabla^j of t^2 on the unit grid: t^2, 2t - 1, 2, 0.
        let p = |t: f64| vec![t * t];
        let mut b = Bdf::new(1, &SolverOptions::default());
        start_exact(&mut b, p, 3, 1.0);
        let d: Vec<f64> = b.diff[..4].iter().map(|r| r[0]).collect();
        assert_eq!(d, vec![0.0, -1.0, 2.0, 0.0]);
    }

    #[test]
    fn rescaling_the_differences_is_exact_for_polynomials() {
        // The differences of a polynomial of degree <= k on the grid of step h,
        // multiplied by R U, are those on the grid of step rho h.
        let poly = |k: usize, c: usize| {
            move |t: f64| {
                (0..2)
                    .map(|i| {
                        (0..=k)
                            .map(|m| (1.0 + 0.3 * (m + i + c) as f64).sin() * t.powi(m as i32))
                            .sum()
                    })
                    .collect::<Vec<f64>>()
            }
        };
        for k in 1..=MAX_ORDER {
            for rho in [0.2, 0.5, 0.9, 1.3, 2.0, 4.0] {
                let h = 0.7;
                let mut b = Bdf::new(2, &SolverOptions::default());
                start_exact(&mut b, poly(k, 0), k, h);
                b.change_step(rho * h);
                let mut want = Bdf::new(2, &SolverOptions::default());
                start_exact(&mut want, poly(k, 0), k, rho * h);
                for j in 0..=k {
                    for i in 0..2 {
                        let (got, w) = (b.diff[j][i], want.diff[j][i]);
                        assert!(
                            (got - w).abs() <= 1e-12 * (1.0 + w.abs()) * 10f64.powi(k as i32),
                            "k {k}, rho {rho}, nabla^{j}: {got} vs {w}"
                        );
                    }
                }
            }
        }
    }

    /// Fixed steps of size `h` at order `k` from exact starting values to `t_end`;
    /// the largest error against the exact solution there.
    fn fixed_order_error(k: usize, ndf: bool, steps: usize) -> f64 {
        let p = ActivatedOscillator {
            tau: 0.5,
            q0: 0.2,
            u0: -0.3,
            a0: 0.0,
        };
        let t_end = 2.0;
        let h = t_end / steps as f64;
        // Tight tolerances: Newton converges far below the truncation error.
        let opts = SolverOptions::default().with_tolerances(1e-14, 1e-14);
        let mut b = Bdf::new(3, &opts).with_ndf(ndf);
        let mut x = start_exact(&mut b, |t| p.exact(t), k, h);
        for m in 0..steps {
            let acc = b.step(&p, m as f64 * h, &mut x, h).unwrap();
            assert_eq!((acc.h, acc.rejected, b.order), (h, 0, k), "step {m}");
        }
        max_error(&x, &p.exact(t_end))
    }

    #[test]
    fn each_order_converges_with_its_order_at_fixed_steps() {
        for ndf in [false, true] {
            for k in 1..=MAX_ORDER {
                let errors: Vec<f64> = [20, 40, 80]
                    .iter()
                    .map(|&m| fixed_order_error(k, ndf, m))
                    .collect();
                let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
                eprintln!(
                    "{} order {k}: errors {errors:?}, observed orders {orders:.3?}",
                    if ndf { "NDF" } else { "BDF" }
                );
                // Measured: 0.98 .. 5.30 (order 5 at h = 0.1 is not yet asymptotic).
                for &o in &orders {
                    assert!(
                        (k as f64 - 0.3..k as f64 + 0.5).contains(&o),
                        "order {k} (ndf {ndf}): observed {o} (errors {errors:?})"
                    );
                }
            }
        }
    }

    #[test]
    fn error_falls_as_the_tolerance_tightens() {
        let p = ActivatedOscillator {
            tau: 0.2,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        let exact = p.exact(10.0);
        let mut errors = Vec::new();
        for rtol in [1e-3, 1e-5, 1e-7, 1e-9] {
            let opts = SolverOptions::default().with_tolerances(rtol, rtol);
            let mut b = Bdf::new(3, &opts);
            let res = run(&mut b, &p, &p.initial_state(), 10.0, |_, _, _, _| {}).unwrap();
            let e = max_error(&res.x, &exact);
            eprintln!(
                "rtol {rtol:e}: error {e:.3e} ({:.2} tolerances), {} steps, {} RHS, order {}",
                mixed_error(&res.x, &exact, rtol, rtol),
                res.steps,
                res.rhs_calls,
                b.order
            );
            // Measured: 14, 21, 55, 116 tolerances.  The tolerance bounds the local error
            // per step; on this undamped oscillator (1.6 periods) the global error is
            // their sum, so in units of the tolerance it grows as the tolerance
            // tightens.  Bound: 4 times the largest.
            assert!(
                mixed_error(&res.x, &exact, rtol, rtol) < 500.0,
                "rtol {rtol:e}: {e}"
            );
            errors.push(e);
        }
        assert!(errors.windows(2).all(|w| w[1] < w[0]), "{errors:?}");
    }

    #[test]
    fn a_lower_maximum_order_needs_more_steps() {
        // At a tight tolerance the higher orders pay: steps fall as the cap rises.
        let p = ActivatedOscillator {
            tau: 0.2,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        let rtol = 1e-8;
        let opts = SolverOptions::default().with_tolerances(rtol, rtol);
        let mut steps = Vec::new();
        for k in 1..=MAX_ORDER {
            let mut b = Bdf::new(3, &opts).with_max_order(k);
            let mut highest = 0;
            let res = run(&mut b, &p, &p.initial_state(), 10.0, |s, _, _, _| {
                highest = highest.max(s.order())
            })
            .unwrap();
            let e = mixed_error(&res.x, &p.exact(10.0), rtol, rtol);
            eprintln!(
                "max order {k}: {} steps, {} RHS, error {e:.2} tolerances",
                res.steps, res.rhs_calls
            );
            assert_eq!(highest, k, "the order reaches its cap and not beyond");
            steps.push(res.steps);
        }
        assert!(steps.windows(2).all(|w| w[1] < w[0]), "{steps:?}");
    }

    #[test]
    fn robertson_matches_the_published_reference_values() {
        for rtol in [1e-6, 1e-7, 1e-8] {
            for (t_end, reference, atol) in [
                (40.0, Robertson::REFERENCE_T40, 1e-12),
                (1e11, Robertson::REFERENCE_T1E11, 1e-20),
            ] {
                let opts = SolverOptions::default().with_tolerances(atol, rtol);
                let x0 = Robertson.initial_state();
                let mut b = Bdf::new(3, &opts);
                let res = run(&mut b, &Robertson, &x0, t_end, |_, _, _, _| {}).unwrap();
                let e = mixed_error(&res.x, &reference, atol, rtol);
                let mut r = Radau5::new(3, &opts);
                let rr = run(&mut r, &Robertson, &x0, t_end, |_, _, _, _| {}).unwrap();
                eprintln!(
                    "Robertson to {t_end:e}, rtol {rtol:e}: bdf error/tol {e:.3}, {} steps ({} rejected), \
                     {} RHS, {} Jacobians, {} LUs; radau5 error/tol {:.3}, {} steps, {} RHS",
                    res.steps,
                    res.rejected,
                    res.rhs_calls,
                    b.jacobian_evaluations,
                    b.factorizations,
                    mixed_error(&rr.x, &reference, atol, rtol),
                    rr.steps,
                    rr.rhs_calls
                );
                // Measured: 1.0 .. 12 tolerances (BDF controls the local error per step;
                // the global error is a few to tens of tolerances).
                assert!(
                    e < 50.0,
                    "Robertson to {t_end:e} at rtol {rtol:e}: {:?}",
                    res.x
                );
                let mass: f64 = res.x.iter().sum();
                assert!((mass - 1.0).abs() < 1e-12, "mass {mass}");
            }
        }
    }

    #[test]
    fn stiff_van_der_pol_matches_the_published_reference() {
        let p = StiffVanDerPol::test_set();
        for rtol in [1e-6, 1e-7, 1e-8] {
            let opts = SolverOptions::default().with_tolerances(rtol, rtol);
            let mut b = Bdf::new(2, &opts);
            let res = run(&mut b, &p, &p.initial_state(), 2.0, |_, _, _, _| {}).unwrap();
            let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, rtol, rtol);
            let mut r = Radau5::new(2, &opts);
            let rr = run(&mut r, &p, &p.initial_state(), 2.0, |_, _, _, _| {}).unwrap();
            eprintln!(
                "Van der Pol (2, 0) at rtol {rtol:e}: bdf error/tol {e:.3}, {} steps ({} rejected), {} RHS, \
                 {} Jacobians, {} LUs; radau5 error/tol {:.3}, {} steps, {} RHS",
                res.steps,
                res.rejected,
                res.rhs_calls,
                b.jacobian_evaluations,
                b.factorizations,
                mixed_error(&rr.x, &StiffVanDerPol::REFERENCE_T2, rtol, rtol),
                rr.steps,
                rr.rhs_calls
            );
            // Measured: 12 .. 27 tolerances (two relaxation jumps in [0, 2] whose timing
            // carries the error).
            assert!(e < 100.0, "rtol {rtol:e}: {:?}", res.x);
        }
    }

    #[test]
    fn far_fewer_rhs_calls_than_dopri5_on_stiff_problems() {
        let vdp = StiffVanDerPol::hairer();
        let rtol = 1e-6;
        let opts = SolverOptions::default().with_tolerances(rtol, rtol);
        let x0 = vdp.initial_state();
        let bdf = run(&mut Bdf::new(2, &opts), &vdp, &x0, 2.0, |_, _, _, _| {}).unwrap();
        let dopri = run(&mut Dopri5::new(2, &opts), &vdp, &x0, 2.0, |_, _, _, _| {}).unwrap();
        let radau = run(&mut Radau5::new(2, &opts), &vdp, &x0, 2.0, |_, _, _, _| {}).unwrap();
        let gap = mixed_error(&bdf.x, &dopri.x, rtol, rtol);
        eprintln!(
            "Van der Pol (2, -0.66), rtol = atol = {rtol:e}: bdf {} RHS / {} steps, dopri5 {} RHS / {} steps, \
             radau5 {} RHS / {} steps; bdf and dopri5 end states differ by {gap:.3} tolerances",
            bdf.rhs_calls, bdf.steps, dopri.rhs_calls, dopri.steps, radau.rhs_calls, radau.steps
        );
        assert!(dopri.rhs_calls >= 10 * bdf.rhs_calls);
        // Both solved the same problem (no reference value for this initial state).
        assert!(gap < 100.0, "bdf {:?} vs dopri5 {:?}", bdf.x, dopri.x);

        let opts = SolverOptions::default().with_tolerances(1e-12, rtol);
        let x0 = Robertson.initial_state();
        let bdf = run(
            &mut Bdf::new(3, &opts),
            &Robertson,
            &x0,
            40.0,
            |_, _, _, _| {},
        )
        .unwrap();
        let dopri = run(
            &mut Dopri5::new(3, &opts),
            &Robertson,
            &x0,
            40.0,
            |_, _, _, _| {},
        )
        .unwrap();
        eprintln!(
            "Robertson to 40: bdf {} RHS (error/tol {:.3}), dopri5 {} RHS (error/tol {:.3})",
            bdf.rhs_calls,
            mixed_error(&bdf.x, &Robertson::REFERENCE_T40, 1e-12, rtol),
            dopri.rhs_calls,
            mixed_error(&dopri.x, &Robertson::REFERENCE_T40, 1e-12, rtol),
        );
        assert!(dopri.rhs_calls >= 10 * bdf.rhs_calls);
    }

    #[test]
    fn dense_output_passes_through_the_step_ends_and_follows_the_solution() {
        let p = ActivatedOscillator {
            tau: 0.2,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        for rtol in [1e-5, 1e-7, 1e-9] {
            let opts = SolverOptions::default().with_tolerances(rtol, rtol);
            let mut b = Bdf::new(3, &opts);
            let (mut worst_mid, mut worst_end, mut worst_ends) = (0.0f64, 0.0f64, 0.0f64);
            let mut x_old = p.initial_state();
            let mut out = [0.0; 3];
            let res = run(&mut b, &p, &p.initial_state(), 10.0, |s, t0, t1, x| {
                // The interpolant passes through both ends of the step.
                s.dense_output(t1, &mut out);
                worst_ends = worst_ends.max(max_error(&out, x));
                s.dense_output(t0, &mut out);
                worst_ends = worst_ends.max(max_error(&out, &x_old));
                x_old.copy_from_slice(x);
                for k in 1..8 {
                    let t = t0 + (t1 - t0) * k as f64 / 8.0;
                    s.dense_output(t, &mut out);
                    worst_mid = worst_mid.max(mixed_error(&out, &p.exact(t), rtol, rtol));
                }
                worst_end = worst_end.max(mixed_error(x, &p.exact(t1), rtol, rtol));
            })
            .unwrap();
            eprintln!(
                "rtol {rtol:e}: {} steps, error at step ends {worst_end:.3}, inside steps {worst_mid:.3} \
                 tolerances; interpolant at the ends off by {worst_ends:e}",
                res.steps
            );
            assert!(worst_ends < 1e-14, "{worst_ends}");
            // Measured: 21, 55, 116 tolerances at the step ends (the global error, see
            // `error_falls_as_the_tolerance_tightens`) and within 1.01 times that inside.
            assert!(worst_end < 500.0, "rtol {rtol:e}: step ends {worst_end}");
            assert!(
                worst_mid < 2.0 * worst_end + 1.0,
                "rtol {rtol:e}: inside {worst_mid}"
            );
        }
    }

    #[test]
    fn statistics_count_every_evaluation() {
        let opts = SolverOptions::default().with_tolerances(1e-10, 1e-6);
        let x0 = Robertson.initial_state();
        let mut b = Bdf::new(3, &opts);
        let res = run(&mut b, &Robertson, &x0, 1e3, |_, _, _, _| {}).unwrap();
        eprintln!("{res:?} {b:?}");
        // initial_step: f(x0) (kept for the first step) and one trial; then one RHS per
        // Newton iteration and nothing else.
        assert_eq!(res.rhs_calls, b.newton_iterations + 2);
        assert_eq!(res.jacobian_calls, b.jacobian_evaluations);
        // Every attempt that reached Newton iterated at least once.
        assert!(b.newton_iterations >= res.steps + b.error_rejections);
        // The Jacobian is refreshed only after a Newton failure (plus the first).
        assert!(b.jacobian_evaluations <= 1 + b.newton_failures);
        assert!(b.jacobian_evaluations >= 1 && b.factorizations >= b.jacobian_evaluations);
        assert!(
            10 * b.jacobian_evaluations < res.steps,
            "the Jacobian is reused"
        );
        assert!(b.factorizations < res.steps, "the LU is reused");
        assert_eq!(res.rejected, b.error_rejections + b.newton_failures);
        let st = AdaptiveStepper::implicit_stats(&b);
        assert_eq!(
            (
                st.newton_iterations,
                st.factorizations,
                st.jacobian_evaluations,
                st.fd_jacobians
            ),
            (
                b.newton_iterations,
                b.factorizations,
                b.jacobian_evaluations,
                0
            )
        );

        // Without an analytic Jacobian: 2 n RHS per finite-difference one.
        let p = StiffVanDerPol::test_set();
        let opts = SolverOptions::default().with_tolerances(1e-7, 1e-7);
        let mut b = Bdf::new(2, &opts);
        let res = run(
            &mut b,
            &NoJacobian(p),
            &p.initial_state(),
            2.0,
            |_, _, _, _| {},
        )
        .unwrap();
        assert!(b.fd_jacobians > 0 && b.fd_jacobians == b.jacobian_evaluations);
        assert_eq!(res.rhs_calls, b.newton_iterations + 2 + 4 * b.fd_jacobians);
        let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, 1e-7, 1e-7);
        assert!(e < 100.0, "{e}");
    }

    #[test]
    fn the_jacobian_is_kept_while_newton_converges() {
        // Linear with a constant Jacobian: Newton never fails, so the first Jacobian
        // serves the whole run.
        let p = ActivatedOscillator {
            tau: 1e-3,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        let opts = SolverOptions::default().with_tolerances(1e-8, 1e-8);
        let mut b = Bdf::new(3, &opts);
        let res = run(&mut b, &p, &p.initial_state(), 20.0, |_, _, _, _| {}).unwrap();
        eprintln!("{res:?} {b:?}");
        assert_eq!((b.jacobian_evaluations, b.newton_failures), (1, 0));
        assert!(b.factorizations < res.steps / 2);
        let e = mixed_error(&res.x, &p.exact(20.0), 1e-8, 1e-8);
        eprintln!("error {e:.2} tolerances");
        // Measured 66 tolerances (20 time units of an undamped oscillator).
        assert!(e < 300.0, "{e}");
    }

    #[test]
    fn steps_respect_h_max() {
        let p = StiffVanDerPol::test_set();
        let opts = SolverOptions {
            h_max: 0.01,
            ..SolverOptions::default().with_tolerances(1e-6, 1e-6)
        };
        let mut b = Bdf::new(2, &opts);
        let mut longest = 0.0f64;
        let res = run(&mut b, &p, &p.initial_state(), 2.0, |_, t0, t1, _| {
            longest = longest.max(t1 - t0)
        })
        .unwrap();
        assert!(
            longest <= 0.01 * (1.0 + 1e-12) && res.steps >= 200,
            "{longest}"
        );
        let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, 1e-6, 1e-6);
        assert!(e < 100.0, "{e}");
    }

    #[test]
    fn a_blow_up_is_an_error_not_a_panic() {
        // x' = x^2 from 1 is infinite at t = 1: the steps shrink into it until they underflow.
        let p = BlowUp { x0: 1.0 };
        let opts = SolverOptions::default().with_tolerances(1e-10, 1e-8);
        let mut b = Bdf::new(1, &opts);
        let mut reached = 0.0;
        let res = run(&mut b, &p, &p.initial_state(), 2.0, |_, _, t1, x| {
            reached = t1;
            assert!(x[0] >= 1.0 && x[0].is_finite());
        });
        match res {
            Err(StepFailure::StepSizeUnderflow { h, h_min, .. }) => {
                eprintln!("underflow at t = {reached}, h = {h:e}");
                assert!(h < h_min || 0.1 * h <= reached * f64::EPSILON);
                assert!((reached - p.blow_up_time()).abs() < 1e-3, "{reached}");
            }
            other => panic!("expected a step-size underflow, got {other:?}"),
        }
    }

    /// `f = NaN` in one component (a model evaluated outside its domain).
    #[test]
    fn a_nan_derivative_is_reported_as_such() {
        testing::reports_a_nan_derivative(&mut Bdf::new(2, &SolverOptions::default()));
    }

    #[test]
    fn a_nan_jacobian_is_reported_with_its_column() {
        testing::reports_a_nan_jacobian(&mut Bdf::new(2, &SolverOptions::default()));
    }

    #[test]
    fn newton_failure_shrinks_the_step() {
        let p = StiffRelaxation {
            lambda: 1e3,
            x0: 0.0,
        };
        let opts = SolverOptions::default().with_tolerances(1e-6, 1e-6);
        let mut b = Bdf::new(1, &opts);
        let mut x = p.initial_state();
        let acc = b.step(&ZeroJacobian(p), 0.0, &mut x, 0.1).unwrap();
        eprintln!(
            "wrong Jacobian: h 0.1 -> {:e} after {} rejections ({} Newton failures)",
            acc.h, acc.rejected, b.newton_failures
        );
        assert!(b.newton_failures > 0 && acc.rejected >= b.newton_failures);
        assert!(acc.h * p.lambda < 1.0, "h = {}", acc.h);
        // Accepted: its local error is about the tolerance (1e-6) or below.
        assert!((x[0] - p.exact(acc.h)[0]).abs() < 1e-5, "{x:?}");
        // With the true Jacobian the same step converges as given.
        let mut b = Bdf::new(1, &opts);
        let mut x = p.initial_state();
        let acc = b.step(&p, 0.0, &mut x, 0.1).unwrap();
        assert_eq!(b.newton_failures, 0, "{acc:?}");
    }

    #[test]
    fn a_singular_iteration_matrix_halves_the_step() {
        // x' = x with h = 1 at order 1: I - h J is exactly zero.
        let p = ExponentialDecay { k: -1.0, x0: 1.0 };
        let opts = SolverOptions::default().with_tolerances(1e-3, 1e-3);
        let mut b = Bdf::new(1, &opts);
        let mut x = p.initial_state();
        let acc = b.step(&p, 0.0, &mut x, 1.0).unwrap();
        assert!(b.newton_failures >= 1 && acc.h <= 0.5, "{acc:?}");
        assert!(
            (x[0] / p.exact(acc.h)[0] - 1.0).abs() < 1e-2,
            "{x:?} at {}",
            acc.h
        );
    }

    #[test]
    fn a_small_state_change_keeps_the_history() {
        // As the driver's quaternion renormalisation does: nudge every accepted state
        // by a tenth of the tolerance and report it.  The history is shifted, not
        // restarted: the order still rises and the answer keeps its accuracy.
        let p = HarmonicOscillator {
            omega: 1.0,
            q0: 1.0,
            u0: 0.3,
        };
        let rtol = 1e-7;
        let opts = SolverOptions::default().with_tolerances(rtol, rtol);
        let mut b = Bdf::new(2, &opts);
        let mut x = p.initial_state();
        let mut h = b.initial_step(&p, 0.0, &x, 5.0).unwrap();
        let mut t = 0.0;
        let mut highest = 0;
        while t < 5.0 {
            let h_try = h.min(5.0 - t);
            let acc = b.step(&p, t, &mut x, h_try).unwrap();
            t = if acc.h == h_try && h_try == 5.0 - t {
                5.0
            } else {
                t + acc.h
            };
            h = acc.h_next;
            highest = highest.max(b.order());
            x[0] += 0.1 * rtol * (1.0 + x[0].abs());
            b.state_changed();
        }
        let e = mixed_error(&x, &p.exact(5.0), rtol, rtol);
        eprintln!("nudged run: {b:?}, error {e:.2} tolerances");
        assert_eq!(b.restarts, 0);
        assert!(highest >= 4, "order {highest}");
        // The nudges sum to about 0.1 rtol per step over the run; measured 1.7.
        assert!(e < 50.0, "{e}");
    }

    #[test]
    fn a_jump_of_the_state_restarts_at_order_one() {
        let p = HarmonicOscillator {
            omega: 1.0,
            q0: 1.0,
            u0: 0.0,
        };
        let counted = Counted::new(&p);
        let opts = SolverOptions::default();
        let mut b = Bdf::new(2, &opts);
        let mut x = p.initial_state();
        let mut t = 0.0;
        let mut h = 0.001;
        for _ in 0..30 {
            let acc = b.step(&counted, t, &mut x, h).unwrap();
            t += acc.h;
            h = acc.h_next;
        }
        assert!(b.order() > 1);
        // Jump the state (as an event would) and continue from the new state.
        x[1] += 0.5;
        b.state_changed();
        let acc = b.step(&counted, t, &mut x, h).unwrap();
        assert_eq!((b.restarts, b.order()), (1, 1));
        let jumped = HarmonicOscillator {
            omega: 1.0,
            q0: p.exact(t)[0],
            u0: p.exact(t)[1] + 0.5,
        };
        let e = jumped.exact(acc.h);
        // (the state before the jump carries the run's error, about rtol)
        assert!(
            (x[0] - e[0]).abs() < 1e-5 && (x[1] - e[1]).abs() < 1e-5,
            "{x:?} vs {e:?}"
        );
    }
}
