//! Evaluate a model's dynamics at given states, JSON in and JSON out
//! (`biomotion dynamics MODEL --input FILE.json`).
//!
//! Input:
//! ```json
//! {"params": {"m2": 5.0}, "states": [{"q": [1.0, 1.0], "u": [0.0, 10.0], "inputs": [0.0, 0.0]}]}
//! ```
//! `params` is optional (missing parameters keep their defaults), `inputs` is optional
//! per state (zeros).  `q` has the model's `nq` coordinates and `u` its `nv` speeds
//! (fewer than the coordinates by one per unit quaternion of a ball or free joint).
//! Models with states beyond `[q, u]` take them from an optional `extra` array
//! (default: the declared initial values): each muscle's `L_CE` (positive, metres)
//! and, with activation dynamics, `A` (in `[0, 1]`), in the order of the model's
//! state names.  A state is held to the rules a run's initial state keeps: a ball or
//! free joint's quaternion of unit length (within 1e-9), physical muscle states.
//!
//! Output: `{"model", "coordinates", "speeds", "results": [{"mass_matrix" (nv x nv),
//! "forcing", "accelerations" (u'), "kinetic_energy", "potential_energy",
//! "joint_reactions"}]}`, one result per state, computed through the [`Model`] trait;
//! `joint_reactions` (models up to the symbolic size) lists per joint its reaction on
//! the child: `joint`, `point` (the joint's centre on the child, ground), and `force`
//! and `moment` (about the point) in `ground`, `child` and `parent` components.

use crate::runtime::reactions::ReactionFrame;
use crate::runtime::{Model, ModelError};
use crate::setup::{apply_params, model_by_name, SetupError};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The request.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsRequest {
    #[serde(default)]
    pub params: BTreeMap<String, f64>,
    pub states: Vec<StateInput>,
}

/// One state to evaluate.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StateInput {
    pub q: Vec<f64>,
    pub u: Vec<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inputs: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra: Option<Vec<f64>>,
}

/// The answer.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct DynamicsResponse {
    pub model: String,
    pub coordinates: Vec<String>,
    /// the speeds `u` (the coordinates' rates, or a ball or free joint's declared
    /// angular and linear velocities)
    #[serde(default)]
    pub speeds: Vec<String>,
    pub results: Vec<DynamicsResult>,
}

/// Dynamics at one state.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct DynamicsResult {
    pub mass_matrix: Vec<Vec<f64>>,
    pub forcing: Vec<f64>,
    pub accelerations: Vec<f64>,
    pub kinetic_energy: f64,
    pub potential_energy: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint_reactions: Vec<ReactionResult>,
}

/// One joint's reaction on its child (`Model::joint_reactions`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct ReactionResult {
    pub joint: String,
    pub point: Vec<f64>,
    /// per frame (`ground`, `child`, `parent`): the force
    pub force: BTreeMap<String, Vec<f64>>,
    /// per frame: the moment about `point`
    pub moment: BTreeMap<String, Vec<f64>>,
}

/// What can go wrong.
#[derive(Debug, thiserror::Error)]
pub enum DynamicsError {
    #[error("invalid JSON input: {0}")]
    Json(serde_json::Error),
    #[error(transparent)]
    Setup(#[from] SetupError),
    #[error(
        "states[{index}].{field} has {got} entries, model `{model}` needs {expected} ({names})"
    )]
    Length {
        index: usize,
        field: &'static str,
        model: String,
        expected: usize,
        got: usize,
        names: String,
    },
    #[error("\"states\" is empty: give at least one state")]
    NoStates,
    #[error("the results of {states} states would be about {} MB, more than the limit of {} MB; raise --max-output-mb or give fewer states", crate::number::rounded(*megabytes, 3), crate::number::number(*limit))]
    TooLarge {
        states: usize,
        megabytes: f64,
        limit: f64,
    },
    #[error("writing the results failed: {0}")]
    Output(String),
    #[error("states[{index}]: {cause}")]
    Model { index: usize, cause: ModelError },
    /// a state a run would refuse to start from (a quaternion not of unit length)
    #[error("states[{index}]: {message}")]
    State { index: usize, message: String },
    #[error("states[{index}]: {what} is not finite ({value}) at {state}; the state is out of the model's range")]
    NonFinite {
        index: usize,
        what: String,
        value: f64,
        state: String,
    },
    #[error("states[{index}]: {field} has a non-finite entry ({names})")]
    NonFiniteInput {
        index: usize,
        field: &'static str,
        names: String,
    },
}

/// Parse a request from JSON text.
pub fn parse_request(json: &str) -> Result<DynamicsRequest, DynamicsError> {
    serde_json::from_str(json).map_err(DynamicsError::Json)
}

/// Evaluate `request` for the model called `model_name`.
pub fn evaluate_by_name(
    model_name: &str,
    request: &DynamicsRequest,
) -> Result<DynamicsResponse, DynamicsError> {
    evaluate(
        model_with_params(model_name, request)?.as_ref(),
        &request.states,
    )
}

