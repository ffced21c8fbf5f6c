//! Reusable test problems with known answers.
//!
//! Each problem is an [`OdeSystem`] with an analytic Jacobian and, where one
//! exists, the exact solution, so solver tests compare against independent truth
//! rather than against another solver.  [`SpringModel`] is a small hand-written
//! [`Model`] for testing the model adapter, inputs and CSV outputs.

use crate::error::ModelError;
use crate::model::{Model, ParamInfo, SimSettings};
use crate::system::OdeSystem;
use nalgebra::DMatrix;

/// `x' = -k x`, exact `x(t) = x0 exp(-k t)`.  Forward Euler is stable only for
/// `h < 2 / k`; one step multiplies by `1 - k h` (forward Euler) or `1 / (1 + k h)`
/// (backward Euler) exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialDecay {
    pub k: f64,
    pub x0: f64,
}

impl ExponentialDecay {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![self.x0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        vec![self.x0 * (-self.k * t).exp()]
    }
}

impl OdeSystem for ExponentialDecay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = -self.k * x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = -self.k;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
}

/// `q'' = -omega^2 q` as the second-order system `[q, q_dot]`.
/// Exact: `q = q0 cos(w t) + u0 / w sin(w t)`.  Energy `(u^2 + w^2 q^2) / 2` is
/// conserved; forward Euler multiplies it by exactly `1 + (w h)^2` per step,
/// semi-implicit Euler keeps it bounded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicOscillator {
    pub omega: f64,
    pub q0: f64,
    pub u0: f64,
}

impl HarmonicOscillator {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![self.q0, self.u0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        let (s, c) = (self.omega * t).sin_cos();
        vec![
            self.q0 * c + self.u0 / self.omega * s,
            -self.q0 * self.omega * s + self.u0 * c,
        ]
    }
    pub fn energy(&self, x: &[f64]) -> f64 {
        0.5 * (x[1] * x[1] + self.omega * self.omega * x[0] * x[0])
    }
}

impl OdeSystem for HarmonicOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn n_coordinates(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[1];
        dx[1] = -self.omega * self.omega * x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac.fill(0.0);
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -self.omega * self.omega;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "q_dot".into()]
    }
}

/// Saturating decay `x' = -k tanh x`, exact `sinh x = sinh x0 exp(-k t)`: a
/// strongly nonlinear problem on which Newton's first iterate from a large `x0`
/// overshoots far past zero (the Jacobian `-k sech^2 x0` is nearly zero there),
/// while the solution decays monotonically to 0.  With [`Refusing`] it makes an
/// implicit method meet a refused Newton iterate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TanhDecay {
    pub k: f64,
    pub x0: f64,
}

impl TanhDecay {
    pub fn exact(&self, t: f64) -> Vec<f64> {
        vec![(self.x0.sinh() * (-self.k * t).exp()).asinh()]
    }
}

impl OdeSystem for TanhDecay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = -self.k * x[0].tanh();
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = -self.k / x[0].cosh().powi(2);
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
}

/// Stiff relaxation onto a moving target: `x' = -lambda (x - cos t)`.
/// Exact: `x = (lambda^2 cos t + lambda sin t) / (lambda^2 + 1) + C exp(-lambda t)`
/// with `C = x0 - lambda^2 / (lambda^2 + 1)`.  Explicit methods need
/// `h < ~2 / lambda`; backward Euler is stable for any `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffRelaxation {
    pub lambda: f64,
    pub x0: f64,
}

impl StiffRelaxation {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![self.x0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        let l = self.lambda;
        let d = l * l + 1.0;
        let c = self.x0 - l * l / d;
        vec![(l * l * t.cos() + l * t.sin()) / d + c * (-l * t).exp()]
    }
}

impl OdeSystem for StiffRelaxation {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = -self.lambda * (x[0] - t.cos());
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = -self.lambda;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
}

/// Van der Pol oscillator `q'' = mu (1 - q^2) q' - q` as `[q, q_dot]`: nonlinear,
/// stiff for large `mu`, no closed-form solution (use a tight dopri5 run as the
/// reference), analytic Jacobian for the finite-difference check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VanDerPol {
    pub mu: f64,
}

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn n_coordinates(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[1];
        dx[1] = self.mu * (1.0 - x[0] * x[0]) * x[1] - x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -2.0 * self.mu * x[0] * x[1] - 1.0;
        jac[(1, 1)] = self.mu * (1.0 - x[0] * x[0]);
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "q_dot".into()]
    }
}

/// `x' = x^2`, exact `x = x0 / (1 - x0 t)`: reaches infinity at `t = 1 / x0`.
/// For testing that blow-ups are reported with time, step and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowUp {
    pub x0: f64,
}

