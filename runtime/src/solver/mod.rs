//! The integration methods, one per file, and their shared options.
//!
//! Fixed-step methods implement [`FixedStepper`]: advance one step of size `h`
//! in place.  Adaptive methods ([`Dopri5`], the stiff [`Radau5`] and [`Bdf`]) implement
//! [`AdaptiveStepper`]: they choose `h`, and give a dense output over their last
//! accepted step, which the driver uses for output times and for locating events.
//! Each solver owns its workspace, so a step does not allocate.

// Index loops mirror the formulas (x[i] += h * k[i]) more clearly than iterator chains.
#![allow(clippy::needless_range_loop)]

pub mod backward_euler;
pub mod bdf;
pub mod dopri5;
pub mod euler;
pub mod radau5;
pub mod rk4;
pub mod semi_implicit_euler;
#[cfg(test)]
mod testing;

pub use backward_euler::BackwardEuler;
pub use bdf::Bdf;
pub use dopri5::Dopri5;
pub use euler::Euler;
pub use radau5::Radau5;
pub use rk4::Rk4;
pub use semi_implicit_euler::SemiImplicitEuler;

pub use crate::events::{
    Crossing, Direction, EventFunction, ReportedEvent, StopCondition, StopEvent, StopRule,
};

use crate::error::{NamedState, StepFailure, UnknownSolver};
use crate::model::SimSettings;
use crate::system::OdeSystem;
use std::sync::Arc;

/// Counters of an implicit method (zeros for explicit ones), summed over the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ImplicitStats {
    /// Newton iterations.
    pub newton_iterations: usize,
    /// LU factorisations of Newton matrices.
    pub factorizations: usize,
    /// Analytic Jacobians the method asked for (the driver's own count, from
    /// the system's evaluations, is what [`crate::integrate::RunSummary`] reports).
    pub jacobian_evaluations: usize,
    /// Jacobians computed by finite differences (the system had no analytic one).
    pub fd_jacobians: usize,
}

/// One step of a fixed-step method.
pub trait FixedStepper {
    /// Advance `x` from `t` to `t + h` in place.  On error `x` is unspecified;
    /// the driver keeps its own copy of the last good state.
    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        h: f64,
        x: &mut [f64],
    ) -> Result<(), StepFailure>;
    /// `f(t, x)` at the start of the last step, if the method evaluated it there
    /// (the driver's Hermite interpolant reuses it instead of evaluating it again).
    fn start_derivative(&self) -> Option<&[f64]> {
        None
    }
    /// Newton iterations, factorisations and Jacobians so far (zeros for explicit methods).
    fn implicit_stats(&self) -> ImplicitStats {
        ImplicitStats::default()
    }
}

/// Result of one accepted adaptive step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcceptedStep {
    /// Size of the accepted step (may be smaller than the one tried).
    pub h: f64,
    /// Proposed size of the next step.
    pub h_next: f64,
    /// Attempts rejected before this one was accepted.
    pub rejected: usize,
    /// Scaled error estimate of the accepted step (`<= 1`).
    pub error: f64,
}

/// An adaptive method, as the driver ([`crate::integrate::simulate`]) runs it: a
/// new one is wired by a [`SolverKind`] variant (with [`SolverKind::is_adaptive`])
/// and one match arm in `simulate`.
pub trait AdaptiveStepper {
    /// A starting step for a run from `(t0, x0)` over `span` (used when
    /// [`SolverOptions::step`] is `<= 0`).
    fn initial_step(
        &mut self,
        system: &dyn OdeSystem,
        t0: f64,
        x0: &[f64],
        span: f64,
    ) -> Result<f64, StepFailure>;
    /// Try `h`; on rejection shrink and retry until accepted; `x` becomes x(t + acc.h).
    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        x: &mut [f64],
        h: f64,
    ) -> Result<AcceptedStep, StepFailure>;
    /// The interpolant over the last accepted step.
    fn dense_output(&self, t: f64, out: &mut [f64]);
    /// The caller changed the state between steps (quaternion renormalisation).
    fn state_changed(&mut self) {}
    /// Newton iterations, factorisations, analytic and finite-difference Jacobians so far (zeros for explicit methods).
    fn implicit_stats(&self) -> ImplicitStats {
        ImplicitStats::default()
    }
}

/// The available methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolverKind {
    /// Forward Euler, order 1 (Listing 1).
    Euler,
    /// Semi-implicit (symplectic) Euler, order 1 (Listings 2, 4, 5).
    SemiImplicitEuler,
    /// Classic fourth-order Runge-Kutta.
    Rk4,
    /// Adaptive Dormand-Prince 5(4).
    Dopri5,
    /// Backward (implicit) Euler with Newton iterations, order 1, for stiff systems.
    BackwardEuler,
    /// Adaptive Radau IIA of order 5 (Hairer's RADAU5), for stiff systems.
    Radau5,
    /// Variable-order (1 to 5), variable-step BDF (Shampine & Reichelt's
    /// quasi-constant step form), for stiff systems.
    Bdf,
}

