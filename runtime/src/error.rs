//! Errors of the runtime: what went wrong, and where (time, step, state).

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    #[error("unknown parameter `{name}` (known: {known})")]
    UnknownParameter { name: String, known: String },
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFiniteParameter { name: String, value: f64 },
    #[error("mass matrix is not positive definite at q = {q:?} (check masses and inertias)")]
    SingularMassMatrix { q: Vec<f64> },
    #[error("state has {got} entries, model `{model}` needs {expected}")]
    StateLength {
        model: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("inputs have {got} entries, model `{model}` needs {expected}")]
    InputLength {
        model: &'static str,
        expected: usize,
        got: usize,
    },
    /// A Hill muscle with `eccentric: abort` was loaded beyond its isometric force
    /// (the listings' "cannot do eccentric").  `force` is the force the CE must
    /// carry (`F_SEE - F_PEE`), `f0` the isometric CE force `A F0` it exceeds.
    #[error("muscle `{muscle}`: force {force} N exceeds the isometric force {f0} N (the muscle cannot do eccentric work with `eccentric: abort`)")]
    Eccentric {
        muscle: &'static str,
        force: f64,
        f0: f64,
    },
    #[error("muscle `{muscle}`: parameter `{field}` = {value} is invalid (must be {requirement})")]
    InvalidMuscleParameter {
        muscle: &'static str,
        field: &'static str,
        value: f64,
        requirement: &'static str,
    },
    /// A parameter value breaks one of the declaration's rules (a segment's mass must
    /// be positive, ...): `what` names the quantity and the parameters it is made of.
    #[error("{what} = {value} {requirement} (check the parameters {params})")]
    InvalidParameter {
        what: String,
        value: f64,
        requirement: &'static str,
        params: String,
    },
    /// A coordinate left the range over which a muscle's length holds (`valid: [..]`,
    /// a regression's fitted range): see [`crate::muscle::valid_range`].
    #[error("muscle `{muscle}`: its length holds for `{coordinate}` from {from} to {to}, but `{coordinate}` = {value}")]
    OutsideValidRange {
        muscle: &'static str,
        coordinate: &'static str,
        value: f64,
        from: f64,
        to: f64,
    },
    /// [`crate::system::ModelSystem::outputs`] computed a NaN or infinite output
    /// (typically a diverged run: a finite state whose kinetic energy overflows).
    #[error("output `{output}` is not finite ({value:?}) at t = {t}; state: {state}")]
    NonFiniteOutput {
        output: String,
        value: f64,
        t: f64,
        state: NamedState,
    },
    /// A muscle state outside what it can physically be (a fiber length that is not
    /// positive, an initial activation outside [0, 1]), named as the state vector
    /// names it.  At a solver's trial state, a refusal the solver retries.
    #[error("muscle state `{state}` = {value} {requirement}")]
    MuscleState {
        state: String,
        value: f64,
        requirement: &'static str,
    },
    /// An input table was read outside its time range: the run outlasts the
    /// table, which no shorter step changes.
    #[error("{0}")]
    InputTable(String),
    #[error("{0}")]
    Other(String),
}

impl ModelError {
    /// Whether the error is the model refusing the state it was given (a muscle
    /// outside its curves, a coordinate outside a length's range, a singular mass
    /// matrix, a non-finite result), which a solver meeting it at a trial state
    /// (a Runge-Kutta stage, a Newton iterate) answers with a shorter step, as
    /// CVODE does with a right-hand side's recoverable error.  The others (wrong
    /// lengths, bad parameters) hold at every state, so no step can help.
    pub fn is_state_refusal(&self) -> bool {
        match self {
            ModelError::SingularMassMatrix { .. }
            | ModelError::Eccentric { .. }
            | ModelError::OutsideValidRange { .. }
            | ModelError::NonFiniteOutput { .. }
            | ModelError::MuscleState { .. }
            | ModelError::Other(_) => true,
            ModelError::UnknownParameter { .. }
            | ModelError::NonFiniteParameter { .. }
            | ModelError::StateLength { .. }
            | ModelError::InputLength { .. }
            | ModelError::InputTable(_)
            | ModelError::InvalidMuscleParameter { .. }
            | ModelError::InvalidParameter { .. } => false,
        }
    }
}

/// A state with its component names, printed as `name = value, ...` so an error
/// message shows which coordinate went wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedState {
    pub names: Vec<String>,
    pub values: Vec<f64>,
}

impl NamedState {
    pub fn new(names: &[String], values: &[f64]) -> Self {
        NamedState {
            names: names.to_vec(),
            values: values.to_vec(),
        }
    }

    /// Names of the components that are NaN or infinite.
    pub fn non_finite(&self) -> Vec<&str> {
        self.names
            .iter()
            .zip(&self.values)
            .filter(|(_, v)| !v.is_finite())
            .map(|(n, _)| n.as_str())
            .collect()
    }
}

