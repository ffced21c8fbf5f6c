//! biomotion runtime: integrate the equations of motion that `biomotion-codegen`
//! generates.
//!
//! - [`model`]: the [`Model`] trait generated models implement.
//! - [`system`]: [`OdeSystem`], what solvers integrate; [`ModelSystem`] binds a
//!   model to its [`Inputs`]; finite-difference Jacobians.
//! - [`solver`]: one file per method, [`SolverKind`], [`SolverOptions`].
//! - [`integrate`]: the driver [`simulate`], sample sinks, dense output at output
//!   times, solver statistics.
//! - [`events`]: stop and reported events, sample-based or located by root finding
//!   on the solver's interpolant.
//! - [`ldlt`]: `M x = f` for the mass matrix by `L D L^T` (no square roots).
//! - [`rnea_derivatives`]: the pair products of the analytical inverse-dynamics
//!   derivatives (mass matrix, `d tau/d q`, `d tau/d u`) from generated per-speed terms.
//! - [`state_jacobian`]: the Jacobian of a generated model's state derivative from
//!   its inverse-dynamics partials (`-M^-1 d tau/d x`).
//! - [`mod@step_halving`]: the chapter's accuracy check (rerun with `h/2`).
//! - [`csv_sink`]: CSV output flushed row by row.
//! - [`optimize`]: Nelder–Mead (Matlab's `fmins`) and simulated annealing over argmin.
//! - [`muscle`]: Hill-type muscle elements (SEE/PEE springs, force-length,
//!   force-velocity with an eccentric branch, activation dynamics).
//! - [`generated_model`]: `impl_model!`, the part of every generated model's `impl Model`
//!   that is the same for all.
//! - [`reactions`]: joint reaction forces as models report them.
//! - [`test_problems`]: problems with known solutions for tests.
//! - [`wrapping`]: muscle-path wraps computed at run time (the ellipsoid), as jets of
//!   the length and its derivatives.

pub mod csv_sink;
pub mod error;
pub mod events;
#[cfg(test)]
mod fixture_json;
pub mod generated_model;
pub mod induced;
pub mod inertia;
pub mod input_table;
pub mod integrate;
pub mod lanes;
pub mod ldlt;
pub mod model;
pub mod muscle;
pub mod optimize;
pub mod quaternion;
pub mod reactions;
pub mod rnea_derivatives;
pub mod solver;
pub mod spatial;
pub mod spline;
pub mod state_jacobian;
pub mod step_halving;
pub mod system;
pub mod test_problems;
pub mod work;
pub mod wrapping;

pub use csv_sink::{CsvSink, Truncate};
pub use error::{
    ModelError, NamedState, Rollback, SimulationError, SinkError, StepError, StepFailure,
    UnknownSolver,
};
pub use events::{Crossing, Direction, EventFunction, ReportedEvent, StopRule};
pub use input_table::{
    BindOptions, BoundTable, InputTable, InputTableError, Interpolant, Interpolation, MissingInputs,
};
pub use integrate::{
    fixed_grid, simulate, validate_options, FnSink, LastSample, RunSummary, SampleSink, StopReason,
    Tee, Trajectory,
};
pub use model::{Model, ParamInfo, SimSettings};
pub use solver::{
    AcceptedStep, AdaptiveStepper, ImplicitStats, ProgressHook, SolverKind, SolverOptions,
    StopCondition, StopEvent,
};
pub use step_halving::{
    converged_step, estimate_order, step_halving, ConvergedStep, OrderEstimate, StepHalvingError,
    StepHalvingReport,
};
pub use system::{
    finite_difference_jacobian, jacobian_mismatch, Counted, Inputs, ModelSystem, OdeSystem,
};
