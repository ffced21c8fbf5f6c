//! What a solver integrates: `x' = f(t, x)`, optionally with a Jacobian.
//!
//! Solvers only see [`OdeSystem`].  A generated [`Model`] becomes one through
//! [`ModelSystem`], which binds the model's inputs (constant, time-dependent, or
//! state feedback).  [`finite_difference_jacobian`] is the fallback when a system
//! has no analytic Jacobian, and the oracle that analytic Jacobians are tested
//! against ([`jacobian_mismatch`]).

use crate::error::ModelError;
use crate::input_table::BoundTable;
use crate::model::Model;
use nalgebra::DMatrix;
use std::cell::Cell;

/// A first-order ODE system `x' = f(t, x)` of dimension [`OdeSystem::dim`].
///
/// Second-order structure: `x[0..nq]` are positions and `x[nq..nq + nv]` speeds
/// (`nq = n_coordinates()`, `nv = n_speeds()`), with `f(t, x)[0..nq] = N(q) u`
/// ([`OdeSystem::coordinate_rates`]: `u` itself unless some coordinates are unit
/// quaternions); everything after is first-order.  Semi-implicit Euler relies on this
/// layout; other solvers ignore it.
pub trait OdeSystem {
    /// Length of the state vector.
    fn dim(&self) -> usize;
    /// Number of position coordinates `nq` (0 = a purely first-order system).
    fn n_coordinates(&self) -> usize {
        0
    }
    /// Number of speeds `nv` (as many as the coordinates unless some are quaternions).
    fn n_speeds(&self) -> usize {
        self.n_coordinates()
    }
    /// The coordinates' rates `q' = N(q) u` at state `x` (length `nq`).
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {
        let (nq, nv) = (self.n_coordinates(), self.n_speeds());
        debug_assert_eq!(
            nq, nv,
            "a system with quaternions gives its coordinate rates"
        );
        qd[..nq].copy_from_slice(&x[nq..nq + nv]);
        Ok(())
    }
    /// Brings an accepted state back onto the manifold the equations keep but a
    /// numerical step leaves by its truncation error (unit quaternions); the driver
    /// calls it after every accepted step.  Nothing to do by default.
    fn project(&self, _x: &mut [f64]) {}
    /// Whether a state a run starts from lies on that manifold (a unit quaternion to
    /// 1e-9): the reason when it does not.
    fn check_manifold(&self, _x: &[f64]) -> Result<(), String> {
        Ok(())
    }
    /// `dx = f(t, x)`; `x` and `dx` have length [`OdeSystem::dim`].
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError>;
    /// `jac[(i, j)] = d f_i / d x_j` (a `dim x dim` matrix).  `Ok(false)` means no
    /// analytic Jacobian is available; callers then use finite differences.
    fn jacobian(&self, _t: f64, _x: &[f64], _jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        Ok(false)
    }
    /// Names of the state components (used in error messages and CSV headers).
    fn state_names(&self) -> Vec<String> {
        (0..self.dim()).map(|i| format!("x{i}")).collect()
    }
    /// Rules that hold at the states a solver accepts but not at its trial states
    /// (Runge-Kutta stages, Newton iterates), such as a muscle model that cannot
    /// lengthen: checked by the driver at the initial state and after every accepted
    /// step.  [`OdeSystem::rhs`] continues smoothly past such a rule.
    fn check_accepted(&self, _t: f64, _x: &[f64]) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Central-difference Jacobian `jac[(i, j)] ~ (f(x + d e_j) - f(x - d e_j)) / 2d`.
///
/// The step is `d = eps^(1/3) * max(|x_j|, 1)`: the cube root of machine epsilon
/// balances truncation (O(d^2)) against rounding (O(eps / d)) error, and scaling
/// by `|x_j|` keeps the perturbation meaningful for large coordinates.  Costs
/// `2 * dim` evaluations of the right-hand side.
pub fn finite_difference_jacobian(
    system: &dyn OdeSystem,
    t: f64,
    x: &[f64],
    jac: &mut DMatrix<f64>,
) -> Result<(), ModelError> {
    let n = system.dim();
    if jac.nrows() != n || jac.ncols() != n {
        *jac = DMatrix::zeros(n, n);
    }
    let scale = f64::EPSILON.cbrt();
    let mut xp = x.to_vec();
    let mut fp = vec![0.0; n];
    let mut fm = vec![0.0; n];
    for j in 0..n {
        let d = scale * x[j].abs().max(1.0);
        // Use the steps actually representable in floating point.
        let (hi, lo) = (x[j] + d, x[j] - d);
        xp[j] = hi;
        system.rhs(t, &xp, &mut fp)?;
        xp[j] = lo;
        system.rhs(t, &xp, &mut fm)?;
        xp[j] = x[j];
        let width = hi - lo;
        for i in 0..n {
            jac[(i, j)] = (fp[i] - fm[i]) / width;
        }
    }
    Ok(())
}

/// Largest difference between the analytic and the finite-difference Jacobian,
/// each entry scaled by `max(1, |J_fd[i][j]|)`.  `Ok(None)` if the system has no
/// analytic Jacobian.  Expect about `1e-8` or smaller for a correct Jacobian.
pub fn jacobian_mismatch(
    system: &dyn OdeSystem,
    t: f64,
    x: &[f64],
) -> Result<Option<f64>, ModelError> {
    let n = system.dim();
    let mut analytic = DMatrix::zeros(n, n);
    if !system.jacobian(t, x, &mut analytic)? {
        return Ok(None);
    }
    let mut fd = DMatrix::zeros(n, n);
    finite_difference_jacobian(system, t, x, &mut fd)?;
    let worst = analytic
        .iter()
        .zip(fd.iter())
        .map(|(a, b)| (a - b).abs() / b.abs().max(1.0))
        .fold(0.0, f64::max);
    Ok(Some(worst))
}

/// Input function of time: writes the inputs at `t` into the slice.
pub type TimeInputFn<'a> = Box<dyn Fn(f64, &mut [f64]) + Send + Sync + 'a>;
/// Input function of time and state (feedback control).
pub type FeedbackInputFn<'a> = Box<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync + 'a>;

/// Input function of time and state returning a fresh vector.
pub type VecInputFn<'a> = Box<dyn Fn(f64, &[f64]) -> Vec<f64> + Send + Sync + 'a>;

/// How a model's inputs (torques, excitations, ...) are supplied during a run.
pub enum Inputs<'a> {
    /// The same input vector at every time.
    Constant(Vec<f64>),
    /// `u(t)`, written into a slice of length `n_inputs`.
    Time(TimeInputFn<'a>),
    /// `u(t, x)`.  The model's analytic Jacobian misses `df/du * du/dx`, so
    /// [`ModelSystem`] reports no analytic Jacobian and solvers use finite differences.
    Feedback(FeedbackInputFn<'a>),
    /// `u(t, x)` returned as a vector; treated like [`Inputs::Feedback`].
    VecFn(VecInputFn<'a>),
    /// `u(t)` interpolated from a measured table ([`crate::input_table`]).  Time
    /// only, so the model's analytic Jacobian stays valid; a time outside the
    /// table's range makes `rhs` fail with [`ModelError::InputTable`] naming the time
    /// and the range.
    Table(BoundTable),
}

impl<'a> Inputs<'a> {
    /// No inputs (models without declared inputs).
    pub fn none() -> Self {
        Inputs::Constant(Vec::new())
    }
    /// Inputs from a closure of time that writes into a slice.
    pub fn time(f: impl Fn(f64, &mut [f64]) + Send + Sync + 'a) -> Self {
        Inputs::Time(Box::new(f))
    }
    /// Inputs from a closure of time and state that writes into a slice.
    pub fn feedback(f: impl Fn(f64, &[f64], &mut [f64]) + Send + Sync + 'a) -> Self {
        Inputs::Feedback(Box::new(f))
    }
    /// Inputs from a closure `(t, x) -> Vec` (allocates per call; convenient for tests
    /// and scripts).  A vector of the wrong length is an `InputLength` error.
    pub fn from_vec_fn(f: impl Fn(f64, &[f64]) -> Vec<f64> + Send + Sync + 'a) -> Self {
        Inputs::VecFn(Box::new(f))
    }
    /// Inputs from a table bound to the model's inputs ([`crate::InputTable::bind`]).
    pub fn table(table: BoundTable) -> Self {
        Inputs::Table(table)
    }
}

impl std::fmt::Debug for Inputs<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Inputs::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            Inputs::Time(_) => f.write_str("Time(<fn>)"),
            Inputs::Feedback(_) => f.write_str("Feedback(<fn>)"),
            Inputs::VecFn(_) => f.write_str("VecFn(<fn>)"),
            Inputs::Table(b) => f
                .debug_struct("Table")
                .field("inputs", &b.input_names())
                .field("range", &b.range())
                .field("interpolation", &b.interpolation())
                .finish(),
        }
    }
}

