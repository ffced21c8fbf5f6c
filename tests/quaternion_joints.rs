//! Ball and free joints (unit-quaternion coordinates, `q' = N(q) u`): the heavy `top`
//! and `free_body3d` against MuJoCo (`tests/fixtures/spatial/{top,free_body3d}.json`,
//! made by `scripts/fixtures/spatial_references.py`) at random states and parameters;
//! their kinematic equations against the quaternion derivative of the rotation; the
//! generated Jacobian (kinematic rows included) against finite differences; and the
//! invariants under RK4: energy, angular momentum, unit quaternions, and the
//! intermediate-axis flip of a torque-free body.

mod common;

use common::fixtures::{assert_equals_reference, fixture, floats, model_with, rel};

use biomotion::models;
use biomotion::runtime::{
    jacobian_mismatch, simulate, Inputs, Model, ModelSystem, SolverKind, SolverOptions, Trajectory,
};

/// `a (x) b` of quaternions `[w, x, y, z]`.
fn qmul(a: &[f64], b: &[f64]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

fn output(m: &dyn Model, x: &[f64], name: &str) -> f64 {
    let names = m.output_names();
    let k = names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("output {name} among {names:?}"));
    let mut out = vec![0.0; names.len()];
    m.outputs(0.0, x, &vec![0.0; m.input_names().len()], &mut out)
        .unwrap();
    out[k]
}

#[test]
fn top_and_free_body_equal_mujoco_at_random_states_and_parameters() {
    for (name, nq, nv, quat) in [("top", 4, 3, 0), ("free_body3d", 7, 6, 3)] {
        let fx = fixture(name);
        let cases = fx["cases"].as_array().unwrap();
        assert!(cases.len() >= 6);
        for (c, case) in cases.iter().enumerate() {
            let m = model_with(name, case["params"].as_object().unwrap());
            assert_eq!((m.n_coordinates(), m.n_speeds()), (nq, nv));
            assert_eq!(m.quaternions(), vec![quat]);
            // the inputs are MuJoCo's generalized forces: a ball joint's torque in
            // the child frame; a free joint's force in the ground frame, then its
            // torque in the body frame
            let what = format!("{name} case {c}");
            let dx = assert_equals_reference(m.as_ref(), case, &what, 1e-10);
            let (q, u) = (floats(&case["q"]), floats(&case["u"]));
            // q' = q (x) [0, omega] / 2 for the quaternion (omega in the child frame),
            // the velocity itself for a free joint's position
            let qq = &q[quat..quat + 4];
            let w = &u[nv - 3..];
            let want = qmul(qq, &[0.0, w[0], w[1], w[2]]).map(|v| v / 2.0);
            let e = rel(&dx[quat..quat + 4], &want);
            assert!(e < 1e-14, "{name} case {c}: quaternion rates off by {e:e}");
            assert_eq!(&dx[..quat], &u[..quat]);
        }
    }
}

