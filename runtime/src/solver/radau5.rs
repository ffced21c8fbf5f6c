//! Adaptive Radau IIA of order 5 for stiff systems: Hairer & Wanner's RADAU5
//! (*Solving ODEs II*, IV.8).
//!
//! Why: it is L-stable (stiff components are damped at any step size), of order 5 at
//! the step ends and stiffly accurate; its stages are collocation points, so the
//! collocation polynomial is a free dense output (order 3 inside a step, the stage order).
//!
//! Newton on the stages is transformed by the eigenvectors of the Runge-Kutta matrix:
//! one real LU of `(gamma/h) I - J` and one complex LU of `((alpha + i beta)/h) I - J`,
//! kept while `h` and the Jacobian do; the Jacobian is kept while Newton converges fast.
//! As in RADAU5 the tolerances become `rtol' = 0.1 rtol^(2/3)`, `atol' = atol rtol'/rtol`
//! (the error estimate is only of order 3; the global error then comes out near `rtol`),
//! and Newton stops relative to them (`SolverOptions::newton_tol` is not used).
//! Newton failures, non-finite stage derivatives, stages the model refuses
//! ([`crate::ModelError::is_state_refusal`]) and singular matrices shrink the step
//! and retry (a step below `h_min` after a refusal names it, [`StepFailure::Refused`]);
//! an error or a non-finite `f` or Jacobian at the step's start is a hard error.  A step
//! allocates only when it factorises (nalgebra's LU takes its matrix by value).

use super::dopri5::AcceptedStep;
use super::{all_finite, check_derivative, underflow, SolverOptions};
use crate::error::StepFailure;
use crate::system::{finite_difference_jacobian, OdeSystem};
use nalgebra::{Complex, DMatrix, DVector, Dyn, LU};

// Nodes c1, c2 (c3 = 1) of the 3-stage Radau IIA method: the zeros of the Radau
// polynomial, (4 -+ sqrt 6) / 10.
const C1: f64 = 0.1550510257216822;
const C2: f64 = 0.6449489742783178;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
// Error estimate weights divided by gamma0 = 1/GAMMA: (-13 - 7 sqrt 6, -13 + 7 sqrt 6, -1) / 3.
const DD1: f64 = -10.048809399827414;
const DD2: f64 = 1.382142733160748;
const DD3: f64 = -1.0 / 3.0;
// Eigenvalues of A^-1: the real one and the complex pair alpha +- i beta.
const GAMMA: f64 = 3.637834252744496;
const ALPHA: f64 = 2.681082873627752;
const BETA: f64 = 3.0504301992474105;
// T^-1 A^-1 T = [[GAMMA, 0, 0], [0, ALPHA, -BETA], [0, BETA, ALPHA]] (Hairer & Wanner IV.8).
const T11: f64 = 0.09123239487089295;
const T12: f64 = -0.1412552950209542;
const T13: f64 = -0.030029194105147424;
const T21: f64 = 0.241717932707107;
const T22: f64 = 0.20412935229379994;
const T23: f64 = 0.3829421127572619;
const T31: f64 = 0.966048182615093;
// T32 = 1, T33 = 0.
const TI11: f64 = 4.325579890063155;
const TI12: f64 = 0.33919925181580984;
const TI13: f64 = 0.5417705399358749;
const TI21: f64 = -4.178718591551905;
const TI22: f64 = -0.32768282076106237;
const TI23: f64 = 0.47662355450055044;
const TI31: f64 = -0.5028726349457868;
const TI32: f64 = 2.571926949855605;
const TI33: f64 = -0.5960392048282249;

/// Newton's convergence rate below which the Jacobian is kept for the next step.
const THET: f64 = 1e-3;
/// The LUs are kept when the proposed step is within these factors of the current one.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Singular Newton matrices tolerated in one step before giving up.
const MAX_SINGULAR: usize = 5;

/// How one Newton solve ended.
enum Newton {
    Converged {
        iterations: usize,
    },
    /// Abandon this attempt and retry with `h * factor`; `diverged`: the iterates
    /// (or the stage derivatives) became non-finite.
    Retry {
        factor: f64,
        diverged: bool,
    },
}

/// Radau IIA (order 5) with its Newton workspace, LUs, dense output and counters.
pub struct Radau5 {
    n: usize,
    /// Transformed tolerances (see the module doc).
    atol: f64,
    rtol: f64,
    /// The user's tolerances (initial step heuristic).
    user_atol: f64,
    user_rtol: f64,
    h_min: f64,
    h_max: f64,
    safety: f64,
    min_factor: f64,
    max_factor: f64,
    nit: usize,
    fnewt: f64,

    jac: DMatrix<f64>,
    /// `jac` holds a Jacobian (possibly from an earlier step).
    jac_valid: bool,
    /// `jac` was evaluated at the state of the current step (Hairer's CALJAC).
    jac_fresh: bool,
    lu_real: Option<LU<f64, Dyn, Dyn>>,
    lu_complex: Option<LU<Complex<f64>, Dyn, Dyn>>,
    /// The step size the LUs were built for (with the current `jac`).
    lu_h: Option<f64>,

    /// `f(t_f0, x_f0)`, valid when `f0_valid`.
    f0: Vec<f64>,
    x_f0: Vec<f64>,
    t_f0: f64,
    f0_valid: bool,
    scal: Vec<f64>,
    /// Stage increments `Z_i = Y_i - x` and their transforms `W = T^-1 Z`.
    z: [Vec<f64>; 3],
    w: [Vec<f64>; 3],
    /// Stage derivatives, then their transforms.
    f: [Vec<f64>; 3],
    y_stage: Vec<f64>,
    rhs_real: DVector<f64>,
    rhs_complex: DVector<Complex<f64>>,
    err_v: DVector<f64>,
    f2: Vec<f64>,

    /// Dense output of the last accepted step: the new state and the divided differences
    /// of the collocation polynomial (Newton form in `s = (t - t_new) / h_old`).
    cont: [Vec<f64>; 4],
    /// A step has been accepted and `cont` describes it.
    have_poly: bool,
    t_old: f64,
    h_old: f64,