impl SolverKind {
    /// All solvers, in the order they are listed in messages.
    pub const ALL: [SolverKind; 7] = [
        SolverKind::Euler,
        SolverKind::SemiImplicitEuler,
        SolverKind::Rk4,
        SolverKind::Dopri5,
        SolverKind::BackwardEuler,
        SolverKind::Radau5,
        SolverKind::Bdf,
    ];

    /// Canonical name (as written in `simulate { solver: .. }`).
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Euler => "euler",
            SolverKind::SemiImplicitEuler => "semi_implicit_euler",
            SolverKind::Rk4 => "rk4",
            SolverKind::Dopri5 => "dopri5",
            SolverKind::BackwardEuler => "backward_euler",
            SolverKind::Radau5 => "radau5",
            SolverKind::Bdf => "bdf",
        }
    }

    /// Parse a solver name.  Case and `-` versus `_` do not matter, so
    /// `semi-implicit-euler` (CLI style) and `semi_implicit_euler` (DSL style) both work.
    pub fn from_name(name: &str) -> Result<SolverKind, UnknownSolver> {
        let normalized = name.trim().to_ascii_lowercase().replace('-', "_");
        SolverKind::ALL
            .into_iter()
            .find(|k| k.name() == normalized)
            .ok_or_else(|| UnknownSolver {
                name: name.to_string(),
                valid: SolverKind::ALL.map(|k| k.name()).join(", "),
            })
    }

    /// Nominal order of accuracy (global error ~ h^order; for bdf its highest order).
    pub fn order(self) -> u32 {
        match self {
            SolverKind::Euler | SolverKind::SemiImplicitEuler | SolverKind::BackwardEuler => 1,
            SolverKind::Rk4 => 4,
            SolverKind::Dopri5 | SolverKind::Radau5 | SolverKind::Bdf => 5,
        }
    }

    /// Whether the method chooses its own step size.
    pub fn is_adaptive(self) -> bool {
        matches!(
            self,
            SolverKind::Dopri5 | SolverKind::Radau5 | SolverKind::Bdf
        )
    }
}

impl std::fmt::Display for SolverKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for SolverKind {
    type Err = UnknownSolver;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SolverKind::from_name(s)
    }
}

/// Called with the fraction of the time span done, in `[0, 1]`.
pub type ProgressHook = Arc<dyn Fn(f64) + Send + Sync>;

/// Settings shared by all solvers.  Fields a solver does not use are ignored.
#[derive(Clone)]
pub struct SolverOptions {
    /// Fixed step for fixed-step solvers (when it does not divide the span, the
    /// last step is shortened to end at `t_end`); initial step for `dopri5`
    /// (`<= 0`: automatic).
    pub step: f64,
    /// End time (absolute, not a duration).
    pub t_end: f64,
    /// Absolute tolerance (dopri5).
    pub atol: f64,
    /// Relative tolerance (dopri5).
    pub rtol: f64,
    /// Smallest step before dopri5 reports a step-size underflow.
    pub h_min: f64,
    /// Largest step dopri5 may take.
    pub h_max: f64,
    /// Step-size controller safety factor (dopri5).
    pub safety: f64,
    /// Smallest factor by which one step may shrink the step size (dopri5).
    pub min_factor: f64,
    /// Largest factor by which one step may grow the step size (dopri5).
    pub max_factor: f64,
    /// Most steps an adaptive run may take (accepted + rejected).
    pub max_steps: usize,
    /// Newton iterations per backward-Euler step before giving up.
    pub max_newton_iter: usize,
    /// Newton converges when every `|dx_i| <= newton_tol * max(1, |x_i|)`.
    pub newton_tol: f64,
    /// Sample spacing.  `None`: every step is sampled.  Otherwise the samples are
    /// at `t0 + k * output_interval`: fixed-step solvers whose step divides the
    /// interval sample every `round(output_interval / step)` steps (the step's own
    /// state, labelled `t0 + k h`); for other intervals they interpolate (cubic
    /// Hermite, see [`crate::events::Hermite`]), and adaptive solvers use their
    /// dense output.  The final state is always sampled.
    pub output_interval: Option<f64>,
    /// Events: conditions that end the run early (sample-based or located) and
    /// located events that are only reported (see [`crate::events`]).
    pub events: Vec<StopEvent>,
    /// Progress callback (the runtime calls it at most about 1000 times per run).
    pub progress: Option<ProgressHook>,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            step: 1e-3,
            t_end: 1.0,
            atol: 1e-8,
            rtol: 1e-6,
            h_min: 1e-12,
            h_max: f64::INFINITY,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            max_steps: 10_000_000,
            max_newton_iter: 20,
            newton_tol: 1e-10,
            output_interval: None,
            events: Vec::new(),
            progress: None,
        }
    }
}

impl std::fmt::Debug for SolverOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolverOptions")
            .field("step", &self.step)
            .field("t_end", &self.t_end)
            .field("atol", &self.atol)
            .field("rtol", &self.rtol)
            .field("h_min", &self.h_min)
            .field("h_max", &self.h_max)
            .field("safety", &self.safety)
            .field("min_factor", &self.min_factor)
            .field("max_factor", &self.max_factor)
            .field("max_steps", &self.max_steps)
            .field("max_newton_iter", &self.max_newton_iter)
            .field("newton_tol", &self.newton_tol)
            .field("output_interval", &self.output_interval)
            .field("events", &self.events)
            .field("progress", &self.progress.as_ref().map(|_| "<fn>"))
            .finish()
    }
}

