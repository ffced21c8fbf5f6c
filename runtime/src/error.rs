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
    StateLength { model: &'static str, expected: usize, got: usize },
    #[error("inputs have {got} entries, model `{model}` needs {expected}")]
    InputLength { model: &'static str, expected: usize, got: usize },
    #[error("{0}")]
    Other(String),
}
