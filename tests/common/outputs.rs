//! A model's outputs by name, a named point's position among them, and muscle paths
//! against OpenSim's fixtures.

use biomotion::runtime::Model;
use std::collections::HashMap;

/// Every output at state `x` (time 0, inputs 0), by name.
pub fn outputs(m: &dyn Model, x: &[f64]) -> HashMap<String, f64> {
    let names = m.output_names();
    let mut out = vec![0.0; names.len()];
    m.outputs(0.0, x, &vec![0.0; m.input_names().len()], &mut out)
        .unwrap();
    names.into_iter().zip(out).collect()
}

/// The position of point `name` (`SEGMENT_POINT`) in ground, `z = 0` in a planar model.
pub fn point(o: &HashMap<String, f64>, name: &str, dim: usize) -> [f64; 3] {
    let c = ["x", "y", "z"];
    std::array::from_fn(|i| {
        if i < dim {
            o[&format!("{name}_{}", c[i])]
        } else {
            0.0
        }
    })
}

/// One muscle at one state of an OpenSim path fixture (`tests/fixtures/muscles/NAME.json`,
/// from `scripts/fixtures/muscle_paths_opensim.py`): the state, our outputs there,
/// OpenSim's length and the largest difference of the moment arms from ours.
pub struct PathCase {
    pub x: Vec<f64>,
    pub o: HashMap<String, f64>,
    pub muscle: String,
    pub theirs: f64,
    pub arm_diff: f64,
}

/// Every muscle at every state of the fixture `name` (at least `min_cases` states).
pub fn opensim_paths(m: &dyn Model, name: &str, min_cases: usize) -> Vec<PathCase> {
    let path = format!(
        "{}/tests/fixtures/muscles/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fx: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let coords: Vec<String> = fx["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap().to_string())
        .collect();
    let cases = fx["cases"].as_array().unwrap();
    assert!(cases.len() >= min_cases);
    let mut out = Vec::new();
    for case in cases {
        let mut x = m.default_state();
        for (k, q) in case["q"].as_array().unwrap().iter().enumerate() {
            x[k] = q.as_f64().unwrap();
        }
        let o = outputs(m, &x);
        for (mu, l) in case["lengths"].as_object().unwrap() {
            let arm_diff = coords
                .iter()
                .zip(case["moment_arms"][mu].as_array().unwrap())
                .map(|(c, a)| (o[&format!("{mu}_moment_arm_{c}")] - a.as_f64().unwrap()).abs())
                .fold(0.0, f64::max);
            out.push(PathCase {
                x: x.clone(),
                o: o.clone(),
                muscle: mu.clone(),
                theirs: l.as_f64().unwrap(),
                arm_diff,
            });
        }
    }
    out
}