impl SolverOptions {
    /// Defaults with the given step and end time.
    pub fn new(step: f64, t_end: f64) -> Self {
        SolverOptions {
            step,
            t_end,
            ..Default::default()
        }
    }

    /// The model's declared solver, step and end time.
    pub fn from_settings(settings: &SimSettings) -> Result<(SolverKind, Self), UnknownSolver> {
        let kind = SolverKind::from_name(settings.solver)?;
        Ok((kind, SolverOptions::new(settings.step, settings.t_end)))
    }

    /// Set the tolerances (dopri5).
    pub fn with_tolerances(mut self, atol: f64, rtol: f64) -> Self {
        self.atol = atol;
        self.rtol = rtol;
        self
    }

    /// Sample at a fixed interval instead of every step.
    pub fn with_output_interval(mut self, dt: f64) -> Self {
        self.output_interval = Some(dt);
        self
    }

    /// Add a stop event with the sample-based rule ([`StopRule::AtSample`]): the
    /// run stops at the first sample (step end) where `condition` holds.
    pub fn with_stop_event(
        self,
        name: impl Into<String>,
        condition: impl Fn(f64, &[f64]) -> bool + Send + Sync + 'static,
    ) -> Self {
        self.with_event(StopEvent::at_sample(name, condition))
    }

    /// Add a located stop event: the run ends where `g` crosses zero in `direction`.
    pub fn with_located_stop(
        self,
        name: impl Into<String>,
        direction: Direction,
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        self.with_event(StopEvent::located(name, direction, g))
    }

    /// Add a located event that is only reported ([`crate::integrate::RunSummary::events`]).
    pub fn with_reported_event(
        self,
        name: impl Into<String>,
        direction: Direction,
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        self.with_event(StopEvent::reported(name, direction, g))
    }

    /// Add an event.
    pub fn with_event(mut self, event: StopEvent) -> Self {
        self.events.push(event);
        self
    }

    /// Set the progress callback.
    pub fn with_progress(mut self, hook: impl Fn(f64) + Send + Sync + 'static) -> Self {
        self.progress = Some(Arc::new(hook));
        self
    }
}

/// `true` if every entry is finite.
pub(crate) fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// A [`StepFailure::NonFiniteDerivative`] if `dx = f(t, x)` has a NaN or infinite
/// entry (the names are looked up only then).
pub(crate) fn check_derivative(
    system: &dyn OdeSystem,
    t: f64,
    x: &[f64],
    dx: &[f64],
) -> Result<(), StepFailure> {
    if all_finite(dx) {
        return Ok(());
    }
    let names = system.state_names();
    Err(StepFailure::NonFiniteDerivative {
        t,
        state: NamedState::new(&names, x),
        derivative: NamedState::new(&names, dx),
    })
}

/// A [`StepFailure::NonFiniteJacobian`] naming the columns of `jac`, the Jacobian at
/// `(t, x)`, that have a NaN or infinite entry (the names are looked up only then).
pub(crate) fn check_jacobian(
    system: &dyn OdeSystem,
    t: f64,
    x: &[f64],
    jac: &nalgebra::DMatrix<f64>,
) -> Result<(), StepFailure> {
    if jac.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let names = system.state_names();
    let columns = (0..jac.ncols())
        .filter(|&j| !jac.column(j).iter().all(|v| v.is_finite()))
        .map(|j| names.get(j).cloned().unwrap_or_else(|| format!("x{j}")))
        .collect();
    Err(StepFailure::NonFiniteJacobian {
        t,
        state: NamedState::new(&names, x),
        columns,
    })
}

/// The initial-step heuristic's Euler step `h0` ended at a state the right-hand side
/// refused (`e`): a refusal starts the run from that small step (the first attempt
/// then shortens it as any refused step), any other error is the run's.
pub(crate) fn first_step_after(e: crate::ModelError, h0: f64) -> Result<f64, StepFailure> {
    if e.is_state_refusal() {
        Ok(h0)
    } else {
        Err(e.into())
    }
}

/// The step fell below its minimum: refused by the model ([`StepFailure::Refused`])
/// if the last attempt's trial stages were, else a [`StepFailure::StepSizeUnderflow`].
pub(crate) fn underflow(
    h: f64,
    h_min: f64,
    error_estimate: f64,
    x: &[f64],
    refused: Option<crate::ModelError>,
) -> StepFailure {
    match refused {
        Some(cause) => StepFailure::Refused {
            h,
            h_min,
            cause: Box::new(cause),
        },
        None => StepFailure::StepSizeUnderflow {
            h,
            h_min,
            error_estimate,
            max_abs_state: max_abs(x),
        },
    }
}

/// Largest `|x_i|` (for reporting how large a state has grown).
pub(crate) fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| f64::max(m, v.abs()))
}