    /// Convergence-rate quantities carried between steps (Hairer's FACCON and THETA).
    faccon: f64,
    theta: f64,
    /// No step accepted yet (Hairer's FIRST).
    first: bool,
    /// Gustafsson's controller memory: last accepted step and its error.
    h_acc: f64,
    err_acc: f64,
    n_accepted: usize,
    /// Test hook: accept every attempt whatever its error estimate (fixed steps).
    accept_all: bool,

    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// LU factorisations (a real and a complex one count as one).
    pub factorizations: usize,
    /// Jacobians computed (analytic or finite-difference).
    pub jacobian_evaluations: usize,
    /// Of those, the ones computed by finite differences (no analytic Jacobian).
    pub fd_jacobians: usize,
    /// Attempts abandoned because Newton diverged, converged too slowly, or met a
    /// singular matrix or non-finite stage derivatives (each retried with a smaller step).
    pub newton_failures: usize,
    /// The model's refusal of a trial state in the current attempt, if any (the
    /// attempt is then retried shorter, see [`StepFailure::Refused`]).
    refused: Option<crate::ModelError>,
}

impl std::fmt::Debug for Radau5 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Radau5")
            .field("dim", &self.n)
            .field("newton_iterations", &self.newton_iterations)
            .field("factorizations", &self.factorizations)
            .field("jacobian_evaluations", &self.jacobian_evaluations)
            .field("fd_jacobians", &self.fd_jacobians)
            .field("newton_failures", &self.newton_failures)
            .finish_non_exhaustive()
    }
}

impl Radau5 {
    pub fn new(dim: usize, opts: &SolverOptions) -> Self {
        let z = || vec![0.0; dim];
        // Hairer's tolerance transformation (RADAU5 with its default exponent 2/3); a
        // purely absolute tolerance (rtol = 0) is transformed the same way.
        let rtol = 0.1 * opts.rtol.powf(2.0 / 3.0);
        let atol = if opts.rtol > 0.0 {
            opts.atol * rtol / opts.rtol
        } else {
            0.1 * opts.atol.powf(2.0 / 3.0)
        };
        let tolst = if rtol > 0.0 { rtol } else { atol };
        let fnewt = (10.0 * f64::EPSILON / tolst).max(0.03f64.min(tolst.sqrt()));
        Radau5 {
            n: dim,
            atol,
            rtol,
            user_atol: opts.atol,
            user_rtol: opts.rtol,
            h_min: opts.h_min,
            h_max: opts.h_max,
            safety: opts.safety,
            min_factor: opts.min_factor,
            max_factor: opts.max_factor,
            nit: opts.max_newton_iter.max(1),
            fnewt,
            jac: DMatrix::zeros(dim, dim),
            jac_valid: false,
            jac_fresh: false,
            lu_real: None,
            lu_complex: None,
            lu_h: None,
            f0: z(),
            x_f0: z(),
            t_f0: f64::NAN,
            f0_valid: false,
            scal: z(),
            z: [z(), z(), z()],
            w: [z(), z(), z()],
            f: [z(), z(), z()],
            y_stage: z(),
            rhs_real: DVector::zeros(dim),
            rhs_complex: DVector::from_element(dim, Complex::new(0.0, 0.0)),
            err_v: DVector::zeros(dim),
            f2: z(),
            cont: [z(), z(), z(), z()],
            have_poly: false,
            t_old: 0.0,
            h_old: 0.0,
            faccon: 1.0,
            theta: THET,
            first: true,
            h_acc: 0.0,
            err_acc: 0.0,
            n_accepted: 0,
            accept_all: false,
            newton_iterations: 0,
            factorizations: 0,
            jacobian_evaluations: 0,
            fd_jacobians: 0,
            newton_failures: 0,
            refused: None,
        }
    }