/// The model called `model_name` with the request's parameters.
fn model_with_params(
    model_name: &str,
    request: &DynamicsRequest,
) -> Result<Box<dyn Model>, DynamicsError> {
    let mut model = model_by_name(model_name)?;
    apply_params(
        model.as_mut(),
        request.params.iter().map(|(k, v)| (k.as_str(), *v)),
    )?;
    Ok(model)
}

/// Evaluate the dynamics of `model` (with its current parameters) at `states`.
pub fn evaluate(
    model: &dyn Model,
    states: &[StateInput],
) -> Result<DynamicsResponse, DynamicsError> {
    let mut results = Vec::with_capacity(states.len());
    evaluate_each(model, states, |r| {
        results.push(r);
        Ok(())
    })?;
    let names = model.state_names();
    let (n, nv) = (model.n_coordinates(), model.n_speeds());
    Ok(DynamicsResponse {
        model: model.name().to_string(),
        coordinates: names[..n].to_vec(),
        speeds: names[n..n + nv].to_vec(),
        results,
    })
}

/// [`evaluate`], handing each state's result to `each` as soon as it is computed
/// (so that a long list of states is never held as results).
pub fn evaluate_each(
    model: &dyn Model,
    states: &[StateInput],
    mut each: impl FnMut(DynamicsResult) -> Result<(), DynamicsError>,
) -> Result<(), DynamicsError> {
    if states.is_empty() {
        return Err(DynamicsError::NoStates);
    }
    let n = model.n_coordinates();
    let nv = model.n_speeds();
    // where the speeds end and the extra states begin
    let ne = n + nv;
    let nx = model.n_states();
    let state_names = model.state_names();
    let input_names = model.input_names();
    let n_inputs = input_names.len();
    let default_state = model.default_state();
    let length = |index, field, expected, got, names: &[String]| DynamicsError::Length {
        index,
        field,
        model: model.name().to_string(),
        expected,
        got,
        names: if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        },
    };

    let mut mass = DMatrix::zeros(nv, nv);
    let mut dx = vec![0.0; nx];
    // the system whose manifold rule (unit quaternions) a state must keep; its inputs
    // play no part in it
    let rules = crate::runtime::ModelSystem::new(
        model,
        crate::runtime::Inputs::Constant(vec![0.0; n_inputs]),
    )
    .map_err(|cause| DynamicsError::Model { index: 0, cause })?;
    for (index, s) in states.iter().enumerate() {
        if s.q.len() != n {
            return Err(length(index, "q", n, s.q.len(), &state_names[..n]));
        }
        if s.u.len() != nv {
            return Err(length(index, "u", nv, s.u.len(), &state_names[n..ne]));
        }
        let inputs = s.inputs.clone().unwrap_or_else(|| vec![0.0; n_inputs]);
        if inputs.len() != n_inputs {
            return Err(length(
                index,
                "inputs",
                n_inputs,
                inputs.len(),
                &input_names,
            ));
        }
        let mut x = Vec::with_capacity(nx);
        x.extend_from_slice(&s.q);
        x.extend_from_slice(&s.u);
        match &s.extra {
            Some(e) if e.len() != nx - ne => {
                return Err(length(index, "extra", nx - ne, e.len(), &state_names[ne..]))
            }
            Some(e) => x.extend_from_slice(e),
            None => x.extend_from_slice(&default_state[ne..]),
        }
        for (field, values, names) in [
            ("q", &x[..n], &state_names[..n]),
            ("u", &x[n..ne], &state_names[n..ne]),
            ("extra", &x[ne..], &state_names[ne..]),
            ("inputs", &inputs[..], &input_names[..]),
        ] {
            let bad: Vec<&str> = values
                .iter()
                .zip(names)
                .filter(|(v, _)| !v.is_finite())
                .map(|(_, n)| n.as_str())
                .collect();
            if !bad.is_empty() {
                return Err(DynamicsError::NonFiniteInput {
                    index,
                    field,
                    names: bad.join(", "),
                });
            }
        }
        let model_err = |cause| DynamicsError::Model { index, cause };
        // the rules a run's initial state keeps: unit quaternions, physical muscle states
        crate::runtime::OdeSystem::check_manifold(&rules, &x)
            .map_err(|message| DynamicsError::State { index, message })?;
        crate::runtime::muscle::physical_state::check(model, &x).map_err(model_err)?;
        model.mass_matrix(&x, &mut mass).map_err(model_err)?;
        let mut forcing = vec![0.0; nv];
        model
            .forcing(&x, &inputs, &mut forcing)
            .map_err(model_err)?;
        model
            .state_derivative(0.0, &x, &inputs, &mut dx)
            .map_err(model_err)?;
        let result = DynamicsResult {
            mass_matrix: (0..nv)
                .map(|r| (0..nv).map(|c| mass[(r, c)]).collect())
                .collect(),
            forcing,
            accelerations: dx[n..ne].to_vec(),
            kinetic_energy: model.kinetic_energy(&x).map_err(model_err)?,
            potential_energy: model.potential_energy(&x).map_err(model_err)?,
            joint_reactions: model
                .joint_reactions(0.0, &x, &inputs)
                .map_err(model_err)?
                .unwrap_or_default()
                .into_iter()
                .map(|r| {
                    let per_frame = |f: &dyn Fn(ReactionFrame) -> Vec<f64>| {
                        ReactionFrame::ALL
                            .iter()
                            .map(|&fr| (fr.name().to_string(), f(fr)))
                            .collect()
                    };
                    ReactionResult {
                        force: per_frame(&|fr| r.force(fr).to_vec()),
                        moment: per_frame(&|fr| r.moment(fr).to_vec()),
                        point: r.point.clone(),
                        joint: r.joint,
                    }
                })
                .collect(),
        };
        // JSON has no NaN or infinity: a non-finite result is an error, not a null
        let named = |prefix: &str, v: &[f64]| -> Vec<(String, f64)> {
            v.iter()
                .enumerate()
                .map(|(i, x)| (format!("{prefix}[{i}]"), *x))
                .collect()
        };
        let mut values: Vec<(String, f64)> = Vec::new();
        for (r, row) in result.mass_matrix.iter().enumerate() {
            values.extend(named(&format!("mass_matrix[{r}]"), row));
        }
        values.extend(named("forcing", &result.forcing));
        values.extend(named("accelerations", &result.accelerations));
        values.push(("kinetic_energy".into(), result.kinetic_energy));
        values.push(("potential_energy".into(), result.potential_energy));
        for r in &result.joint_reactions {
            values.extend(named(
                &format!("joint_reactions[{}].point", r.joint),
                &r.point,
            ));
            for (kind, per) in [("force", &r.force), ("moment", &r.moment)] {
                for (frame, v) in per {
                    values.extend(named(
                        &format!("joint_reactions[{}].{kind}.{frame}", r.joint),
                        v,
                    ));
                }
            }
        }
        if let Some((what, value)) = values.into_iter().find(|(_, v)| !v.is_finite()) {
            let state = state_names
                .iter()
                .zip(&x)
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            return Err(DynamicsError::NonFinite {
                index,
                what,
                value,
                state,
            });
        }
        each(result)?;
    }
    Ok(())
}