/// Small input vectors live on the stack: the right-hand side runs millions of
/// times and should not allocate.
const STACK_INPUTS: usize = 16;

/// A [`Model`] with bound inputs, seen as an [`OdeSystem`].
pub struct ModelSystem<'a> {
    model: &'a dyn Model,
    inputs: Inputs<'a>,
    n_inputs: usize,
    /// where the model's unit quaternions start in `q` (asked once: the driver
    /// renormalises them after every step)
    quaternions: Vec<usize>,
}

impl<'a> ModelSystem<'a> {
    /// Bind `inputs` to `model`.  A constant input vector of the wrong length is an
    /// error here rather than at the first step.
    pub fn new(model: &'a dyn Model, inputs: Inputs<'a>) -> Result<Self, ModelError> {
        model.check_params()?;
        let n_inputs = model.input_names().len();
        if let Inputs::Constant(v) = &inputs {
            if v.len() != n_inputs {
                return Err(ModelError::InputLength {
                    model: model.name(),
                    expected: n_inputs,
                    got: v.len(),
                });
            }
        }
        if let Inputs::Table(b) = &inputs {
            if b.n_inputs() != n_inputs {
                return Err(ModelError::InputLength {
                    model: model.name(),
                    expected: n_inputs,
                    got: b.n_inputs(),
                });
            }
            if b.input_names() != model.input_names().as_slice() {
                return Err(ModelError::Other(format!(
                    "input table was bound to inputs {:?}, model `{}` has {:?}",
                    b.input_names(),
                    model.name(),
                    model.input_names()
                )));
            }
        }
        Ok(ModelSystem {
            model,
            inputs,
            n_inputs,
            quaternions: model.quaternions(),
        })
    }

