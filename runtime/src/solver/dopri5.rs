//! Adaptive Dormand-Prince 5(4) (Hairer, Norsett & Wanner, *Solving ODEs I*, II.5).
//!
//! Seven stages give a fifth-order solution (propagated) and an embedded fourth-
//! order one; their difference is the local error estimate.  The last stage is
//! evaluated at the new solution, so it is the next step's first stage (FSAL):
//! six right-hand sides per accepted step.  Shampine's continuous extension gives
//! fourth-order dense output inside each step, used for fixed-interval sampling.
//!
//! Step-size controller (no memory): with the scaled RMS error
//! `err = sqrt(mean((e_i / (atol + rtol max(|x0_i|, |x1_i|)))^2))`, a step is
//! accepted if `err <= 1`, and the next step is
//! `h * clamp(safety * err^(-1/5), min_factor, max_factor)`; after a rejection the
//! step may not grow again until a step is accepted.
//!
//! A non-finite error estimate (the solution blew up inside the step) is a
//! rejection, and so is a trial stage the model refuses
//! ([`crate::ModelError::is_state_refusal`]: a muscle pushed off its curves by a
//! stage that overshoots), retried with the smallest factor as CVODE retries a
//! right-hand side's recoverable error; the step fails only below its minimum,
//! naming the last refusal ([`StepFailure::Refused`]).  A refusal of the current
//! state itself, any other error of the right-hand side and a non-finite
//! derivative at the current state are hard errors: no step can avoid them.  A
//! step-size underflow reports the size of the state, so that a blown-up solution (|x| beyond
//! [`crate::error::BLOW_UP_MAGNITUDE`]) is not mistaken for a singularity.

pub use super::AcceptedStep;
use super::{check_derivative, underflow, AdaptiveStepper, SolverOptions};
use crate::error::StepFailure;
use crate::system::OdeSystem;

// Butcher tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (also the last row of A: the FSAL stage).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Fifth minus fourth order weights: the error estimate.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Shampine's dense output.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Dormand-Prince 5(4) with stages, FSAL derivative and dense-output coefficients.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    atol: f64,
    rtol: f64,
    h_min: f64,
    h_max: f64,
    safety: f64,
    min_factor: f64,
    max_factor: f64,
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    x_new: Vec<f64>,
    /// Dense output: `r[0] = x0`, and the polynomial's coefficient vectors.
    r: [Vec<f64>; 5],
    /// `k[0]` holds `f(t, x)` of the current state (FSAL).
    k1_valid: bool,
    t_old: f64,
    h_old: f64,
}

