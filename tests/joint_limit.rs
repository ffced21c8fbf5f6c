//! Passive joint moments at the ends of the range of motion (`joint_limit`, OpenSim's
//! CoordinateLimitForce) against OpenSim 4.6 on a grid of angles and speeds
//! (tests/fixtures/joint_limit, from scripts/fixtures/joint_limit_opensim.py), and the
//! generated Jacobian across the limits' transitions against differences.

#![deny(warnings)]
#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::runtime::{Inputs, ModelSystem};
use serde_json::Value;

#[path = "models/joint_limit.rs"]
mod joint_limit;
#[path = "models/joint_limit_spatial.rs"]
mod joint_limit_spatial;

/// The fixture's cases: OpenSim's CoordinateLimitForce over a grid of values and speeds.
fn fixture_cases() -> Vec<Value> {
    let path = format!(
        "{}/tests/fixtures/joint_limit/coordinate_limit_force.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let fx: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    fx["cases"].as_array().unwrap().clone()
}

/// Each row of `case` (value, speed, OpenSim's force) against the generated force on
/// coordinate `k` (`load_forces(q, u)[k][k]`, load `k` on coordinate `k`), to 1e-12
/// relative (to the force, at least 1); returns the points compared and the worst.
fn rows_equal(
    case: &Value,
    k: usize,
    load_forces: impl Fn(&[f64; 2], &[f64; 2]) -> f64,
) -> (usize, f64) {
    let mut worst = 0.0f64;
    let rows = case["rows"].as_array().unwrap();
    for row in rows {
        let r: Vec<f64> = row
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let (mut q, mut u) = ([0.0; 2], [0.0; 2]);
        q[k] = r[0];
        u[k] = r[1];
        let got = load_forces(&q, &u);
        let err = (got - r[2]).abs() / r[2].abs().max(1.0);
        assert!(
            err < 1e-12,
            "case {} at q = {}, u = {}: {got} vs OpenSim {}",
            case["properties"],
            r[0],
            r[1],
            r[2]
        );
        worst = worst.max(err);
    }
    (rows.len(), worst)
}

#[test]
fn joint_limits_equal_opensims_coordinate_limit_force() {
    let cases = fixture_cases();
    let p = joint_limit::Params::default();
    let (mut n, mut worst) = (0, 0.0f64);
    // case k is the limit on pin k (load k, speed k); the slider's case is below
    for (k, case) in cases.iter().take(2).enumerate() {
        let (m, w) = rows_equal(case, k, |q, u| {
            joint_limit::load_forces(&p, q, u, &[])[k][k]
        });
        n += m;
        worst = worst.max(w);
    }
    eprintln!("{n} points, worst relative difference from OpenSim {worst:e}");
}

/// The same law on a custom joint's turning coordinate (degrees: the first case) and on
/// a slider's length (metres: the third case, OpenSim's SliderJoint).
#[test]
fn joint_limits_on_custom_and_sliding_coordinates_equal_opensims() {
    let cases = fixture_cases();
    assert_eq!(cases[2]["columns"][0], "q_m");
    let p = joint_limit_spatial::Params::default();
    let mut worst = 0.0f64;
    // (fixture case, load and coordinate)
    for (case, k) in [(0, 0), (2, 1)] {
        let (_, w) = rows_equal(&cases[case], k, |q, u| {
            joint_limit_spatial::load_forces(&p, q, u, &[])[k][k]
        });
        worst = worst.max(w);
    }
    eprintln!("custom and slider: worst relative difference from OpenSim {worst:e}");
}

#[test]
fn the_limits_jacobian_equals_differences_across_the_transitions() {
    let m = joint_limit::Model::default();
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let mut worst = 0.0f64;
    // inside the transitions, beyond them, and between the limits, both pins
    for (qa, qb) in [
        (0.55, -2.47),
        (0.6, 0.01),
        (0.7, -2.5),
        (-0.36, 0.02),
        (0.1, -1.0),
    ] {
        for u in [-1.0, 0.5] {
            let x = [qa, qb, u, -u];
            let err = common::jacobian::jacobian_error(&sys, 0.0, &x).expect("a Jacobian");
            assert!(err < 1e-6, "Jacobian off by {err:e} at {x:?}");
            worst = worst.max(err);
        }
    }
    eprintln!("worst scaled Jacobian difference {worst:e}");
}