    /// The wrapped model.
    pub fn model(&self) -> &'a dyn Model {
        self.model
    }

    /// Evaluate the inputs at `(t, x)` and pass them to `f`.
    pub fn with_inputs<R>(
        &self,
        t: f64,
        x: &[f64],
        f: impl FnOnce(&[f64]) -> Result<R, ModelError>,
    ) -> Result<R, ModelError> {
        let fill = |buf: &mut [f64]| -> Result<(), ModelError> {
            match &self.inputs {
                Inputs::Time(g) => g(t, buf),
                Inputs::Feedback(g) => g(t, x, buf),
                Inputs::Table(b) => b.write(t, buf)?,
                Inputs::Constant(_) | Inputs::VecFn(_) => unreachable!("handled without a buffer"),
            }
            Ok(())
        };
        match &self.inputs {
            Inputs::Constant(v) => f(v),
            Inputs::VecFn(g) => {
                let v = g(t, x);
                if v.len() != self.n_inputs {
                    return Err(ModelError::InputLength {
                        model: self.model.name(),
                        expected: self.n_inputs,
                        got: v.len(),
                    });
                }
                f(&v)
            }
            _ if self.n_inputs <= STACK_INPUTS => {
                let mut buf = [0.0; STACK_INPUTS];
                fill(&mut buf[..self.n_inputs])?;
                f(&buf[..self.n_inputs])
            }
            _ => {
                let mut buf = vec![0.0; self.n_inputs];
                fill(&mut buf)?;
                f(&buf)
            }
        }
    }

    /// The model's outputs at `(t, x)` with the bound inputs.  A NaN or infinite
    /// output is a [`ModelError::NonFiniteOutput`] naming it (the first one).
    pub fn outputs(&self, t: f64, x: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.with_inputs(t, x, |u| self.model.outputs(t, x, u, out))?;
        match out.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(ModelError::NonFiniteOutput {
                output: (self.model.output_names().get(i).cloned())
                    .unwrap_or_else(|| format!("output {i}")),
                value: out[i],
                t,
                state: crate::error::NamedState::new(&self.model.state_names(), x),
            }),
        }
    }

    /// The model's output names (extra CSV columns).
    pub fn output_names(&self) -> Vec<String> {
        self.model.output_names()
    }

    /// The model's muscles' names.
    pub fn muscle_names(&self) -> Vec<String> {
        self.model.muscle_names()
    }
}