impl BlowUp {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![self.x0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        vec![self.x0 / (1.0 - self.x0 * t)]
    }
    /// Time at which the solution becomes infinite.
    pub fn blow_up_time(&self) -> f64 {
        1.0 / self.x0
    }
}

impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[0] * x[0];
        Ok(())
    }
    fn jacobian(&self, _t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = 2.0 * x[0];
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
}

/// A unit oscillator driven by a first-order "activation" state, like a muscle
/// model's mixed second-/first-order layout `[q, q_dot, a]`:
/// `q'' = -q + a`, `a' = (1 - a) / tau`.
/// Exact: `a = 1 - c e^{-t/tau}` (`c = 1 - a0`) and
/// `q = 1 + D e^{-t/tau} + E cos t + F sin t` with `D = -c tau^2 / (tau^2 + 1)`,
/// `E = q0 - 1 - D`, `F = u0 + D / tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivatedOscillator {
    pub tau: f64,
    pub q0: f64,
    pub u0: f64,
    pub a0: f64,
}

impl ActivatedOscillator {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![self.q0, self.u0, self.a0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        let tau = self.tau;
        let c = 1.0 - self.a0;
        let d = -c * tau * tau / (tau * tau + 1.0);
        let e = self.q0 - 1.0 - d;
        let f = self.u0 + d / tau;
        let g = (-t / tau).exp();
        let (s, co) = t.sin_cos();
        vec![
            1.0 + d * g + e * co + f * s,
            -d / tau * g - e * s + f * co,
            1.0 - c * g,
        ]
    }
}

impl OdeSystem for ActivatedOscillator {
    fn dim(&self) -> usize {
        3
    }
    fn n_coordinates(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[1];
        dx[1] = -x[0] + x[2];
        dx[2] = (1.0 - x[2]) / self.tau;
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac.fill(0.0);
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -1.0;
        jac[(1, 2)] = 1.0;
        jac[(2, 2)] = -1.0 / self.tau;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "q_dot".into(), "a".into()]
    }
}

/// Hides the wrapped system's Jacobian, to exercise finite-difference fallbacks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoJacobian<S>(pub S);

impl<S: OdeSystem> OdeSystem for NoJacobian<S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn n_coordinates(&self) -> usize {
        self.0.n_coordinates()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        self.0.rhs(t, x, dx)
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
}

/// The wrapped system, refusing every state whose component `component` lies
/// outside `[lo, hi]` (as a muscle refuses a fiber length beyond its curves): for
/// problems whose solution stays inside while a solver's trial states (stages that
/// overshoot, Newton iterates) do not.  Counts its refusals.
#[derive(Debug)]
pub struct Refusing<S> {
    pub inner: S,
    pub component: usize,
    pub lo: f64,
    pub hi: f64,
    pub refusals: std::cell::Cell<usize>,
}

impl<S> Refusing<S> {
    pub fn new(inner: S, component: usize, lo: f64, hi: f64) -> Self {
        Refusing {
            inner,
            component,
            lo,
            hi,
            refusals: std::cell::Cell::new(0),
        }
    }
}

impl<S: OdeSystem> OdeSystem for Refusing<S> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn n_coordinates(&self) -> usize {
        self.inner.n_coordinates()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        let v = x[self.component];
        if !(self.lo..=self.hi).contains(&v) {
            self.refusals.set(self.refusals.get() + 1);
            return Err(ModelError::Other(format!(
                "x{} = {v} is outside [{}, {}]",
                self.component, self.lo, self.hi
            )));
        }
        self.inner.rhs(t, x, dx)
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        self.inner.jacobian(t, x, jac)
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
}

/// `x0' = 1`, `x1' = NaN`: a right-hand side that is not finite in its second
/// component, for the solvers' reports of which state is at fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NanRhs;

impl OdeSystem for NanRhs {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, _x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = 1.0;
        dx[1] = f64::NAN;
        Ok(())
    }
}

/// `x' = -x` (two components) whose Jacobian has a NaN in column 1: a finite `f`
/// with a non-finite Jacobian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NanJacobian;

impl OdeSystem for NanJacobian {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = -x[0];
        dx[1] = -x[1];
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], j: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        j.fill(0.0);
        j[(0, 1)] = f64::NAN;
        Ok(true)
    }
}

/// The wrapped system with a wrong "analytic" Jacobian, zero: on a stiff problem a
/// simplified Newton iteration is then a fixed-point iteration that converges only
/// for small steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroJacobian<S>(pub S);

