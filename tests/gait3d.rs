//! The branched 3-D benchmark `gait3d` (free pelvis, ball hips and lumbar joint,
//! revolute knees, universal ankles, welded upper body; 21 speeds) against MuJoCo
//! (`tests/fixtures/spatial/gait3d.json`, from the MJCF `scripts/gait3d_model.py`
//! renders of the same description), its generated Jacobian against finite
//! differences, and its invariants in flight without gravity.

use biomotion::models;
use biomotion::runtime::{
    jacobian_mismatch, simulate, Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory,
};
use serde_json::Value;

mod common;

use common::fixtures::{assert_equals_reference, floats, state};

fn cases() -> Vec<Value> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/spatial/gait3d.json"
    );
    let fx: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    fx["cases"].as_array().unwrap().clone()
}

fn model_with(case: &Value) -> Box<dyn Model> {
    let mut m = models::by_name("gait3d").unwrap();
    for (k, v) in case["params"].as_object().unwrap() {
        m.set_param(k, v.as_f64().unwrap()).unwrap();
    }
    m.check_params().unwrap();
    m
}

#[test]
fn gait3d_equals_mujoco_at_random_states_and_parameters() {
    let cases = cases();
    assert_eq!(cases.len(), 6);
    for (c, case) in cases.iter().enumerate() {
        let m = model_with(case);
        assert_eq!((m.n_coordinates(), m.n_speeds()), (25, 21));
        assert_eq!(m.quaternions(), vec![3, 7, 11, 18]);
        assert_equals_reference(m.as_ref(), case, &format!("gait3d case {c}"), 1e-10);
    }
}

#[test]
fn gait3d_jacobian_equals_finite_differences() {
    let case = &cases()[3];
    let m = model_with(case);
    let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(floats(&case["inputs"]))).unwrap();
    let worst = jacobian_mismatch(&sys, 0.0, &state(case))
        .unwrap()
        .expect("a generated Jacobian");
    assert!(worst < 1e-6, "Jacobian mismatch {worst:e}");
}

#[test]
fn gait3d_in_flight_without_gravity_keeps_energy_and_momenta() {
    let case = &cases()[0];
    let mut m = model_with(case);
    m.set_param("g", 0.0).unwrap();
    let x0 = state(case);
    let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(vec![0.0; 15])).unwrap();
    let mut traj = Trajectory::new();
    simulate(
        &sys,
        SolverKind::Rk4,
        &x0,
        0.0,
        &SolverOptions::new(2e-4, 1.0),
        &mut traj,
    )
    .unwrap();
    let names = m.output_names();
    let mut out = vec![0.0; names.len()];
    let mut get = |x: &[f64], n: &str| {
        m.outputs(0.0, x, &[0.0; 15], &mut out).unwrap();
        out[names.iter().position(|k| k == n).unwrap()]
    };
    let h: Vec<f64> = ["H_x", "H_y", "H_z"].iter().map(|n| get(&x0, n)).collect();
    let h_norm = h.iter().map(|v| v * v).sum::<f64>().sqrt();
    let e0 = m.kinetic_energy(&x0).unwrap();
    for x in &traj.states {
        let e = (m.kinetic_energy(x).unwrap() - e0).abs() / e0;
        assert!(e < 1e-9, "energy drift {e:e}");
        for n in [
            "H_x",
            "H_y",
            "H_z",
            "momentum_x",
            "momentum_y",
            "momentum_z",
        ] {
            let d = (get(x, n) - get(&x0, n)).abs() / h_norm;
            assert!(d < 1e-9, "{n} drift {d:e}");
        }
        for k in m.quaternions() {
            let norm = x[k..k + 4].iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-12);
        }
    }
    // every joint moved
    let last = traj.last().unwrap().1;
    assert!(
        last[..25]
            .iter()
            .zip(&x0)
            .filter(|(a, b)| (*a - *b).abs() > 1e-3)
            .count()
            > 20
    );
}