#[test]
fn the_jacobian_with_kinematic_rows_equals_finite_differences() {
    for name in ["top", "free_body3d"] {
        let fx = fixture(name);
        let case = &fx["cases"].as_array().unwrap()[4];
        let m = model_with(name, case["params"].as_object().unwrap());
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

/// Runs `m` from `x0` under RK4 (no inputs) and returns the trajectory.
fn run(m: &dyn Model, x0: &[f64], step: f64, t_end: f64) -> Trajectory {
    let sys = ModelSystem::new(m, Inputs::Constant(vec![0.0; m.input_names().len()])).unwrap();
    let opts = SolverOptions::new(step, t_end);
    let mut traj = Trajectory::new();
    simulate(&sys, SolverKind::Rk4, x0, 0.0, &opts, &mut traj).unwrap();
    traj
}

fn worst_drift(traj: &Trajectory, f: impl Fn(&[f64]) -> f64) -> f64 {
    let f0 = f(&traj.states[0]);
    traj.states
        .iter()
        .map(|x| (f(x) - f0).abs())
        .fold(0.0, f64::max)
}

fn worst_norm_error(traj: &Trajectory, k: usize) -> f64 {
    traj.states
        .iter()
        .map(|x| ((x[k..k + 4].iter().map(|v| v * v).sum::<f64>()).sqrt() - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_heavy_top_keeps_energy_vertical_momentum_and_unit_quaternion() {
    let m = models::by_name("top").unwrap();
    let x0 = m.default_state();
    let traj = run(m.as_ref(), &x0, 1e-4, 10.0);
    let energy = |x: &[f64]| m.kinetic_energy(x).unwrap() + m.potential_energy(x).unwrap();
    let scale = m.kinetic_energy(&x0).unwrap();
    let e = worst_drift(&traj, energy) / scale;
    assert!(e < 1e-9, "relative energy drift {e:e}");
    let h0 = output(m.as_ref(), &x0, "H_z");
    assert!(h0.abs() > 1e-2, "a non-trivial H_z: {h0}");
    let e = worst_drift(&traj, |x| output(m.as_ref(), x, "H_z")) / h0.abs();
    assert!(e < 1e-9, "relative H_z drift {e:e}");
    let e = worst_norm_error(&traj, 0);
    assert!(e < 1e-12, "quaternion norm off by {e:e}");
    // it precesses: the crown goes round the vertical (its azimuth covers a full turn)
    let azimuth = |x: &[f64]| {
        output(m.as_ref(), x, "body_crown_y").atan2(output(m.as_ref(), x, "body_crown_x"))
    };
    let mut turned = 0.0;
    for w in traj.states.windows(2) {
        let mut d = azimuth(&w[1]) - azimuth(&w[0]);
        if d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        } else if d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        turned += d;
    }
    assert!(
        turned.abs() > 2.0 * std::f64::consts::PI,
        "precession turned {turned} rad"
    );
    // and the orientation output is the coordinates' quaternion (a ball at the ground)
    let last = traj.last().unwrap().1;
    for (k, c) in ["qw", "qx", "qy", "qz"].iter().enumerate() {
        let o = output(m.as_ref(), last, &format!("body_{c}"));
        assert!((o - last[k]).abs() < 1e-15, "{c}: {o} against {}", last[k]);
    }
}

#[test]
fn the_torque_free_body_keeps_momenta_and_flips_about_its_intermediate_axis() {
    let m = models::by_name("free_body3d").unwrap();
    assert_eq!(m.param("g").unwrap(), 0.0);
    let x0 = m.default_state();
    // [x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy, wz]
    let wy0 = x0[11];
    assert!(wy0 > 5.0 && x0[10].abs() < 0.1 * wy0 && x0[12].abs() < 0.1 * wy0);
    let traj = run(m.as_ref(), &x0, 2e-4, 10.0);
    let energy = |x: &[f64]| m.kinetic_energy(x).unwrap() + m.potential_energy(x).unwrap();
    let e = worst_drift(&traj, energy) / m.kinetic_energy(&x0).unwrap();
    assert!(e < 1e-9, "relative energy drift {e:e}");
    // the whole angular momentum about the ground origin, and the linear momentum
    let h0: Vec<f64> = ["H_x", "H_y", "H_z"]
        .iter()
        .map(|h| output(m.as_ref(), &x0, h))
        .collect();
    let h_norm = h0.iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!(h_norm > 0.1);
    for h in [
        "H_x",
        "H_y",
        "H_z",
        "momentum_x",
        "momentum_y",
        "momentum_z",
    ] {
        let e = worst_drift(&traj, |x| output(m.as_ref(), x, h)) / h_norm;
        assert!(e < 1e-9, "{h} drift {e:e} (relative to |H| = {h_norm})");
    }
    let e = worst_norm_error(&traj, 3);
    assert!(e < 1e-12, "quaternion norm off by {e:e}");
    // the centre of mass moves on a straight line at constant velocity
    let (t_end, last) = traj.last().unwrap();
    let e = (last[0] - (x0[0] + x0[7] * t_end)).abs();
    assert!(e < 1e-9, "centre of mass off its line by {e:e}");
    // the intermediate-axis flip: the spin about body y reverses, and comes back
    let wy = traj.column(11);
    let first_flip = wy.iter().position(|&w| w < -0.9 * wy0);
    let back = first_flip.and_then(|k| wy[k..].iter().position(|&w| w > 0.9 * wy0));
    assert!(
        first_flip.is_some() && back.is_some(),
        "no flip and return of the intermediate-axis spin over 10 s: wy in [{}, {}]",
        wy.iter().copied().fold(f64::INFINITY, f64::min),
        wy.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    );
}

#[test]
fn semi_implicit_euler_turns_quaternions_with_the_new_speeds_at_first_order() {
    let m = models::by_name("top").unwrap();
    let x0 = m.default_state();
    let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(vec![0.0; 3])).unwrap();
    let end = |solver, h| {
        let mut traj = Trajectory::new();
        simulate(
            &sys,
            solver,
            &x0,
            0.0,
            &SolverOptions::new(h, 0.5),
            &mut traj,
        )
        .unwrap();
        let (_, x) = traj.last().unwrap();
        (x.to_vec(), worst_norm_error(&traj, 0))
    };
    let (reference, _) = end(SolverKind::Rk4, 1e-5);
    let err = |x: &[f64]| {
        x.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (coarse, n1) = end(SolverKind::SemiImplicitEuler, 2e-4);
    let (fine, n2) = end(SolverKind::SemiImplicitEuler, 1e-4);
    assert!(n1 < 1e-12 && n2 < 1e-12, "quaternion norms {n1:e}, {n2:e}");
    let ratio = err(&coarse) / err(&fine);
    assert!(
        (1.7..2.3).contains(&ratio),
        "halving the step divided the error by {ratio} (errors {:e}, {:e})",
        err(&coarse),
        err(&fine)
    );
}

#[test]
fn a_run_refuses_an_initial_quaternion_that_is_not_unit() {
    let m = models::by_name("top").unwrap();
    let mut x0 = m.default_state();
    x0[0] = 0.5;
    let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(vec![0.0; 3])).unwrap();
    let mut traj = Trajectory::new();
    let e = simulate(
        &sys,
        SolverKind::Rk4,
        &x0,
        0.0,
        &SolverOptions::new(1e-3, 0.1),
        &mut traj,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("[qw, qx, qy, qz]") && e.contains("not 1"), "{e}");
    assert!(traj.is_empty());
}
