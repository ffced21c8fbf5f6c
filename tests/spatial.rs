//! Spatial (3-D) models against independent engines and invariants: `chain3d_N`'s mass
//! matrix, forcing and accelerations equal Pinocchio's (checked against MuJoCo when the
//! fixtures were made, `scripts/fixtures/spatial_references.py`) at random states and
//! parameters; the generated Jacobian equals Pinocchio's analytical derivatives of the
//! articulated-body algorithm and finite differences; energy is conserved.

mod common;

use common::fixtures::{assert_equals_reference, fixture, floats, model_with, rel};

use biomotion::models;
use biomotion::runtime::{
    jacobian_mismatch, simulate, Inputs, ModelSystem, SolverKind, SolverOptions, Trajectory,
};

#[test]
fn chains_equal_pinocchio_at_random_states_and_parameters() {
    for n in [1, 2, 3, 4, 6, 12, 30] {
        let name = format!("chain3d_{n}");
        let fx = fixture(&name);
        for (c, case) in fx["cases"].as_array().unwrap().iter().enumerate() {
            let m = model_with(&name, case["params"].as_object().unwrap());
            // f = inputs - (C u + g)
            let dx = assert_equals_reference(m.as_ref(), case, &format!("{name} case {c}"), 1e-10);
            let u = floats(&case["u"]);
            assert_eq!(&dx[..n], &u[..]);
        }
    }
}

/// The Jacobian's lower block `d u'/d [q, u]` against Pinocchio's analytical ABA
/// derivatives at every fixture case, for both forms of the partials (forward mode
/// below 6 links, the analytical derivatives of `spatial_derivatives.rs` from 6 on).
#[test]
fn the_jacobian_equals_pinocchios_aba_derivatives() {
    for n in [1, 2, 3, 4, 6, 12, 30] {
        let name = format!("chain3d_{n}");
        let fx = fixture(&name);
        for (c, case) in fx["cases"].as_array().unwrap().iter().enumerate() {
            let m = model_with(&name, case["params"].as_object().unwrap());
            let x = common::fixtures::state(case);
            let mut jac = nalgebra::DMatrix::zeros(2 * n, 2 * n);
            assert!(m
                .jacobian(0.0, &x, &floats(&case["inputs"]), &mut jac)
                .unwrap());
            for (block, key) in [(0, "daccel_dq"), (n, "daccel_du")] {
                let theirs: Vec<f64> = case[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(floats)
                    .collect();
                let ours: Vec<f64> = (0..n)
                    .flat_map(|i| (0..n).map(move |k| (i, k)))
                    .map(|(i, k)| jac[(n + i, block + k)])
                    .collect();
                let err = rel(&ours, &theirs);
                assert!(err < 1e-9, "{name} case {c} {key}: {err:e}");
            }
        }
    }
}

#[test]
fn the_generated_jacobian_equals_finite_differences() {
    for n in [2, 3, 6, 12, 30] {
        let name = format!("chain3d_{n}");
        let fx = fixture(&name);
        let case = &fx["cases"].as_array().unwrap()[4];
        let m = model_with(&name, case["params"].as_object().unwrap());
        let x: Vec<f64> = floats(&case["q"])
            .into_iter()
            .chain(floats(&case["u"]))
            .collect();
        let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(floats(&case["inputs"]))).unwrap();
        let worst = jacobian_mismatch(&sys, 0.0, &x)
            .unwrap()
            .expect("a generated Jacobian");
        assert!(worst < 1e-6, "{name}: Jacobian mismatch {worst:e}");
    }
}

#[test]
fn energy_is_conserved_without_inputs() {
    let m = models::by_name("chain3d_3").unwrap();
    let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(vec![0.0; 3])).unwrap();
    let x0 = [0.3, 0.8, -0.5, 1.0, -2.0, 0.5];
    let opts = SolverOptions::new(0.0005, 10.0);
    let mut traj = Trajectory::new();
    simulate(&sys, SolverKind::Rk4, &x0, 0.0, &opts, &mut traj).unwrap();
    let energy = |x: &[f64]| m.kinetic_energy(x).unwrap() + m.potential_energy(x).unwrap();
    let e0 = energy(&x0);
    let scale = m.kinetic_energy(&x0).unwrap().abs().max(e0.abs());
    let drift = traj
        .states
        .iter()
        .map(|x| (energy(x) - e0).abs())
        .fold(0.0, f64::max)
        / scale;
    assert!(drift < 1e-9, "relative energy drift {drift:e}");
    // joint 1 turns about the vertical through the origin, where the only support force
    // acts, and gravity is vertical: the vertical angular momentum H_z stays
    let names = m.output_names();
    let hz = names
        .iter()
        .position(|n| n == "H_z")
        .expect("an H_z output");
    let mut out = vec![0.0; names.len()];
    let mut h_z = |x: &[f64]| {
        m.outputs(0.0, x, &[0.0; 3], &mut out).unwrap();
        out[hz]
    };
    let h0 = h_z(&x0);
    assert!(h0.abs() > 1e-3, "a non-trivial H_z: {h0}");
    let worst = traj
        .states
        .iter()
        .map(|x| (h_z(x) - h0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9 * h0.abs(), "H_z drift {worst:e} of {h0}");
    // and the motion is three-dimensional: every joint moves
    let last = traj.last().unwrap().1;
    assert!(last[..3]
        .iter()
        .zip(&x0[..3])
        .all(|(a, b)| (a - b).abs() > 1e-3));
}