/// JSON text in, pretty JSON text out.
pub fn evaluate_json(model_name: &str, json: &str) -> Result<String, DynamicsError> {
    let request = parse_request(json)?;
    let response = evaluate_by_name(model_name, &request)?;
    serde_json::to_string_pretty(&response).map_err(DynamicsError::Json)
}

/// JSON text in, the response written to `out` a state at a time: compact (one
/// result per line) or `pretty`.  Refused before anything is written when the first
/// result's size times the number of states exceeds `max_output_mb` megabytes.
pub fn write_json(
    model_name: &str,
    json: &str,
    out: &mut dyn std::io::Write,
    pretty: bool,
    max_output_mb: f64,
) -> Result<(), DynamicsError> {
    let request = parse_request(json)?;
    let model = model_with_params(model_name, &request)?;
    let names = model.state_names();
    let (n, nv) = (model.n_coordinates(), model.n_speeds());
    let text = |v: &dyn JsonText| v.json(pretty).map_err(DynamicsError::Json);
    let head = format!(
        "{{\"model\": {}, \"coordinates\": {}, \"speeds\": {}, \"results\": [",
        text(&model.name())?,
        text(&names[..n].to_vec())?,
        text(&names[n..n + nv].to_vec())?
    );
    let io = |e: std::io::Error| DynamicsError::Output(e.to_string());
    let total = request.states.len();
    let mut written = 0usize;
    evaluate_each(model.as_ref(), &request.states, |r| {
        let body = text(&r)?;
        if written == 0 {
            let estimate = (head.len() + (body.len() + 2) * total) as f64 / 1e6;
            if estimate > max_output_mb {
                return Err(DynamicsError::TooLarge {
                    states: total,
                    megabytes: estimate,
                    limit: max_output_mb,
                });
            }
            out.write_all(head.as_bytes()).map_err(io)?;
        }
        let sep = if written == 0 { "\n" } else { ",\n" };
        out.write_all(sep.as_bytes()).map_err(io)?;
        out.write_all(body.as_bytes()).map_err(io)?;
        written += 1;
        Ok(())
    })?;
    out.write_all(b"\n]}\n").map_err(io)?;
    out.flush().map_err(io)
}

/// JSON text of any serializable value, compact or pretty (one closure serves the
/// header's values and the results).
trait JsonText {
    fn json(&self, pretty: bool) -> serde_json::Result<String>;
}

impl<T: Serialize> JsonText for T {
    fn json(&self, pretty: bool) -> serde_json::Result<String> {
        if pretty {
            serde_json::to_string_pretty(self)
        } else {
            serde_json::to_string(self)
        }
    }
}
