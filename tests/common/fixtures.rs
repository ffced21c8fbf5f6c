//! Reference dynamics from other engines (`tests/fixtures/spatial/*.json`, made by
//! `scripts/fixtures/spatial_references.py` with Pinocchio and MuJoCo): reading them,
//! and comparing against them.

use biomotion::models;
use biomotion::Model;
use serde_json::Value;

/// The fixture `tests/fixtures/spatial/NAME.json`.
pub fn fixture(name: &str) -> Value {
    json(&format!("spatial/{name}.json"))
}

/// The JSON file `tests/fixtures/PATH`.
pub fn json(path: &str) -> Value {
    let path = format!("{}/tests/fixtures/{path}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A JSON array of numbers.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A case's state `[q, u]`.
pub fn state(case: &Value) -> Vec<f64> {
    floats(&case["q"])
        .into_iter()
        .chain(floats(&case["u"]))
        .collect()
}

/// Largest difference relative to the largest entry of the reference (at least 1).
pub fn rel(ours: &[f64], theirs: &[f64]) -> f64 {
    assert_eq!(ours.len(), theirs.len());
    let scale = theirs.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    ours.iter()
        .zip(theirs)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The shipped model `name` with a case's parameters, checked.
pub fn model_with(name: &str, params: &serde_json::Map<String, Value>) -> Box<dyn Model> {
    let mut m = models::by_name(name).unwrap_or_else(|| panic!("model {name}"));
    for (k, v) in params {
        m.set_param(k, v.as_f64().unwrap()).unwrap();
    }
    m.check_params().unwrap();
    m
}

/// `m`'s mass matrix, forcing and accelerations at a case's state equal the
/// reference's to `tol` (relative to each reference's largest entry, at least 1):
/// `f = generalized inputs - bias` (the case's `generalized_inputs`, else its
/// `inputs`, which are then the generalized forces); returns the state derivative.
pub fn assert_equals_reference(m: &dyn Model, case: &Value, what: &str, tol: f64) -> Vec<f64> {
    let (nq, nv) = (m.n_coordinates(), m.n_speeds());
    let x = state(case);
    let inputs = floats(&case["inputs"]);
    let mut mass = nalgebra::DMatrix::zeros(nv, nv);
    m.mass_matrix(&x, &mut mass).unwrap();
    let want_m: Vec<f64> = case["mass_matrix"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(floats)
        .collect();
    let ours_m: Vec<f64> = (0..nv)
        .flat_map(|r| (0..nv).map(move |k| (r, k)))
        .map(|(r, k)| mass[(r, k)])
        .collect();
    let e = rel(&ours_m, &want_m);
    assert!(e < tol, "{what}: mass matrix off by {e:e}");
    let generalized = match case.get("generalized_inputs") {
        Some(g) => floats(g),
        None => inputs.clone(),
    };
    let mut f = vec![0.0; nv];
    m.forcing(&x, &inputs, &mut f).unwrap();
    let want_f: Vec<f64> = generalized
        .iter()
        .zip(floats(&case["bias"]))
        .map(|(t, b)| t - b)
        .collect();
    let e = rel(&f, &want_f);
    assert!(e < tol, "{what}: forcing off by {e:e}");
    let mut dx = vec![0.0; m.n_states()];
    m.state_derivative(0.0, &x, &inputs, &mut dx).unwrap();
    let e = rel(&dx[nq..nq + nv], &floats(&case["accelerations"]));
    assert!(e < tol, "{what}: accelerations off by {e:e}");
    dx
}
