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
    #[error("{0}")]
    Other(String),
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
    #[error("step size underflow: h = {h:e} below minimum {h_min:e} (the solution may be singular here)")]
    StepSizeUnderflow {
        h: f64,
        h_min: f64,
        /// Scaled error of the last rejected attempt (NaN if the proposed step
        /// was already too small to try).
        error_estimate: f64,
    },
    #[error("more than {max_steps} steps")]
    TooManySteps { max_steps: usize },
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
#[error("{solver} failed in step {step} from t = {t} with h = {h:e}: {cause}; state at t: {state}")]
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