impl std::fmt::Display for NamedState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[")?;
        for (i, v) in self.values.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            // Names may be missing when a system reports fewer names than states.
            match self.names.get(i) {
                Some(n) => write!(f, "{n} = {v:?}")?,
                None => write!(f, "x{i} = {v:?}")?,
            }
        }
        write!(f, "]")
    }
}

/// Why one step could not be taken (the driver adds where: time, step, state).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepFailure {
    #[error("right-hand side failed: {0}")]
    Model(#[from] ModelError),
    #[error("state became non-finite at t = {t} ({}): {state}", .state.non_finite().join(", "))]
    NonFinite { t: f64, state: NamedState },
    #[error("Newton iteration did not converge in {iterations} iterations (last scaled update {last_update:e})")]
    NewtonNoConvergence { iterations: usize, last_update: f64 },
    #[error("Newton matrix I - h J is singular")]
    SingularNewtonMatrix,
    /// The right-hand side returned NaN or infinite derivatives at a finite state
    /// (no step size can help: the derivative at the state itself is not finite).
    /// `t` and `state` are where it was evaluated; `derivative` is what it returned.
    #[error("right-hand side is not finite at t = {t} (d/dt of {}): derivative {derivative} at state {state}", .derivative.non_finite().join(", "))]
    NonFiniteDerivative {
        t: f64,
        state: NamedState,
        derivative: NamedState,
    },
    /// Backward Euler: the Jacobian (analytic or finite-difference) has NaN or
    /// infinite entries at a finite state whose derivative is finite, and the
    /// Newton update came out non-finite.
    #[error("Jacobian is not finite at t = {t} (columns {}): state {state}", .columns.join(", "))]
    NonFiniteJacobian {
        t: f64,
        state: NamedState,
        /// Names of the state components whose Jacobian column is not finite.
        columns: Vec<String>,
    },
    #[error("step size underflow: h = {h:e} below minimum {h_min:e}: {}", underflow_cause(*.error_estimate, *.max_abs_state))]
    StepSizeUnderflow {
        h: f64,
        h_min: f64,
        /// Scaled error of the last rejected attempt: NaN if the proposed step
        /// was already too small to try, infinite if the attempt produced NaN or
        /// infinite stages (overflow inside the step).
        error_estimate: f64,
        /// Largest `|x_i|` of the state the step started from.
        max_abs_state: f64,
    },
    #[error("more than {max_steps} steps")]
    TooManySteps { max_steps: usize },
    /// The right-hand side refused the trial states of every attempt down to the
    /// smallest step (see [`ModelError::is_state_refusal`]): the last refusal.
    #[error("the model refused the trial states of every step down to h = {h:e} (minimum {h_min:e}): {cause}")]
    Refused {
        h: f64,
        h_min: f64,
        cause: Box<ModelError>,
    },
}

impl StepFailure {
    /// The model's refusal of a trial state, if this failure is one: what a solver
    /// answers with a shorter step.
    pub fn refusal(self) -> Result<ModelError, StepFailure> {
        match self {
            StepFailure::Model(e) if e.is_state_refusal() => Ok(e),
            other => Err(other),
        }
    }
}

/// A state component beyond this (in SI units: metres, radians, seconds) is no
/// movement a model describes but a diverged run.
pub const DIVERGED_MAGNITUDE: f64 = 1e15;

/// What a failure at a state beyond [`DIVERGED_MAGNITUDE`] means: the run diverged
/// before the model refused a state (a singular mass matrix at `q = 1e111` is the
/// divergence's symptom, not its cause).  A step-size underflow says so itself.
fn diverged(state: &NamedState, cause: &StepFailure) -> String {
    let largest = state.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let says_so = matches!(
        cause,
        StepFailure::StepSizeUnderflow { .. } | StepFailure::NonFinite { .. }
    );
    if !says_so && !(largest <= DIVERGED_MAGNITUDE) {
        format!(" (the run diverged: the state has grown to |x| = {largest:e}; check the initial state, the step and the tolerances)")
    } else {
        String::new()
    }
}

/// States larger than this in magnitude are reported as a blow-up, not as a
/// singularity, when dopri5's step size underflows.
pub const BLOW_UP_MAGNITUDE: f64 = 1e100;

