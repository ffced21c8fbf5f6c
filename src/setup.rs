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
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_parse_and_reject_garbage() {
        assert_eq!(
            parse_assignment(" m1 = 2.5").unwrap(),
            ("m1".to_string(), 2.5)
        );
        assert!(matches!(
            parse_assignment("m1"),
            Err(SetupError::NotAnAssignment(_))
        ));
        assert!(matches!(
            parse_assignment("=1"),
            Err(SetupError::NotAnAssignment(_))
        ));
        assert!(matches!(
            parse_assignment("m1=abc"),
            Err(SetupError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_assignment("m1=inf"),
            Err(SetupError::NotFinite { .. })
        ));
    }

    #[test]
    fn names_are_checked() {
        let mut arm = model_by_name("arm").unwrap();
        apply_params(arm.as_mut(), [("m2", 5.0)]).unwrap();
        assert_eq!(arm.param("m2").unwrap(), 5.0);
        let e = apply_params(arm.as_mut(), [("mass", 5.0)]).unwrap_err();
        assert!(e.to_string().contains("`mass`") && e.to_string().contains("m1, m2"));
        let x = initial_state(arm.as_ref(), [("phi2_dot", -3.0)]).unwrap();
        assert_eq!(x, vec![1.0, 1.0, 0.0, -3.0]);
        assert!(initial_state(arm.as_ref(), [("phi3", 0.0)]).is_err());
        let u = constant_inputs(arm.as_ref(), [("M_elbow", 2.0)]).unwrap();
        assert_eq!(u, vec![0.0, 2.0]);
        assert!(constant_inputs(arm.as_ref(), [("M_knee", 2.0)]).is_err());
        assert!(model_by_name("leg").is_err());
    }
}