impl OdeSystem for ModelSystem<'_> {
    fn dim(&self) -> usize {
        self.model.n_states()
    }
    fn n_coordinates(&self) -> usize {
        self.model.n_coordinates()
    }
    fn n_speeds(&self) -> usize {
        self.model.n_speeds()
    }
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {
        self.model.coordinate_rates(x, qd)
    }
    fn project(&self, x: &mut [f64]) {
        for &k in &self.quaternions {
            crate::quaternion::normalize_quaternion(&mut x[k..k + 4]);
        }
    }
    fn check_manifold(&self, x: &[f64]) -> Result<(), String> {
        let names = self.model.state_names();
        for &k in &self.quaternions {
            let e = crate::quaternion::norm_error(&x[k..k + 4]);
            if !(e.abs() <= 1e-9) {
                return Err(format!(
                    "the quaternion [{}] = {:?} has length {}, not 1; a rotation by angle a about the unit axis [x, y, z] is [cos(a/2), x sin(a/2), y sin(a/2), z sin(a/2)]",
                    names[k..k + 4].join(", "),
                    &x[k..k + 4],
                    1.0 + e
                ));
            }
        }
        Ok(())
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        self.with_inputs(t, x, |u| self.model.state_derivative(t, x, u, dx))
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        if matches!(self.inputs, Inputs::Feedback(_) | Inputs::VecFn(_)) {
            return Ok(false);
        }
        self.with_inputs(t, x, |u| self.model.jacobian(t, x, u, jac))
    }
    fn state_names(&self) -> Vec<String> {
        self.model.state_names()
    }
    fn check_accepted(&self, t: f64, x: &[f64]) -> Result<(), ModelError> {
        self.with_inputs(t, x, |u| self.model.check_state(t, x, u))
    }
}

/// Counts right-hand side and Jacobian evaluations of the wrapped system (the
/// driver reports them in [`crate::integrate::RunSummary`]).
pub struct Counted<'a> {
    inner: &'a dyn OdeSystem,
    rhs_calls: Cell<usize>,
    jacobian_calls: Cell<usize>,
}

impl<'a> Counted<'a> {
    pub fn new(inner: &'a dyn OdeSystem) -> Self {
        Counted {
            inner,
            rhs_calls: Cell::new(0),
            jacobian_calls: Cell::new(0),
        }
    }
    /// Right-hand side evaluations so far (including those of finite differences).
    pub fn rhs_calls(&self) -> usize {
        self.rhs_calls.get()
    }
    /// Analytic Jacobian evaluations that returned a Jacobian.
    pub fn jacobian_calls(&self) -> usize {
        self.jacobian_calls.get()
    }
}

impl OdeSystem for Counted<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn n_coordinates(&self) -> usize {
        self.inner.n_coordinates()
    }
    fn n_speeds(&self) -> usize {
        self.inner.n_speeds()
    }
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {
        self.inner.coordinate_rates(x, qd)
    }
    fn project(&self, x: &mut [f64]) {
        self.inner.project(x)
    }
    fn check_manifold(&self, x: &[f64]) -> Result<(), String> {
        self.inner.check_manifold(x)
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        self.rhs_calls.set(self.rhs_calls.get() + 1);
        self.inner.rhs(t, x, dx)
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        let got = self.inner.jacobian(t, x, jac)?;
        if got {
            self.jacobian_calls.set(self.jacobian_calls.get() + 1);
        }
        Ok(got)
    }
    fn state_names(&self) -> Vec<String> {
        self.inner.state_names()
    }
    fn check_accepted(&self, t: f64, x: &[f64]) -> Result<(), ModelError> {
        self.inner.check_accepted(t, x)
    }
}
