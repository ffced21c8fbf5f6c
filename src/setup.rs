//! Setting up a run from user-supplied names: parameters, initial state entries and
//! constant inputs given as `NAME=VALUE`.  Unknown names are errors that list the
//! valid ones, so a typo on the command line or in a JSON file is easy to fix.

use crate::runtime::{Model, ModelError};

/// A problem with a user-supplied name or value.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SetupError {
    #[error("unknown model `{name}` (models: {known})")]
    UnknownModel { name: String, known: String },
    #[error("expected NAME=VALUE, got `{0}`")]
    NotAnAssignment(String),
    #[error("`{name}`: `{value}` is not a number")]
    NotANumber { name: String, value: String },
    #[error("`{name}` must be finite, got {value}")]
    NotFinite { name: String, value: f64 },
    #[error("model `{model}` has no parameter `{name}` (parameters: {known})")]
    UnknownParameter {
        model: String,
        name: String,
        known: String,
    },
    #[error("model `{model}` has no state `{name}` (states: {known})")]
    UnknownState {
        model: String,
        name: String,
        known: String,
    },
    #[error("model `{model}` has no input `{name}` (inputs: {known})")]
    UnknownInput {
        model: String,
        name: String,
        known: String,
    },
    #[error("model `{model}`: {cause}")]
    Model { model: String, cause: ModelError },
    #[error("model `{model}`: the initial state's {cause}")]
    InitialState { model: String, cause: ModelError },
}

/// The model called `name`, with its default parameters.
pub fn model_by_name(name: &str) -> Result<Box<dyn Model>, SetupError> {
    crate::models::by_name(name).ok_or_else(|| SetupError::UnknownModel {
        name: name.to_string(),
        known: crate::models::NAMES.join(", "),
    })
}

/// Parse `NAME=VALUE` (spaces around either side are ignored).
pub fn parse_assignment(s: &str) -> Result<(String, f64), SetupError> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| SetupError::NotAnAssignment(s.to_string()))?;
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() {
        return Err(SetupError::NotAnAssignment(s.to_string()));
    }
    let v: f64 = value.parse().map_err(|_| SetupError::NotANumber {
        name: name.to_string(),
        value: value.to_string(),
    })?;
    if !v.is_finite() {
        return Err(SetupError::NotFinite {
            name: name.to_string(),
            value: v,
        });
    }
    Ok((name.to_string(), v))
}

/// Set parameters by name, in order.
pub fn apply_params<'a>(
    model: &mut dyn Model,
    assignments: impl IntoIterator<Item = (&'a str, f64)>,
) -> Result<(), SetupError> {
    for (name, value) in assignments {
        let known: Vec<&str> = model.params_info().iter().map(|p| p.name).collect();
        if !known.contains(&name) {
            return Err(SetupError::UnknownParameter {
                model: model.name().to_string(),
                name: name.to_string(),
                known: known.join(", "),
            });
        }
        model
            .set_param(name, value)
            .map_err(|cause| SetupError::Model {
                model: model.name().to_string(),
                cause,
            })?;
    }
    // the declaration's rules (masses positive, ...) hold for the values as set
    model.check_params().map_err(|cause| SetupError::Model {
        model: model.name().to_string(),
        cause,
    })
}

/// The model's declared initial state with some entries replaced by name
/// (`phi1`, `phi1_dot`, ...).
pub fn initial_state<'a>(
    model: &dyn Model,
    assignments: impl IntoIterator<Item = (&'a str, f64)>,
) -> Result<Vec<f64>, SetupError> {
    let names = model.state_names();
    let mut x = model.default_state();
    for (name, value) in assignments {
        let i = names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| SetupError::UnknownState {
                model: model.name().to_string(),
                name: name.to_string(),
                known: names.join(", "),
            })?;
        x[i] = value;
    }
    // fiber lengths positive, activations in [0, 1]
    crate::runtime::muscle::physical_state::check(model, &x).map_err(|cause| {
        SetupError::InitialState {
            model: model.name().to_string(),
            cause,
        }
    })?;
    Ok(x)
}

/// Constant input vector: every input 0 except those given by name.
pub fn constant_inputs<'a>(
    model: &dyn Model,
    assignments: impl IntoIterator<Item = (&'a str, f64)>,
) -> Result<Vec<f64>, SetupError> {
    let names = model.input_names();
    let mut u = vec![0.0; names.len()];
    for (name, value) in assignments {
        let i = names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| SetupError::UnknownInput {
                model: model.name().to_string(),
                name: name.to_string(),
                known: if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                },
            })?;
        u[i] = value;
    }
    Ok(u)
}