impl<S: OdeSystem> OdeSystem for ZeroJacobian<S> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        self.0.rhs(t, x, dx)
    }
    fn jacobian(&self, _t: f64, _x: &[f64], j: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        j.fill(0.0);
        Ok(true)
    }
}

/// Mass on a linear spring pushed by an input force: `m q'' = -k q + F(t)`.
///
/// A minimal hand-written [`Model`] (what the code generator produces for real
/// models).  With `F = t` and `q(0) = q'(0) = 0` the exact solution is
/// `q = t / k - sin(w t) / (k w)`, `w = sqrt(k / m)`.
/// Outputs: `spring_force = -k q` and `energy = T + V`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringModel {
    pub mass: f64,
    pub stiffness: f64,
}

impl Default for SpringModel {
    fn default() -> Self {
        SpringModel {
            mass: 2.0,
            stiffness: 8.0,
        }
    }
}

impl SpringModel {
    /// Exact `[q, q_dot]` for the input `F(t) = t` from rest at the origin.
    pub fn exact_ramp_response(&self, t: f64) -> Vec<f64> {
        let k = self.stiffness;
        let w = (k / self.mass).sqrt();
        vec![t / k - (w * t).sin() / (k * w), (1.0 - (w * t).cos()) / k]
    }

    fn check(&self, x: &[f64], inputs: &[f64]) -> Result<(), ModelError> {
        if x.len() != 2 {
            return Err(ModelError::StateLength {
                model: "spring",
                expected: 2,
                got: x.len(),
            });
        }
        if inputs.len() != 1 {
            return Err(ModelError::InputLength {
                model: "spring",
                expected: 1,
                got: inputs.len(),
            });
        }
        Ok(())
    }
}

impl Model for SpringModel {
    fn name(&self) -> &'static str {
        "spring"
    }
    fn title(&self) -> &'static str {
        "Mass on a linear spring with an input force"
    }
    fn n_coordinates(&self) -> usize {
        1
    }
    fn n_states(&self) -> usize {
        2
    }
    fn state_names(&self) -> Vec<String> {
        vec!["q".into(), "q_dot".into()]
    }
    fn coordinate_is_angle(&self) -> Vec<bool> {
        vec![false]
    }
    fn input_names(&self) -> Vec<String> {
        vec!["force".into()]
    }
    fn output_names(&self) -> Vec<String> {
        vec!["spring_force".into(), "energy".into()]
    }
    fn params_info(&self) -> Vec<ParamInfo> {
        vec![
            ParamInfo {
                name: "mass",
                default: 2.0,
                unit: "kg",
                doc: "moving mass",
            },
            ParamInfo {
                name: "stiffness",
                default: 8.0,
                unit: "N/m",
                doc: "spring stiffness",
            },
        ]
    }
    fn param(&self, name: &str) -> Result<f64, ModelError> {
        match name {
            "mass" => Ok(self.mass),
            "stiffness" => Ok(self.stiffness),
            _ => Err(ModelError::UnknownParameter {
                name: name.into(),
                known: "mass, stiffness".into(),
            }),
        }
    }
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        if !value.is_finite() {
            return Err(ModelError::NonFiniteParameter {
                name: name.into(),
                value,
            });
        }
        match name {
            "mass" => self.mass = value,
            "stiffness" => self.stiffness = value,
            _ => {
                return Err(ModelError::UnknownParameter {
                    name: name.into(),
                    known: "mass, stiffness".into(),
                })
            }
        }
        Ok(())
    }
    fn default_state(&self) -> Vec<f64> {
        vec![0.0, 0.0]
    }
    fn default_settings(&self) -> SimSettings {
        SimSettings {
            solver: "rk4",
            step: 0.01,
            t_end: 5.0,
        }
    }
    fn state_derivative(
        &self,
        _t: f64,
        x: &[f64],
        inputs: &[f64],
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        self.check(x, inputs)?;
        dx[0] = x[1];
        dx[1] = (-self.stiffness * x[0] + inputs[0]) / self.mass;
        Ok(())
    }
    fn jacobian(
        &self,
        _t: f64,
        x: &[f64],
        inputs: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<bool, ModelError> {
        self.check(x, inputs)?;
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = -self.stiffness / self.mass;
        jac[(1, 1)] = 0.0;
        Ok(true)
    }
    fn outputs(
        &self,
        _t: f64,
        x: &[f64],
        inputs: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.check(x, inputs)?;
        out[0] = -self.stiffness * x[0];
        out[1] = self.kinetic_energy(x)? + self.potential_energy(x)?;
        Ok(())
    }
    fn mass_matrix(&self, _x: &[f64], out: &mut DMatrix<f64>) -> Result<(), ModelError> {
        out[(0, 0)] = self.mass;
        Ok(())
    }
    fn forcing(&self, x: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.check(x, inputs)?;
        out[0] = -self.stiffness * x[0] + inputs[0];
        Ok(())
    }
    fn kinetic_energy(&self, x: &[f64]) -> Result<f64, ModelError> {
        Ok(0.5 * self.mass * x[1] * x[1])
    }
    fn potential_energy(&self, x: &[f64]) -> Result<f64, ModelError> {
        // The spring's elastic energy (no gravity in this model).
        Ok(0.5 * self.stiffness * x[0] * x[0])
    }
    fn equations_text(&self) -> &'static str {
        "mass * q'' = -stiffness * q + force"
    }
    fn equations_latex(&self) -> &'static str {
        r"m \ddot q = -k q + F"
    }
    fn derive_seconds(&self) -> f64 {
        0.0
    }
    fn op_count(&self) -> usize {
        4
    }
    fn boxed_clone(&self) -> Box<dyn Model> {
        Box::new(self.clone())
    }
}