#[test]
fn kane_and_lagrange_agree_in_the_generated_code() {
    use biomotion::models::chain3d_4 as c4;
    let p = c4::Params::default();
    let (q, u, tau) = (
        [0.3, -1.1, 2.0, 0.4],
        [1.5, -0.7, 0.2, 2.5],
        [0.1, -0.2, 0.3, 0.0],
    );
    let (m1, f1) = c4::mass_matrix_and_forcing(&p, &q, &u, &tau);
    let (m2, f2) = c4::cross_check::mass_matrix_and_forcing(&p, &q, &u, &tau);
    assert_eq!(c4::cross_check::METHOD, "lagrange");
    let e = (m1 - m2).abs().max().max((f1 - f2).abs().max());
    assert!(e < 1e-12, "Kane and Lagrange differ by {e:e}");
}

/// The articulated-body algorithm (`accelerations_recursive`) against the `L D L^T`
/// solve of the symbolic mass matrix and forcing (`accelerations_dense`), whichever
/// of the two `accelerations` uses, at the fixtures' states.
#[test]
fn the_recursive_and_dense_accelerations_agree_for_every_joint_kind() {
    macro_rules! check {
        ($m:ident, $fixture:expr) => {{
            use biomotion::models::$m as g;
            let fx = fixture($fixture);
            for case in fx["cases"].as_array().unwrap() {
                let mut p = g::Params::default();
                for (k, v) in case["params"].as_object().unwrap() {
                    p.set(k, v.as_f64().unwrap()).unwrap();
                }
                let q: [f64; g::NQ] = floats(&case["q"]).try_into().unwrap();
                let u: [f64; g::NV] = floats(&case["u"]).try_into().unwrap();
                let i: [f64; g::NI] = floats(&case["inputs"]).try_into().unwrap();
                let a = g::accelerations_dense(&p, &q, &u, &i).unwrap();
                let b = g::accelerations_recursive(&p, &q, &u, &i).unwrap();
                let e = rel(b.as_slice(), a.as_slice());
                assert!(
                    e < 1e-11,
                    "{}: recursive and dense differ by {e:e}",
                    $fixture
                );
            }
        }};
    }
    check!(chain3d_3, "chain3d_3");
    check!(chain3d_12, "chain3d_12");
    check!(top, "top");
    check!(free_body3d, "free_body3d");
    check!(gait3d, "gait3d");
}

#[test]
fn a_parameter_that_makes_an_inertia_tensor_impossible_is_refused() {
    let mut m = models::by_name("chain3d_2").unwrap();
    m.check_params().unwrap();
    // Ixx1 + Iyy1 = 0.06 < Izz1: no body has these principal moments
    m.set_param("Izz1", 0.1).unwrap();
    let e = m.check_params().unwrap_err().to_string();
    assert!(
        e.contains("link1") && e.contains("triangle inequality") && e.contains("`Izz1`"),
        "{e}"
    );
    m.set_param("Izz1", 0.055).unwrap();
    m.check_params().unwrap();
    m.set_param("Ixx1", -0.01).unwrap();
    assert!(m.check_params().is_err());
}

/// `inverse_dynamics_partials` at accelerations that are not the model's own (the
/// analytical derivatives' terms are made at rest and corrected for `a` by the
/// runtime) against central differences of `tau = M(q) a - f(q, u)`.
macro_rules! partials_hold_at_any_acceleration {
    ($m:ident) => {{
        use biomotion::models::$m::*;
        let p = Params::default();
        let inputs: [f64; NI] = std::array::from_fn(|i| 0.3 - 0.05 * i as f64);
        let q: [f64; NQ] = std::array::from_fn(|i| (0.7 * i as f64 + 0.2).sin());
        let u: [f64; NV] = std::array::from_fn(|i| (1.3 * i as f64 - 0.4).cos());
        let a: [f64; NV] = std::array::from_fn(|i| 2.0 * (0.9 * i as f64 + 1.1).sin());
        let tau = |q: &[f64; NQ], u: &[f64; NV]| {
            let (m, f) = mass_matrix_and_forcing(&p, q, u, &inputs);
            m * nalgebra::SVector::<f64, { NV }>::from(a) - f
        };
        let (m, dq, du) = inverse_dynamics_partials(&p, &q, &u, &a, &inputs);
        let (m_ref, _) = mass_matrix_and_forcing(&p, &q, &u, &inputs);
        assert!(
            (m - m_ref).norm() < 1e-12 * m_ref.norm(),
            "{}: M",
            stringify!($m)
        );
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for k in 0..NQ {
            let (mut qp, mut qm) = (q, q);
            qp[k] += h;
            qm[k] -= h;
            let d = (tau(&qp, &u) - tau(&qm, &u)) / (2.0 * h);
            worst = worst.max((d - dq.column(k)).norm() / dq.norm());
        }
        for k in 0..NV {
            let (mut up, mut um) = (u, u);
            up[k] += h;
            um[k] -= h;
            let d = (tau(&q, &up) - tau(&q, &um)) / (2.0 * h);
            worst = worst.max((d - du.column(k)).norm() / du.norm());
        }
        assert!(
            worst < 1e-7,
            "{}: partials off by {worst:e}",
            stringify!($m)
        );
    }};
}

#[test]
fn the_inverse_dynamics_partials_hold_at_any_acceleration() {
    partials_hold_at_any_acceleration!(chain3d_6);
    partials_hold_at_any_acceleration!(chain3d_12);
    partials_hold_at_any_acceleration!(chain3d_30);
    partials_hold_at_any_acceleration!(nlink10);
}
