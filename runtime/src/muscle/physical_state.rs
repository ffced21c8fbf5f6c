//! What a muscle's states can physically be, checked where a user gives them (an
//! initial state, a state to evaluate): a fiber (contractile element) length `L_CE`
//! that is positive, an activation `A` in `[0, 1]`.  During a run the solvers'
//! trial states may leave `[0, 1]` (the models clamp the activation, as OpenSim's
//! Thelen2003Muscle does) and a generated model refuses a non-positive `L_CE` as a
//! trial state the solver retries; a given state is refused outright.

use crate::error::ModelError;
use crate::model::Model;

/// Each muscle's `(L_CE, A)` state indices, by the names the generator gives them
/// (`NAME_L_CE`, `NAME_A`; `L_CE`, `A` for a model's only muscle).
pub fn muscle_state_indices(model: &dyn Model) -> Vec<(usize, Option<usize>)> {
    let names = model.state_names();
    let muscles = model.muscle_names();
    let find = |n: &str| names.iter().position(|s| s == n);
    muscles
        .iter()
        .filter_map(|m| {
            let prefix = if muscles.len() > 1 {
                format!("{m}_")
            } else {
                String::new()
            };
            let l = find(&format!("{prefix}L_CE"))?;
            Some((l, find(&format!("{prefix}A"))))
        })
        .collect()
}

/// Refuses a state whose fiber lengths are not positive or whose activations are
/// outside `[0, 1]`, naming the state and its value.
pub fn check(model: &dyn Model, x: &[f64]) -> Result<(), ModelError> {
    let names = model.state_names();
    for (l, a) in muscle_state_indices(model) {
        if !(x[l] > 0.0) {
            return Err(ModelError::MuscleState {
                state: names[l].clone(),
                value: x[l],
                requirement: "must be positive (a fiber length, in metres)",
            });
        }
        if let Some(a) = a {
            if !(0.0..=1.0).contains(&x[a]) {
                return Err(ModelError::MuscleState {
                    state: names[a].clone(),
                    value: x[a],
                    requirement: "must be in [0, 1] (an activation)",
                });
            }
        }
    }
    Ok(())
}