/// A point projectile under constant gravity `g` (no drag), state `[x, y, x_dot, y_dot]`.
/// Exact: `x = x0 + vx0 t`, `y = y0 + vy0 t - g t^2 / 2`; it lands (`y = 0`) at
/// [`Projectile::landing_time`].  The solution is quadratic in `t`, so RK4, dopri5
/// and a cubic Hermite interpolant of exact end values reproduce it exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projectile {
    pub g: f64,
    pub y0: f64,
    pub vx0: f64,
    pub vy0: f64,
}

impl Projectile {
    pub fn initial_state(&self) -> Vec<f64> {
        vec![0.0, self.y0, self.vx0, self.vy0]
    }
    pub fn exact(&self, t: f64) -> Vec<f64> {
        vec![
            self.vx0 * t,
            self.y0 + self.vy0 * t - 0.5 * self.g * t * t,
            self.vx0,
            self.vy0 - self.g * t,
        ]
    }
    /// The time it comes down to `y = 0` (from `y0 >= 0`): the positive root of
    /// `y0 + vy0 t - g t^2 / 2`, written without cancellation.
    pub fn landing_time(&self) -> f64 {
        let d = (self.vy0 * self.vy0 + 2.0 * self.g * self.y0).sqrt();
        if self.vy0 >= 0.0 {
            (self.vy0 + d) / self.g
        } else {
            2.0 * self.y0 / (d - self.vy0)
        }
    }
}

impl OdeSystem for Projectile {
    fn dim(&self) -> usize {
        4
    }
    fn n_coordinates(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = 0.0;
        dx[3] = -self.g;
        Ok(())
    }
    fn jacobian(&self, _t: f64, _x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac.fill(0.0);
        jac[(0, 2)] = 1.0;
        jac[(1, 3)] = 1.0;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["x".into(), "y".into(), "x_dot".into(), "y_dot".into()]
    }
}

impl HarmonicOscillator {
    /// Amplitude `A` and phase `phi` of `q = A cos(w t - phi)`.
    pub fn amplitude_phase(&self) -> (f64, f64) {
        let v = self.u0 / self.omega;
        (self.q0.hypot(v), v.atan2(self.q0))
    }

    /// The first time `t > 0` at which `q` passes `c` (`|c| < A`) upwards
    /// (`rising`, `q_dot > 0`) or downwards, in closed form: `w t - phi` is
    /// `-acos(c / A)` (rising) or `+acos(c / A)` (falling) modulo `2 pi`.
    pub fn crossing_time(&self, c: f64, rising: bool) -> f64 {
        let (a, phi) = self.amplitude_phase();
        assert!(c.abs() < a, "q never reaches {c} (amplitude {a})");
        let theta = if rising {
            -(c / a).acos()
        } else {
            (c / a).acos()
        };
        let period = 2.0 * std::f64::consts::PI;
        let mut t = (phi + theta).rem_euclid(period) / self.omega;
        if t <= 0.0 {
            t += period / self.omega;
        }
        t
    }
}

/// Robertson's chemical kinetics (H. H. Robertson 1966), the classic stiff test:
/// `y1' = -0.04 y1 + 1e4 y2 y3`, `y2' = 0.04 y1 - 1e4 y2 y3 - 3e7 y2^2`,
/// `y3' = 3e7 y2^2`, `y(0) = (1, 0, 0)`; `y1 + y2 + y3 = 1` is conserved.  No closed
/// form: the published reference values are [`Robertson::REFERENCE_T40`] and
/// [`Robertson::REFERENCE_T1E11`].  Keep the absolute tolerance well below `y2`
/// (about 1e-5 early, 1e-13 at t = 1e11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robertson;

