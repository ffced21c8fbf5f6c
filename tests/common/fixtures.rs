//! Reference dynamics from other engines (`tests/fixtures/spatial/*.json`, made by
//! `scripts/fixtures/spatial_references.py` with Pinocchio and MuJoCo): reading them,
//! and comparing against them.

use biomotion::models;
use biomotion::Model;
use serde_json::Value;

/// The fixture `tests/fixtures/spatial/NAME.json`.
pub fn fixture(name: &str) -> Value {
    let path = format!(
        "{}/tests/fixtures/spatial/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("JSON")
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