/// Why dopri5's step size underflowed, from the last error estimate and the size
/// of the state: a state beyond [`BLOW_UP_MAGNITUDE`] means the solution blew up
/// (typically an unstable run, e.g. with loose tolerances) and the steps shrink
/// because the trial stages overflow, not because of a singularity.
fn underflow_cause(error_estimate: f64, max_abs_state: f64) -> String {
    if !max_abs_state.is_finite() || max_abs_state > BLOW_UP_MAGNITUDE {
        let overflow = if error_estimate == f64::INFINITY {
            " and the trial steps overflow"
        } else {
            ""
        };
        format!(
            "the solution blew up (largest |state| = {max_abs_state:e}){overflow}; \
             check the model, the initial state and the tolerances"
        )
    } else if error_estimate == f64::INFINITY {
        format!(
            "every trial step gives NaN or infinite values (largest |state| = {max_abs_state:e}): \
             the right-hand side overflows near this state"
        )
    } else if error_estimate.is_nan() {
        format!(
            "the proposed step is already below the minimum (largest |state| = {max_abs_state:e}): \
             the solution may be singular here"
        )
    } else {
        format!(
            "the error estimate {error_estimate:e} stays above the tolerance \
             (largest |state| = {max_abs_state:e}): the solution may be singular here"
        )
    }
}

/// How a failed CSV row write was cleaned up.
#[derive(Debug)]
pub enum Rollback {
    /// The destination was cut back to `bytes` bytes: the header and the `rows`
    /// complete data rows written before the failure, nothing of the failed row.
    Done { rows: usize, bytes: u64 },
    /// Cutting the destination back to `bytes` bytes failed too: the file may end
    /// in a partial row.
    Failed { bytes: u64, error: std::io::Error },
    /// The writer cannot be truncated (see [`crate::csv_sink::Truncate`]): the
    /// failed row may be partly written.
    Unsupported,
}

impl std::fmt::Display for Rollback {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rollback::Done { rows, bytes } => write!(
                f,
                "the output was cut back to the header and {rows} complete rows ({bytes} bytes)"
            ),
            Rollback::Failed { bytes, error } => write!(
                f,
                "cutting the output back to {bytes} bytes failed too ({error}): it may end in a partial row"
            ),
            Rollback::Unsupported => {
                write!(f, "the writer cannot be truncated: the row may be partly written")
            }
        }
    }
}

/// A sample sink could not store a sample.
#[derive(Debug, Error)]
pub enum SinkError {
    #[error("I/O error: {0}")]
    Io(#[from] std::io::Error),
    #[error("CSV error: {0}")]
    Csv(#[from] csv::Error),
    #[error("computing outputs failed: {0}")]
    Output(#[from] ModelError),
    /// An output column would be NaN or infinite; the row is not written (the
    /// rows before it are).
    #[error("output `{column}` is not finite ({value:?}) at t = {t}; state: {state}")]
    NonFiniteOutput {
        column: String,
        value: f64,
        t: f64,
        state: NamedState,
    },
    /// Writing a row (row 0: the header) failed; `rollback` says what the output
    /// holds now.
    #[error("writing {} failed: {source}; {rollback}", if *.row == 0 { "the CSV header".to_string() } else { format!("CSV row {}", .row) })]
    Write {
        row: usize,
        #[source]
        source: std::io::Error,
        rollback: Rollback,
    },
    #[error("{0}")]
    Other(String),
}

/// A solver name that [`crate::solver::SolverKind::from_name`] does not know.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("unknown solver `{name}` (valid: {valid})")]
pub struct UnknownSolver {
    pub name: String,
    pub valid: String,
}

/// A simulation run failed.  Samples computed before the failure have already
/// been handed to the sink.
#[derive(Debug, Error)]
pub enum SimulationError {
    #[error("invalid solver options: {0}")]
    InvalidOptions(String),
    /// An initial state a run refuses to start from (a quaternion not of unit length).
    #[error("invalid initial state: {0}")]
    InitialState(String),
    #[error("initial state has {got} entries, the system needs {expected}")]
    StateLength { expected: usize, got: usize },
    #[error("initial state is not finite ({}): {state}", .state.non_finite().join(", "))]
    NonFiniteInitialState { state: NamedState },
    /// A step failed (boxed: it carries the state, and keeps `Result`s small).
    #[error(transparent)]
    Step(Box<StepError>),
    #[error("sample sink failed at t = {t}: {source}")]
    Sink {
        t: f64,
        #[source]
        source: SinkError,
    },
}

/// Where and why a step failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{solver} failed in step {step} from t = {t} with h = {h:e}: {cause}{}; state at t: {state}", diverged(.state, .cause))]
pub struct StepError {
    pub solver: &'static str,
    /// Number of the failing step (1-based: the first step is step 1).
    pub step: usize,
    /// Start time of the failing step (the time of `state`).
    pub t: f64,
    /// Step size of the failing step (last attempted size for adaptive solvers).
    pub h: f64,
    /// Last good state, at `t`.
    pub state: NamedState,
    pub cause: StepFailure,
}

impl SimulationError {
    /// The failed step, if this error is one.
    pub fn step_error(&self) -> Option<&StepError> {
        match self {
            SimulationError::Step(e) => Some(e),
            _ => None,
        }
    }
    /// The underlying step failure, if this error is one.
    pub fn step_failure(&self) -> Option<&StepFailure> {
        self.step_error().map(|e| &e.cause)
    }
}