impl Robertson {
    /// `y(40)`: the "true solution" of problem D2 of the Toronto stiff test set
    /// (Enright, Hull & Lindberg 1975, STIFF DETEST; ACM TOMS Algorithm 648, Enright &
    /// Pryce 1987), which is this system with `y2` scaled by 1e4 and `y3` by 1e2
    /// (D2 lists 7.158270687193941e-1, 9.185534764557338e-2, 2.841637457458413e1).
    // The published digits, verbatim.
    #[allow(clippy::excessive_precision)]
    pub const REFERENCE_T40: [f64; 3] = [
        7.158270687193941e-1,
        9.185534764557338e-6,
        2.841637457458413e-1,
    ];
    /// `y(1e11)`: problem ROBER of the Test Set for IVP Solvers (Mazzia & Magherini,
    /// University of Bari, `rober.f`, computed with RADAU5 in extended precision at
    /// `rtol = atol = 1.1e-18`).
    // The published digits, verbatim.
    #[allow(clippy::excessive_precision)]
    pub const REFERENCE_T1E11: [f64; 3] = [
        0.2083340149701255e-7,
        0.8333360770334713e-13,
        0.9999999791665050,
    ];

    pub fn initial_state(&self) -> Vec<f64> {
        vec![1.0, 0.0, 0.0]
    }
}

impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), ModelError> {
        let slow = 0.04 * y[0];
        let back = 1e4 * y[1] * y[2];
        let fast = 3e7 * y[1] * y[1];
        dy[0] = -slow + back;
        dy[1] = slow - back - fast;
        dy[2] = fast;
        Ok(())
    }
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = -0.04;
        jac[(0, 1)] = 1e4 * y[2];
        jac[(0, 2)] = 1e4 * y[1];
        jac[(1, 0)] = 0.04;
        jac[(1, 1)] = -1e4 * y[2] - 6e7 * y[1];
        jac[(1, 2)] = -1e4 * y[1];
        jac[(2, 0)] = 0.0;
        jac[(2, 1)] = 6e7 * y[1];
        jac[(2, 2)] = 0.0;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["y1".into(), "y2".into(), "y3".into()]
    }
}

/// Van der Pol in Hairer's stiff scaling (*Solving ODEs II*, IV.1 and IV.10; problem
/// VDPOL of the Bari test set): `y1' = y2`, `y2' = ((1 - y1^2) y2 - y1) / eps`.  With
/// `eps = 1e-6` the slow manifold `y2 = y1 / (1 - y1^2)` attracts at a rate of about
/// `3 / eps`, so explicit methods need `h ~ eps` throughout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffVanDerPol {
    pub eps: f64,
    pub y0: [f64; 2],
}

impl StiffVanDerPol {
    /// `y(2)` for `eps = 1e-6`, `y(0) = (2, 0)`: problem VDPOL of the Test Set for IVP
    /// Solvers (Mazzia & Magherini, University of Bari, `vdpol.f`, computed with RADAU5
    /// in extended precision at `rtol = atol = 1.1e-18`).
    // The published digits, verbatim.
    #[allow(clippy::excessive_precision)]
    pub const REFERENCE_T2: [f64; 2] = [0.1706167732170483e1, -0.8928097010247975];

    /// The Bari test set's problem: `eps = 1e-6`, `y(0) = (2, 0)` (reference at t = 2).
    pub fn test_set() -> Self {
        StiffVanDerPol {
            eps: 1e-6,
            y0: [2.0, 0.0],
        }
    }

    /// Hairer & Wanner's driver for RADAU5: `eps = 1e-6`, `y(0) = (2, -0.66)`, almost
    /// on the slow manifold (no published reference value).
    pub fn hairer() -> Self {
        StiffVanDerPol {
            eps: 1e-6,
            y0: [2.0, -0.66],
        }
    }

    pub fn initial_state(&self) -> Vec<f64> {
        self.y0.to_vec()
    }
}

impl OdeSystem for StiffVanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), ModelError> {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / self.eps;
        Ok(())
    }
    fn jacobian(&self, _t: f64, y: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        jac[(0, 0)] = 0.0;
        jac[(0, 1)] = 1.0;
        jac[(1, 0)] = (-2.0 * y[0] * y[1] - 1.0) / self.eps;
        jac[(1, 1)] = (1.0 - y[0] * y[0]) / self.eps;
        Ok(true)
    }
    fn state_names(&self) -> Vec<String> {
        vec!["y1".into(), "y2".into()]
    }
}