impl Dopri5 {
    pub fn new(dim: usize, opts: &SolverOptions) -> Self {
        let z = || vec![0.0; dim];
        Dopri5 {
            atol: opts.atol,
            rtol: opts.rtol,
            h_min: opts.h_min,
            h_max: opts.h_max,
            safety: opts.safety,
            min_factor: opts.min_factor,
            max_factor: opts.max_factor,
            k: [z(), z(), z(), z(), z(), z(), z()],
            stage: z(),
            x_new: z(),
            r: [z(), z(), z(), z(), z()],
            k1_valid: false,
            t_old: 0.0,
            h_old: 0.0,
        }
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    /// Hairer's starting step: make the explicit Euler step's error about the
    /// tolerance, then check against a second derivative estimate.
    pub fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        let n = x.len();
        system.rhs(t, x, &mut self.k[0])?;
        check_derivative(system, t, x, &self.k[0])?;
        self.k1_valid = true;
        let rms = |v: &mut dyn Iterator<Item = f64>| -> f64 {
            let (s, c) = v.fold((0.0, 0usize), |(s, c), e| (s + e * e, c + 1));
            (s / c.max(1) as f64).sqrt()
        };
        let d0 = rms(&mut (0..n).map(|i| x[i] / self.scale(x[i], 0.0)));
        let d1 = rms(&mut (0..n).map(|i| self.k[0][i] / self.scale(x[i], 0.0)));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(span).min(self.h_max);
        for i in 0..n {
            self.stage[i] = x[i] + h0 * self.k[0][i];
        }
        if let Err(e) = system.rhs(t + h0, &self.stage, &mut self.k[1]) {
            return super::first_step_after(e, h0);
        }
        let d2 =
            rms(&mut (0..n).map(|i| (self.k[1][i] - self.k[0][i]) / self.scale(x[i], 0.0))) / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 || !dmax.is_finite() {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dmax).powf(0.2)
        };
        Ok((100.0 * h0).min(h1).min(span).min(self.h_max))
    }

    /// Take one accepted step from `(t, x)`, trying `h` first and shrinking it on
    /// rejection.  On success `x` holds the new state at `t + returned.h`.
    /// A non-finite error estimate (the solution blew up inside the step) counts
    /// as a rejection with the smallest factor.
    pub fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        if !self.k1_valid {
            system.rhs(t, x, &mut self.k[0])?;
            // A non-finite derivative at the state itself is a hard error: no
            // smaller step can avoid it (the accepted steps' FSAL stages are finite,
            // or their error estimate would not have been).
            check_derivative(system, t, x, &self.k[0])?;
            self.k1_valid = true;
        }
        let mut h = h.min(self.h_max);
        let mut rejected = 0;
        // the model's refusal of the last attempt's trial stages, if it refused
        let mut refused = None;
        loop {
            // Underflow: the step no longer changes t, or is below the user's minimum.
            if h < self.h_min || t + h == t {
                return Err(underflow(h, self.h_min, f64::NAN, x, refused));
            }
            let err = match self.attempt(system, t, x, h) {
                Ok(err) => {
                    refused = None;
                    err
                }
                Err(e) => {
                    refused = Some(e.refusal()?);
                    f64::INFINITY
                }
            };
            if err <= 1.0 {
                let mut factor = if err == 0.0 {
                    self.max_factor
                } else {
                    (self.safety * err.powf(-0.2)).clamp(self.min_factor, self.max_factor)
                };
                if rejected > 0 {
                    factor = factor.min(1.0);
                }
                self.accept(t, x, h);
                return Ok(AcceptedStep {
                    h,
                    h_next: (h * factor).min(self.h_max),
                    rejected,
                    error: err,
                });
            }
            rejected += 1;
            let factor = if err.is_finite() {
                (self.safety * err.powf(-0.2)).clamp(self.min_factor, 1.0)
            } else {
                self.min_factor
            };
            let h_new = h * factor;
            if h_new < self.h_min || t + h_new == t {
                return Err(underflow(h_new, self.h_min, err, x, refused));
            }
            h = h_new;
        }
    }

    /// Stages 2..7 and the scaled error of a step of size `h`; the candidate
    /// state is left in `x_new`, the FSAL derivative in `k[6]`.
    fn attempt(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &[f64],
        h: f64,
    ) -> Result<f64, StepFailure> {
        let n = x.len();
        let [k1, k2, k3, k4, k5, k6, k7] = &mut self.k;
        let y = &mut self.stage;
        for i in 0..n {
            y[i] = x[i] + h * A21 * k1[i];
        }
        system.rhs(t + C2 * h, y, k2)?;
        for i in 0..n {
            y[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        system.rhs(t + C3 * h, y, k3)?;
        for i in 0..n {
            y[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        system.rhs(t + C4 * h, y, k4)?;
        for i in 0..n {
            y[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        system.rhs(t + C5 * h, y, k5)?;
        for i in 0..n {
            y[i] = x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        system.rhs(t + h, y, k6)?;
        let xn = &mut self.x_new;
        for i in 0..n {
            xn[i] = x[i] + h * (B1 * k1[i] + B3 * k3[i] + B4 * k4[i] + B5 * k5[i] + B6 * k6[i]);
        }
        system.rhs(t + h, xn, k7)?;
        let mut sum = 0.0;
        for i in 0..n {
            let e =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = self.atol + self.rtol * x[i].abs().max(xn[i].abs());
            sum += (e / sc) * (e / sc);
        }
        let err = (sum / n.max(1) as f64).sqrt();
        Ok(if err.is_nan() { f64::INFINITY } else { err })
    }

    /// Store dense-output coefficients, move to the new state, reuse k7 as k1.
    fn accept(&mut self, t: f64, x: &mut [f64], h: f64) {
        let n = x.len();
        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let [r0, r1, r2, r3, r4] = &mut self.r;
        for i in 0..n {
            let dy = self.x_new[i] - x[i];
            let bspl = h * k1[i] - dy;
            r0[i] = x[i];
            r1[i] = dy;
            r2[i] = bspl;
            r3[i] = dy - h * k7[i] - bspl;
            r4[i] =
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
        }
        x.copy_from_slice(&self.x_new);
        self.k.swap(0, 6);
        self.t_old = t;
        self.h_old = h;
    }

    /// State at time `t` inside the last accepted step (fourth-order accurate),
    /// from Shampine's continuous extension.
    pub fn dense_output(&self, t: f64, out: &mut [f64]) {
        let theta = (t - self.t_old) / self.h_old;
        let theta1 = 1.0 - theta;
        let [r0, r1, r2, r3, r4] = &self.r;
        for i in 0..out.len() {
            out[i] = r0[i] + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * r4[i])));
        }
    }

    /// Forget the cached derivative (call when the state is changed from outside).
    pub fn reset(&mut self) {
        self.k1_valid = false;
    }
}

impl AdaptiveStepper for Dopri5 {
    fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure> {
        Dopri5::initial_step(self, system, t0, x0, span)
    }

    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure> {
        Dopri5::step(self, system, t, x, h)
    }

    fn dense_output(&self, t: f64, out: &mut [f64]) {
        Dopri5::dense_output(self, t, out)
    }

    /// Nothing: the next step starts from the projected state, and its first stage
    /// stays the FSAL derivative of the unprojected one: the accelerations do not
    /// depend on a quaternion's length (the rotation is that of q / |q|), and the
    /// quaternion rates differ by the drift, which is within the step's local error.
    fn state_changed(&mut self) {}
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_problems::HarmonicOscillator;

    /// One accepted step of size `h` from the oscillator's initial state; return the
    /// largest dense-output error inside the step against the exact solution.
    fn dense_error(h: f64) -> f64 {
        let p = HarmonicOscillator {
            omega: 1.0,
            q0: 1.0,
            u0: 0.3,
        };
        // Loose tolerances so the step is accepted as given.
        let opts = SolverOptions::new(h, h).with_tolerances(1.0, 1.0);
        let mut dp = Dopri5::new(2, &opts);
        let mut x = p.initial_state();
        let acc = dp.step(&p, 0.0, &mut x, h).unwrap();
        assert_eq!((acc.h, acc.rejected), (h, 0));
        let mut out = [0.0; 2];
        let mut worst = 0.0f64;
        for i in 1..10 {
            let t = h * i as f64 / 10.0;
            dp.dense_output(t, &mut out);
            let e = p.exact(t);
            worst = worst.max((out[0] - e[0]).abs()).max((out[1] - e[1]).abs());
        }
        worst
    }

    #[test]
    fn dense_output_has_local_error_of_order_five() {
        // A cubic Hermite interpolant (no Shampine term) would give h^4 here.
        let (e1, e2) = (dense_error(0.4), dense_error(0.2));
        let order = (e1 / e2).log2();
        assert!(
            order > 4.7,
            "local dense-output order {order} ({e1:e}, {e2:e})"
        );
    }

    #[test]
    fn dense_output_matches_the_step_end_points() {
        let p = HarmonicOscillator {
            omega: 2.0,
            q0: 1.0,
            u0: 0.0,
        };
        let opts = SolverOptions::new(0.1, 1.0).with_tolerances(1e-6, 1e-6);
        let mut dp = Dopri5::new(2, &opts);
        let x0 = p.initial_state();
        let mut x = x0.clone();
        let acc = dp.step(&p, 0.5, &mut x, 0.1).unwrap();
        let mut out = [0.0; 2];
        dp.dense_output(0.5, &mut out);
        assert_eq!(out.to_vec(), x0);
        dp.dense_output(0.5 + acc.h, &mut out);
        for i in 0..2 {
            assert!((out[i] - x[i]).abs() < 1e-15);
        }
    }
}