    /// Starting step as for dopri5 (Hairer's heuristic with the user's tolerances):
    /// an explicit Euler step of about the tolerance, checked against a second
    /// derivative estimate, with the exponent 1/4 of this method's error estimate.
    pub fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        let n = x0.len();
        self.eval_f0(system, t0, x0)?;
        let sc = |v: f64| self.user_atol + self.user_rtol * v.abs();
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
            self.y_stage[i] = x0[i] + h0 * self.f0[i];
        }
        if let Err(e) = system.rhs(t0 + h0, &self.y_stage, &mut self.f[0]) {
            return super::first_step_after(e, h0.max(self.h_min));
        }
        let d2 = rms(&mut (0..n).map(|i| (self.f[0][i] - self.f0[i]) / sc(x0[i]))) / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 || !dmax.is_finite() {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).powf(0.25)
        };
        // Never below h_min: a step refuses that, and an L-stable method starts safely
        // with any small step.
        Ok((100.0 * h0)
            .min(h1)
            .max(self.h_min)
            .min(span)
            .min(self.h_max))
    }

    /// The state was changed between steps by the caller: forget the cached `f(t, x)`.
    /// (The Jacobian and the Newton starting values are approximations that Newton's
    /// convergence monitor corrects; a change larger than the tolerance drops them too,
    /// see [`Radau5::step`].)
    pub fn state_changed(&mut self) {
        self.f0_valid = false;
    }

    /// `f(t, x)` into `f0` (and the cache key), checked for finiteness.
    fn eval_f0(&mut self, system: &dyn OdeSystem, t: f64, x: &[f64]) -> Result<(), StepFailure> {
        self.f0_valid = false;
        system.rhs(t, x, &mut self.f0)?;
        // No step size can help a non-finite derivative at the state itself.
        check_derivative(system, t, x, &self.f0)?;
        self.x_f0.copy_from_slice(x);
        self.t_f0 = t;
        self.f0_valid = true;
        Ok(())
    }

    /// Take one accepted step from `(t, x)`, trying `h` first and shrinking it on
    /// rejection (error estimate too large, or Newton failed).  On success `x` holds
    /// the state at `t + returned.h`.
    pub fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        let n = self.n;
        let cached = self.f0_valid && self.t_f0 == t && self.x_f0.as_slice() == &x[..];
        if !cached {
            // Does this step continue the last accepted one (its polynomial and
            // Jacobian still describe the solution here)?
            let t_end = self.t_old + self.h_old;
            let mut continues =
                self.have_poly && (t - t_end).abs() <= 1e-9 * self.h_old.abs().max(t_end.abs());
            if continues {
                let mut s = 0.0;
                for i in 0..n {
                    let d = (x[i] - self.cont[0][i]) / (self.atol + self.rtol * x[i].abs());
                    s += d * d;
                }
                continues = (s / n.max(1) as f64).sqrt() <= 1.0;
            }
            if !continues {
                self.have_poly = false;
                self.jac_valid = false;
                self.lu_h = None;
            }
            self.eval_f0(system, t, x)?;
        }
        for i in 0..n {
            self.scal[i] = self.atol + self.rtol * x[i].abs();
        }
        self.jac_fresh = false;
        let mut h = h.min(self.h_max);
        let mut rejected = 0usize;
        let mut singular = 0usize;
        // Error estimate of the last failed attempt: NaN if there was none, infinite if
        // the attempt gave non-finite values.
        let mut last_error = f64::NAN;
        self.refused = None;
        loop {
            if h.is_nan() || h < self.h_min || 0.1 * h <= t.abs() * f64::EPSILON {
                return Err(underflow(h, self.h_min, last_error, x, self.refused.take()));
            }
            if !self.jac_valid {
                self.compute_jacobian(system, t, x)?;
            }
            if self.lu_h != Some(h) && !self.factorize(h) {
                singular += 1;
                if singular >= MAX_SINGULAR {
                    return Err(StepFailure::SingularNewtonMatrix);
                }
                self.newton_failures += 1;
                rejected += 1;
                last_error = f64::NAN;
                h *= 0.5;
                // A Jacobian from an earlier step may be what makes it singular.
                if !self.jac_fresh {
                    self.jac_valid = false;
                }
                continue;
            }
            self.starting_values(h);
            self.refused = None;
            let newt = match self.newton(system, t, x, h)? {
                Newton::Converged { iterations } => iterations,
                Newton::Retry { factor, diverged } => {
                    self.newton_failures += 1;
                    rejected += 1;
                    last_error = if diverged { f64::INFINITY } else { f64::NAN };
                    h *= factor;
                    if !self.jac_fresh {
                        self.jac_valid = false;
                    }
                    continue;
                }
            };
            let err = self.error_estimate(system, t, x, h, self.first || rejected > 0)?;
            // Fewer Newton iterations, larger steps (Hairer's FAC).
            let nit2 = 2 * self.nit;
            let fac = self
                .safety
                .min(self.safety * (1 + nit2) as f64 / (newt + nit2) as f64);
            let (qmin, qmax) = (1.0 / self.max_factor, 1.0 / self.min_factor);
            // quot = h / h_new.
            let mut quot = if err.is_finite() {
                (err.powf(0.25) / fac).clamp(qmin, qmax)
            } else {
                qmax
            };
            if err < 1.0 || self.accept_all {
                self.first = false;
                self.n_accepted += 1;
                if self.n_accepted > 1 {
                    // Gustafsson's predictive controller.
                    let gus =
                        (self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / self.safety;
                    quot = quot.max(gus.clamp(qmin, qmax));
                }
                self.h_acc = h;
                self.err_acc = err.max(1e-2);
                self.accept(t, x, h);
                let mut h_new = (h / quot).min(self.h_max);
                if rejected > 0 {
                    h_new = h_new.min(h);
                }
                // Fast convergence: keep the Jacobian; and the LUs as well when the step
                // would barely change.
                let qt = h_new / h;
                if self.theta <= THET && (QUOT1..=QUOT2).contains(&qt) {
                    h_new = h;
                } else if self.theta > THET {
                    self.jac_valid = false;
                }
                self.jac_fresh = false;
                return Ok(AcceptedStep {
                    h,
                    h_next: h_new,
                    rejected,
                    error: err,
                });
            }
            rejected += 1;
            last_error = err;
            h = if self.first { 0.1 * h } else { h / quot };
            if !self.jac_fresh {
                self.jac_valid = false;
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
        self.lu_h = None;
        if let Err(e) = super::check_jacobian(system, t, x, &self.jac) {
            self.jac_valid = false;
            return Err(e);
        }
        self.jac_valid = true;
        self.jac_fresh = true;
        Ok(())
    }

    /// LUs of `(GAMMA/h) I - J` and `((ALPHA + i BETA)/h) I - J`; `false` if singular.
    fn factorize(&mut self, h: f64) -> bool {
        let n = self.n;
        let fac1 = GAMMA / h;
        let shift = Complex::new(ALPHA / h, BETA / h);
        let jac = &self.jac;
        let e1 = DMatrix::from_fn(n, n, |i, j| if i == j { fac1 } else { 0.0 } - jac[(i, j)]);
        let e2 = DMatrix::from_fn(n, n, |i, j| {
            let d = if i == j {
                shift
            } else {
                Complex::new(0.0, 0.0)
            };
            d - Complex::new(jac[(i, j)], 0.0)
        });
        self.factorizations += 1;
        let (lu1, lu2) = (e1.lu(), e2.lu());
        let ok = lu1.is_invertible() && lu2.is_invertible();
        self.lu_real = Some(lu1);
        self.lu_complex = Some(lu2);
        self.lu_h = if ok { Some(h) } else { None };
        ok
    }

    /// Newton's starting values: zero on the first step, else the last step's
    /// collocation polynomial extrapolated to the new stage times.
    fn starting_values(&mut self, h: f64) {
        let n = self.n;
        if !self.have_poly {
            for k in 0..3 {
                self.z[k].fill(0.0);
                self.w[k].fill(0.0);
            }
            return;
        }
        let r = h / self.h_old;
        let [_, d1, d2, d3] = &self.cont;
        let [z1, z2, z3] = &mut self.z;
        let [w1, w2, w3] = &mut self.w;
        let (s1, s2, s3) = (C1 * r, C2 * r, r);
        for i in 0..n {
            // u(s) - u(0) of the old polynomial, s measured from the old step's end.
            let p = |s: f64| s * (d1[i] + (s - C2M1) * (d2[i] + (s - C1M1) * d3[i]));
            let (a1, a2, a3) = (p(s1), p(s2), p(s3));
            z1[i] = a1;
            z2[i] = a2;
            z3[i] = a3;
            w1[i] = TI11 * a1 + TI12 * a2 + TI13 * a3;
            w2[i] = TI21 * a1 + TI22 * a2 + TI23 * a3;
            w3[i] = TI31 * a1 + TI32 * a2 + TI33 * a3;
        }
    }

    /// The simplified Newton iteration for the stages, in the transformed variables
    /// `W = T^-1 Z` (Hairer & Wanner IV.8, with the convergence monitor of RADAU5).
    fn newton(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<Newton, StepFailure> {
        let n = self.n;
        let nit = self.nit;
        let fac1 = GAMMA / h;
        let (alphn, betan) = (ALPHA / h, BETA / h);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let mut dynold = 0.0;
        let mut thqold = 0.0;
        let mut newt = 0usize;
        let retry = |factor: f64| {
            Ok(Newton::Retry {
                factor,
                diverged: false,
            })
        };
        let diverged = || {
            Ok(Newton::Retry {
                factor: 0.5,
                diverged: true,
            })
        };
        loop {
            if newt >= nit {
                return retry(0.5);
            }
            // Stage derivatives F(x + Z_i).
            let cs = [C1, C2, 1.0];
            for k in 0..3 {
                for i in 0..n {
                    self.y_stage[i] = x[i] + self.z[k][i];
                }
                if let Err(e) = system.rhs(t + cs[k] * h, &self.y_stage, &mut self.f[k]) {
                    // a refused stage: retried shorter, as a diverged iteration
                    self.refused = Some(StepFailure::from(e).refusal()?);
                    return diverged();
                }
                if !all_finite(&self.f[k]) {
                    return diverged();
                }
            }
            // Right-hand sides of the two transformed systems.
            {
                let [f1, f2, f3] = &self.f;
                let [w1, w2, w3] = &self.w;
                for i in 0..n {
                    let (a1, a2, a3) = (f1[i], f2[i], f3[i]);
                    let g1 = TI11 * a1 + TI12 * a2 + TI13 * a3;
                    let g2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                    let g3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                    self.rhs_real[i] = g1 - fac1 * w1[i];
                    self.rhs_complex[i] = Complex::new(
                        g2 - alphn * w2[i] + betan * w3[i],
                        g3 - betan * w2[i] - alphn * w3[i],
                    );
                }
            }
            let lu1 = self.lu_real.as_ref().expect("factorised before Newton");
            let lu2 = self.lu_complex.as_ref().expect("factorised before Newton");
            if !lu1.solve_mut(&mut self.rhs_real) || !lu2.solve_mut(&mut self.rhs_complex) {
                return diverged();
            }
            newt += 1;
            self.newton_iterations += 1;
            let mut sum = 0.0;
            for i in 0..n {
                let s = self.scal[i];
                let c = self.rhs_complex[i];
                sum += (self.rhs_real[i] / s).powi(2) + (c.re / s).powi(2) + (c.im / s).powi(2);
            }
            let dyno = (sum / (3 * n.max(1)) as f64).sqrt();
            if !dyno.is_finite() {
                return diverged();
            }
            // Convergence rate; give up early when the remaining iterations cannot
            // reach the tolerance.
            if newt > 1 && newt < nit {
                let thq = dyno / dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let left = (nit - 1 - newt) as f64;
                    let dyth = self.faccon * dyno * self.theta.powf(left) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        return retry(0.8 * qnewt.powf(-1.0 / (4.0 + left)));
                    }
                } else {
                    return retry(0.5);
                }
            }
            dynold = dyno.max(f64::EPSILON);
            let [z1, z2, z3] = &mut self.z;
            let [w1, w2, w3] = &mut self.w;
            for i in 0..n {
                w1[i] += self.rhs_real[i];
                w2[i] += self.rhs_complex[i].re;
                w3[i] += self.rhs_complex[i].im;
                z1[i] = T11 * w1[i] + T12 * w2[i] + T13 * w3[i];
                z2[i] = T21 * w1[i] + T22 * w2[i] + T23 * w3[i];
                z3[i] = T31 * w1[i] + w2[i];
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(Newton::Converged { iterations: newt });
            }
        }
    }

    /// Scaled RMS of `((GAMMA/h) I - J)^-1 (f(t, x) + sum_i DD_i Z_i / h)`; when that is
    /// `>= 1` on a first or already rejected step, it is recomputed once with `f` at
    /// `x + estimate` (Hairer's remedy for the estimate's poor behaviour on stiff
    /// components).  Non-finite: infinite.
    fn error_estimate(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
        h: f64,
        second_try: bool,
    ) -> Result<f64, StepFailure> {
        let n = self.n;
        {
            let [z1, z2, z3] = &self.z;
            for i in 0..n {
                self.f2[i] = (DD1 * z1[i] + DD2 * z2[i] + DD3 * z3[i]) / h;
                self.err_v[i] = self.f2[i] + self.f0[i];
            }
        }
        let mut err = self.solve_error();
        if err >= 1.0 && second_try {
            for i in 0..n {
                self.y_stage[i] = x[i] + self.err_v[i];
            }
            if let Err(e) = system.rhs(t, &self.y_stage, &mut self.f[0]) {
                self.refused = Some(StepFailure::from(e).refusal()?);
                return Ok(f64::INFINITY);
            }
            if !all_finite(&self.f[0]) {
                return Ok(f64::INFINITY);
            }
            for i in 0..n {
                self.err_v[i] = self.f[0][i] + self.f2[i];
            }
            err = self.solve_error();
        }
        Ok(err)
    }

    /// Solve the real system for `err_v` in place and return its scaled RMS.
    fn solve_error(&mut self) -> f64 {
        let lu1 = self
            .lu_real
            .as_ref()
            .expect("factorised before the estimate");
        if !lu1.solve_mut(&mut self.err_v) {
            return f64::INFINITY;
        }
        let mut sum = 0.0;
        for i in 0..self.n {
            sum += (self.err_v[i] / self.scal[i]).powi(2);
        }
        let err = (sum / self.n.max(1) as f64).sqrt().max(1e-10);
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
    }

    /// Move to the new state `x + Z_3` and store the collocation polynomial.
    fn accept(&mut self, t: f64, x: &mut [f64], h: f64) {
        let [z1, z2, z3] = &self.z;
        let [c0, c1, c2, c3] = &mut self.cont;
        for i in 0..self.n {
            x[i] += z3[i];
            // Divided differences of u(s) at s = 0, c2 - 1, c1 - 1, -1 (u(-1) = old x).
            let d01 = (z2[i] - z3[i]) / C2M1;
            let d12 = (z1[i] - z2[i]) / C1MC2;
            let d23 = z1[i] / C1;
            let d012 = (d12 - d01) / C1M1;
            let d123 = (d12 - d23) / C2;
            c0[i] = x[i];
            c1[i] = d01;
            c2[i] = d012;
            c3[i] = d012 - d123;
        }
        self.have_poly = true;
        self.t_old = t;
        self.h_old = h;
        // f at the new state is evaluated at the start of the next step (the caller may
        // project the state first).
        self.f0_valid = false;
    }

    /// The collocation polynomial of the last accepted step `[t_old, t_old + h_old]`
    /// at `t` (order 3 inside the step, exact at its ends up to Newton's tolerance).
    pub fn dense_output(&self, t: f64, out: &mut [f64]) {
        debug_assert!(
            self.h_old > 0.0,
            "dense output before the first accepted step"
        );
        let s = (t - self.t_old) / self.h_old - 1.0;
        let [c0, c1, c2, c3] = &self.cont;
        for i in 0..out.len() {
            out[i] = c0[i] + s * (c1[i] + (s - C2M1) * (c2[i] + (s - C1M1) * c3[i]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::testing::{self, mixed_error, run};
    use crate::solver::Dopri5;
    use crate::system::{jacobian_mismatch, Counted};
    use crate::test_problems::{
        ActivatedOscillator, ExponentialDecay, HarmonicOscillator, NoJacobian, Robertson,
        StiffRelaxation, StiffVanDerPol, ZeroJacobian,
    };

    /// The Radau IIA matrix from its closed form (Hairer & Wanner IV.5, Table 5.6).
    fn radau_matrix() -> DMatrix<f64> {
        let s6 = 6f64.sqrt();
        DMatrix::from_row_slice(
            3,
            3,
            &[
                (88.0 - 7.0 * s6) / 360.0,
                (296.0 - 169.0 * s6) / 1800.0,
                (-2.0 + 3.0 * s6) / 225.0,
                (296.0 + 169.0 * s6) / 1800.0,
                (88.0 + 7.0 * s6) / 360.0,
                (-2.0 - 3.0 * s6) / 225.0,
                (16.0 - s6) / 36.0,
                (16.0 + s6) / 36.0,
                1.0 / 9.0,
            ],
        )
    }

    #[test]
    fn transformation_diagonalises_the_inverse_radau_matrix() {
        let s6 = 6f64.sqrt();
        assert!((C1 - (4.0 - s6) / 10.0).abs() < 1e-16);
        assert!((C2 - (4.0 + s6) / 10.0).abs() < 1e-16);
        let a = radau_matrix();
        // The rows of A integrate the collocation basis exactly: sum_j a_ij c_j^k = c_i^(k+1) / (k+1).
        let c = [C1, C2, 1.0];
        for i in 0..3 {
            for k in 0..3 {
                let s: f64 = (0..3).map(|j| a[(i, j)] * c[j].powi(k)).sum();
                assert!((s - c[i].powi(k + 1) / (k + 1) as f64).abs() < 1e-15);
            }
        }
        let ainv = a.clone().try_inverse().unwrap();
        let t = DMatrix::from_row_slice(3, 3, &[T11, T12, T13, T21, T22, T23, T31, 1.0, 0.0]);
        let ti = DMatrix::from_row_slice(
            3,
            3,
            &[TI11, TI12, TI13, TI21, TI22, TI23, TI31, TI32, TI33],
        );
        let id = &t * &ti - DMatrix::<f64>::identity(3, 3);
        assert!(id.amax() < 1e-14, "T T^-1 - I = {id}");
        let lambda = &ti * &ainv * &t;
        let expected = DMatrix::from_row_slice(
            3,
            3,
            &[GAMMA, 0.0, 0.0, 0.0, ALPHA, -BETA, 0.0, BETA, ALPHA],
        );
        let d = &lambda - &expected;
        assert!(d.amax() < 1e-13, "T^-1 A^-1 T = {lambda}");
        // And the eigenvalues are those of A^-1: det(A^-1 - mu I) = 0.
        for mu in [Complex::new(GAMMA, 0.0), Complex::new(ALPHA, BETA)] {
            let m = ainv.map(|v| Complex::new(v, 0.0)) - DMatrix::identity(3, 3) * mu;
            assert!(m.determinant().norm() < 1e-12);
        }
    }

    #[test]
    fn error_weights_are_the_embedded_order_three_formula() {
        // y_hat = x + h (gamma0 f(x) + sum_i b_hat_i f(Y_i)) is of order 3 when it
        // integrates 1, t, t^2 exactly on [0, 1] (nodes 0, c1, c2, 1); with
        // h f(Y) = A^-1 Z the estimate is y_hat - y = gamma0 h f(x) + e^T Z,
        // e = (b_hat - b)^T A^-1, and RADAU5 uses DD = e / gamma0.
        let gamma0 = 1.0 / GAMMA;
        let c = [C1, C2, 1.0];
        let v = DMatrix::from_fn(3, 3, |k, i| c[i].powi(k as i32));
        let rhs = DVector::from_vec(vec![1.0 - gamma0, 0.5, 1.0 / 3.0]);
        let b_hat = v.lu().solve(&rhs).unwrap();
        let a = radau_matrix();
        let b = a.row(2).transpose();
        let e = (b_hat - b).transpose() * a.try_inverse().unwrap();
        for (got, want) in (e / gamma0).iter().zip([DD1, DD2, DD3]) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn the_new_test_problems_have_correct_jacobians() {
        for x in [[1.0, 0.0, 0.0], [0.7, 9e-6, 0.29], [2e-8, 8e-14, 1.0]] {
            let m = jacobian_mismatch(&Robertson, 0.0, &x).unwrap().unwrap();
            assert!(m < 1e-6, "Robertson at {x:?}: {m:e}");
        }
        for x in [[2.0, -0.66], [1.7, -0.89], [-1.0, 3.0]] {
            let m = jacobian_mismatch(&StiffVanDerPol::hairer(), 0.0, &x)
                .unwrap()
                .unwrap();
            assert!(m < 1e-6, "Van der Pol at {x:?}: {m:e}");
        }
    }

    /// Fixed steps of size `h` (every attempt accepted) over `[0, t_end]`; the
    /// largest error against `exact` at `t_end`.
    fn fixed_step_error(
        system: &dyn OdeSystem,
        x0: &[f64],
        exact: &[f64],
        t_end: f64,
        steps: usize,
    ) -> f64 {
        // Tight tolerances: Newton converges to far below the truncation error.
        let opts = SolverOptions::default().with_tolerances(1e-14, 1e-14);
        let mut r = Radau5::new(x0.len(), &opts);
        r.accept_all = true;
        let h = t_end / steps as f64;
        let mut x = x0.to_vec();
        for k in 0..steps {
            let acc = r.step(system, k as f64 * h, &mut x, h).unwrap();
            assert_eq!(
                (acc.h, acc.rejected),
                (h, 0),
                "step {k} was not taken as given"
            );
        }
        x.iter()
            .zip(exact)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn converges_with_order_five_at_fixed_steps() {
        let p = ActivatedOscillator {
            tau: 0.5,
            q0: 0.2,
            u0: -0.3,
            a0: 0.0,
        };
        let t_end = 4.0;
        let exact = p.exact(t_end);
        let errors: Vec<f64> = [10, 20, 40]
            .iter()
            .map(|&m| fixed_step_error(&p, &p.initial_state(), &exact, t_end, m))
            .collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        eprintln!("fixed-step errors {errors:?}, observed orders {orders:?}");
        for &o in &orders {
            assert!(o >= 4.5, "observed order {o} (errors {errors:?})");
        }
    }

    #[test]
    fn stiff_fixed_steps_show_the_stage_order_reduction() {
        // On a stiff problem (h lambda >> 1) Radau IIA's order drops towards its stage
        // order plus one (Hairer & Wanner VI.7 / Prothero-Robinson): the classical 5
        // needs h lambda << 1.  Informative, with a loose floor: the method must stay
        // convergent and L-stable.
        let p = StiffRelaxation {
            lambda: 1e6,
            x0: 1.0,
        };
        let t_end = 2.0;
        let exact = p.exact(t_end);
        let errors: Vec<f64> = [10, 20, 40]
            .iter()
            .map(|&m| fixed_step_error(&p, &p.initial_state(), &exact, t_end, m))
            .collect();
        let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
        eprintln!("stiff fixed-step errors {errors:?}, observed orders {orders:?}");
        assert!(errors.iter().all(|&e| e < 1e-6), "{errors:?}");
        for &o in &orders {
            assert!(o >= 2.5, "observed order {o} (errors {errors:?})");
        }
    }

    #[test]
    fn dense_output_is_the_collocation_polynomial() {
        // One step: the interpolant's local error is O(h^4) (stage order 3) and it
        // passes through the step's end points.
        let p = HarmonicOscillator {
            omega: 1.0,
            q0: 1.0,
            u0: 0.3,
        };
        let dense_error = |h: f64| {
            let opts = SolverOptions::default().with_tolerances(1e-14, 1e-14);
            let mut r = Radau5::new(2, &opts);
            r.accept_all = true;
            let mut x = p.initial_state();
            r.step(&p, 0.0, &mut x, h).unwrap();
            let mut out = [0.0; 2];
            r.dense_output(0.0, &mut out);
            assert!((out[0] - 1.0).abs() < 1e-14 && (out[1] - 0.3).abs() < 1e-14);
            r.dense_output(h, &mut out);
            assert_eq!(out.to_vec(), x);
            let mut worst = 0.0f64;
            for i in 1..10 {
                let t = h * i as f64 / 10.0;
                r.dense_output(t, &mut out);
                let e = p.exact(t);
                worst = worst.max((out[0] - e[0]).abs()).max((out[1] - e[1]).abs());
            }
            worst
        };
        let (e1, e2) = (dense_error(0.4), dense_error(0.2));
        let order = (e1 / e2).log2();
        eprintln!("dense output one-step errors {e1:e}, {e2:e}: local order {order}");
        assert!(
            order > 3.7,
            "local dense-output order {order} ({e1:e}, {e2:e})"
        );
    }

    #[test]
    fn dense_output_follows_the_exact_solution_along_a_run() {
        // The step ends carry the order-5 solution, within a few user tolerances.  The
        // interpolant has the stage order 3 (local error O(h^4)), the same order as the
        // error estimate, so inside a step it is accurate to the tolerance the estimate
        // is held to: the transformed rtol' = 0.1 rtol^(2/3), not the user's rtol
        // (measured: about 0.3 rtol' at every rtol).
        let p = ActivatedOscillator {
            tau: 0.2,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        for rtol in [1e-5, 1e-7, 1e-9] {
            let opts = SolverOptions::default().with_tolerances(rtol, rtol);
            let mut r = Radau5::new(3, &opts);
            let (atol_t, rtol_t) = (r.atol, r.rtol);
            let mut worst_mid = 0.0f64;
            let mut worst_end = 0.0f64;
            let mut out = [0.0; 3];
            let res = run(&mut r, &p, &p.initial_state(), 10.0, |s, t0, t1, x| {
                for k in 1..8 {
                    let t = t0 + (t1 - t0) * k as f64 / 8.0;
                    s.dense_output(t, &mut out);
                    worst_mid = worst_mid.max(mixed_error(&out, &p.exact(t), atol_t, rtol_t));
                }
                worst_end = worst_end.max(mixed_error(x, &p.exact(t1), rtol, rtol));
            })
            .unwrap();
            eprintln!(
                "rtol {rtol:e}: {} steps, error at step ends {worst_end:.3} rtol, \
                 inside steps {worst_mid:.3} rtol' (rtol' = {rtol_t:.2e})",
                res.steps
            );
            assert!(
                worst_end < 10.0,
                "rtol {rtol:e}: step ends {worst_end} rtol"
            );
            assert!(worst_mid < 10.0, "rtol {rtol:e}: inside {worst_mid} rtol'");
        }
    }

    #[test]
    fn robertson_matches_the_published_reference_values() {
        for rtol in [1e-6, 1e-7, 1e-8] {
            // y2 is about 1e-5 up to t = 40 and 1e-13 at t = 1e11; atol must stay below.
            for (t_end, reference, atol) in [
                (40.0, Robertson::REFERENCE_T40, 1e-12),
                (1e11, Robertson::REFERENCE_T1E11, 1e-20),
            ] {
                let opts = SolverOptions::default().with_tolerances(atol, rtol);
                let mut r = Radau5::new(3, &opts);
                let res = run(
                    &mut r,
                    &Robertson,
                    &Robertson.initial_state(),
                    t_end,
                    |_, _, _, _| {},
                )
                .unwrap();
                let e = mixed_error(&res.x, &reference, atol, rtol);
                let rel: Vec<f64> = res
                    .x
                    .iter()
                    .zip(&reference)
                    .map(|(a, b)| ((a - b) / b).abs())
                    .collect();
                eprintln!(
                    "Robertson to {t_end:e}, rtol {rtol:e}: error/tol {e:.3}, relative {rel:?}, \
                     {} steps ({} rejected), {} RHS, {} Jacobians, {} LUs, {} Newton its",
                    res.steps,
                    res.rejected,
                    res.rhs_calls,
                    r.jacobian_evaluations,
                    r.factorizations,
                    r.newton_iterations
                );
                assert!(
                    e < 10.0,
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
            let mut r = Radau5::new(2, &opts);
            let res = run(&mut r, &p, &p.initial_state(), 2.0, |_, _, _, _| {}).unwrap();
            let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, rtol, rtol);
            eprintln!(
                "Van der Pol (2, 0) at rtol {rtol:e}: error/tol {e:.3}, {} steps ({} rejected), {} RHS",
                res.steps, res.rejected, res.rhs_calls
            );
            assert!(e < 10.0, "rtol {rtol:e}: {:?}", res.x);
        }
    }

    #[test]
    fn far_fewer_rhs_calls_than_dopri5_on_stiff_problems() {
        let vdp = StiffVanDerPol::hairer();
        let rtol = 1e-6;
        let opts = SolverOptions::default().with_tolerances(rtol, rtol);
        let radau = run(
            &mut Radau5::new(2, &opts),
            &vdp,
            &vdp.initial_state(),
            2.0,
            |_, _, _, _| {},
        )
        .unwrap();
        let dopri = run(
            &mut Dopri5::new(2, &opts),
            &vdp,
            &vdp.initial_state(),
            2.0,
            |_, _, _, _| {},
        )
        .unwrap();
        let gap = mixed_error(&radau.x, &dopri.x, rtol, rtol);
        eprintln!(
            "Van der Pol (2, -0.66), rtol = atol = {rtol:e}: radau5 {} RHS / {} steps, dopri5 {} RHS / {} steps; \
             the two end states differ by {gap:.3} tolerances",
            radau.rhs_calls, radau.steps, dopri.rhs_calls, dopri.steps
        );
        assert!(
            dopri.rhs_calls >= 10 * radau.rhs_calls,
            "radau5 {} vs dopri5 {} RHS calls",
            radau.rhs_calls,
            dopri.rhs_calls
        );
        // Both solved the same problem (no reference value for this initial state).
        assert!(gap < 20.0, "radau5 {:?} vs dopri5 {:?}", radau.x, dopri.x);

        let opts = SolverOptions::default().with_tolerances(1e-12, rtol);
        let x0 = Robertson.initial_state();
        let radau = run(
            &mut Radau5::new(3, &opts),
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
            "Robertson to 40, rtol {rtol:e}, atol 1e-12: radau5 {} RHS / {} steps (error/tol {:.3}), \
             dopri5 {} RHS / {} steps (error/tol {:.3})",
            radau.rhs_calls,
            radau.steps,
            mixed_error(&radau.x, &Robertson::REFERENCE_T40, 1e-12, rtol),
            dopri.rhs_calls,
            dopri.steps,
            mixed_error(&dopri.x, &Robertson::REFERENCE_T40, 1e-12, rtol),
        );
        assert!(dopri.rhs_calls >= 10 * radau.rhs_calls);
    }

    #[test]
    fn steps_respect_h_max() {
        let p = StiffVanDerPol::test_set();
        let opts = SolverOptions {
            h_max: 0.01,
            ..SolverOptions::default().with_tolerances(1e-6, 1e-6)
        };
        let mut r = Radau5::new(2, &opts);
        let mut longest = 0.0f64;
        let res = run(&mut r, &p, &p.initial_state(), 2.0, |_, t0, t1, _| {
            longest = longest.max(t1 - t0)
        })
        .unwrap();
        assert!(
            longest <= 0.01 * (1.0 + 1e-12) && res.steps >= 200,
            "{longest}"
        );
        let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, 1e-6, 1e-6);
        assert!(e < 10.0, "{e}");
    }

    #[test]
    fn jacobian_is_kept_while_newton_converges_fast() {
        // Linear with a constant Jacobian: Newton is exact after one iteration, so
        // the first Jacobian serves the whole run unless a step is rejected.
        let p = ActivatedOscillator {
            tau: 1e-3,
            q0: 1.0,
            u0: 0.0,
            a0: 0.0,
        };
        let opts = SolverOptions::default().with_tolerances(1e-8, 1e-8);
        let mut r = Radau5::new(3, &opts);
        let res = run(&mut r, &p, &p.initial_state(), 20.0, |_, _, _, _| {}).unwrap();
        eprintln!(
            "{} steps, {} rejected, {} Jacobians, {} LUs, {} Newton iterations",
            res.steps, res.rejected, r.jacobian_evaluations, r.factorizations, r.newton_iterations
        );
        assert!(r.jacobian_evaluations <= 1 + res.rejected);
        assert!(r.factorizations < res.steps + res.rejected);
        assert!(mixed_error(&res.x, &p.exact(20.0), 1e-8, 1e-8) < 10.0);
    }

    #[test]
    fn finite_difference_jacobian_without_an_analytic_one() {
        let p = StiffVanDerPol::test_set();
        let opts = SolverOptions::default().with_tolerances(1e-7, 1e-7);
        let mut r = Radau5::new(2, &opts);
        let res = run(
            &mut r,
            &NoJacobian(p),
            &p.initial_state(),
            2.0,
            |_, _, _, _| {},
        )
        .unwrap();
        assert!(r.fd_jacobians > 0 && r.fd_jacobians == r.jacobian_evaluations);
        let e = mixed_error(&res.x, &StiffVanDerPol::REFERENCE_T2, 1e-7, 1e-7);
        assert!(e < 10.0, "{e}");
    }

    /// `f = NaN` everywhere (a model evaluated outside its domain).
    #[test]
    fn a_nan_derivative_is_reported_as_such() {
        testing::reports_a_nan_derivative(&mut Radau5::new(2, &SolverOptions::default()));
    }

    #[test]
    fn a_nan_jacobian_is_reported_with_its_column() {
        testing::reports_a_nan_jacobian(&mut Radau5::new(2, &SolverOptions::default()));
    }

    #[test]
    fn newton_failure_shrinks_the_step() {
        let p = StiffRelaxation {
            lambda: 1e3,
            x0: 0.0,
        };
        let opts = SolverOptions::default().with_tolerances(1e-6, 1e-6);
        let mut r = Radau5::new(1, &opts);
        let mut x = p.initial_state();
        let acc = r.step(&ZeroJacobian(p), 0.0, &mut x, 0.1).unwrap();
        eprintln!(
            "wrong Jacobian: h 0.1 -> {:e} after {} rejections ({} Newton failures)",
            acc.h, acc.rejected, r.newton_failures
        );
        assert!(r.newton_failures > 0 && acc.rejected >= r.newton_failures);
        assert!(acc.h * p.lambda < 1.0, "h = {}", acc.h);
        assert!((x[0] - p.exact(acc.h)[0]).abs() < 1e-6);
        // With the true Jacobian the same step converges as given.
        let mut r = Radau5::new(1, &opts);
        let mut x = p.initial_state();
        let acc = r.step(&p, 0.0, &mut x, 0.1).unwrap();
        assert_eq!(r.newton_failures, 0, "{acc:?}");
    }

    #[test]
    fn a_singular_newton_matrix_halves_the_step() {
        // x' = GAMMA x with h = 1: (GAMMA/h) I - J is exactly zero.
        let p = ExponentialDecay { k: -GAMMA, x0: 1.0 };
        let opts = SolverOptions::default().with_tolerances(1e-3, 1e-3);
        let mut r = Radau5::new(1, &opts);
        let mut x = p.initial_state();
        let acc = r.step(&p, 0.0, &mut x, 1.0).unwrap();
        assert!(r.newton_failures >= 1 && acc.h <= 0.5, "{acc:?}");
        assert!((x[0] / p.exact(acc.h)[0] - 1.0).abs() < 1e-3);
    }

    #[test]
    fn step_size_underflow_is_reported() {
        // h_min above what the wrong-Jacobian iteration needs.
        let p = StiffRelaxation {
            lambda: 1e3,
            x0: 0.0,
        };
        let opts = SolverOptions {
            h_min: 1e-2,
            ..SolverOptions::default()
        };
        let mut r = Radau5::new(1, &opts);
        let mut x = p.initial_state();
        match r.step(&ZeroJacobian(p), 0.0, &mut x, 0.1) {
            Err(StepFailure::StepSizeUnderflow { h, h_min, .. }) => {
                assert!(h < h_min && h_min == 1e-2)
            }
            other => panic!("expected an underflow, got {other:?}"),
        }
    }

    #[test]
    fn a_changed_state_is_evaluated_afresh() {
        let p = HarmonicOscillator {
            omega: 1.0,
            q0: 1.0,
            u0: 0.0,
        };
        let counted = Counted::new(&p);
        let opts = SolverOptions::default();
        let mut r = Radau5::new(2, &opts);
        let mut x = p.initial_state();
        let acc = r.step(&counted, 0.0, &mut x, 0.01).unwrap();
        // Jump the state (as an event would) and continue: the step starts from the
        // new state, not from the cached derivative or polynomial of the old one.
        x[1] += 0.5;
        r.state_changed();
        let t1 = acc.h;
        let acc2 = r.step(&counted, t1, &mut x, acc.h_next).unwrap();
        let jumped = HarmonicOscillator {
            omega: 1.0,
            q0: p.exact(t1)[0],
            u0: p.exact(t1)[1] + 0.5,
        };
        let e = jumped.exact(acc2.h);
        assert!((x[0] - e[0]).abs() < 1e-6 && (x[1] - e[1]).abs() < 1e-6);
    }
}

impl super::AdaptiveStepper for Radau5 {
    fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        Radau5::initial_step(self, system, t0, x0, span)
    }

    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        Radau5::step(self, system, t, x, h)
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) {
        Radau5::dense_output(self, t, out)
    }

    fn state_changed(&mut self) {
        Radau5::state_changed(self)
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
