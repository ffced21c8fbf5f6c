//! Induced accelerations (`biomotion_runtime::induced`): each source's `M^-1 f_part`.
//! Their sum is the model's acceleration (the recursive form where the model uses it,
//! an independent computation); at rest the velocity products vanish, so gravity,
//! the loads and the muscles account for all of the forcing; gravity's generalized
//! forces are minus the gradient of the potential energy; a joint torque acts on its
//! own coordinate only.

mod common;

use biomotion::models;
use biomotion::runtime::induced::induced_accelerations;
use biomotion::runtime::Model;
use rand::Rng;

/// A random state of `m` within its declared one: coordinates moved by up to 0.5
/// (quaternions kept), speeds in (-2, 2) or zero.
fn state(m: &dyn Model, r: &mut rand::rngs::StdRng, moving: bool) -> Vec<f64> {
    let mut x = m.default_state();
    let (nq, nv) = (m.n_coordinates(), m.n_speeds());
    let quats = m.quaternions();
    for k in 0..nq {
        if !quats.iter().any(|&s| (s..s + 4).contains(&k)) {
            x[k] += r.random_range(-0.5..0.5);
        }
    }
    for k in nq..nq + nv {
        x[k] = if moving {
            r.random_range(-2.0..2.0)
        } else {
            0.0
        };
    }
    x
}

const MODELS: [&str; 7] = [
    "arm",
    "nlink5",
    "chain3d_3",
    "chain3d_12",
    "gait3d",
    "leg6dof9musc",
    "leg6dof9musc_pelvis_locked",
];

#[test]
fn induced_accelerations_sum_to_the_acceleration() {
    let mut r = common::rng(3);
    for name in MODELS {
        let m = models::by_name(name).unwrap();
        let (nq, nv) = (m.n_coordinates(), m.n_speeds());
        let inputs: Vec<f64> = (0..m.input_names().len())
            .map(|_| r.random_range(0.0..1.0))
            .collect();
        for _ in 0..5 {
            let x = state(m.as_ref(), &mut r, true);
            let parts = induced_accelerations(m.as_ref(), 0.0, &x, &inputs)
                .unwrap()
                .expect("generated models split their forces");
            let mut dx = vec![0.0; m.n_states()];
            m.state_derivative(0.0, &x, &inputs, &mut dx).unwrap();
            let a = &dx[nq..nq + nv];
            let scale = a.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for k in 0..nv {
                let sum: f64 = parts.iter().map(|(_, p)| p[k]).sum();
                assert!(
                    (sum - a[k]).abs() < 1e-10 * scale,
                    "{name}: the parts sum to {sum}, u'{k} = {}",
                    a[k]
                );
            }
            let expected = 1 + m.muscle_names().len() + 1;
            assert!(parts.len() >= expected, "{name}: {} parts", parts.len());
        }
    }
}

#[test]
fn at_rest_gravity_loads_and_muscles_are_the_whole_forcing() {
    let mut r = common::rng(4);
    for name in MODELS {
        let m = models::by_name(name).unwrap();
        let inputs: Vec<f64> = (0..m.input_names().len())
            .map(|_| r.random_range(0.0..1.0))
            .collect();
        for _ in 0..5 {
            let x = state(m.as_ref(), &mut r, false);
            let fp = m.force_parts(0.0, &x, &inputs).unwrap().unwrap();
            let scale = fp.total.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for k in 0..m.n_speeds() {
                let sum: f64 = fp.parts.iter().map(|(_, p)| p[k]).sum();
                assert!(
                    (sum - fp.total[k]).abs() < 1e-11 * scale,
                    "{name}: at rest the parts give {sum}, f{k} = {}",
                    fp.total[k]
                );
            }
        }
    }
}

#[test]
fn gravity_forces_are_minus_the_potentials_gradient() {
    let mut r = common::rng(5);
    for name in ["arm", "nlink5", "chain3d_3", "chain3d_12", "leg6dof9musc"] {
        let m = models::by_name(name).unwrap();
        let nq = m.n_coordinates();
        let inputs = vec![0.0; m.input_names().len()];
        for _ in 0..3 {
            let x = state(m.as_ref(), &mut r, true);
            let fp = m.force_parts(0.0, &x, &inputs).unwrap().unwrap();
            let (gname, g) = &fp.parts[0];
            assert_eq!(gname, "gravity");
            let h = 1e-6;
            for k in 0..nq {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[k] += h;
                xm[k] -= h;
                let dv = (m.potential_energy(&xp).unwrap() - m.potential_energy(&xm).unwrap())
                    / (2.0 * h);
                assert!(
                    (g[k] + dv).abs() < 1e-6 * (1.0 + dv.abs()),
                    "{name}: G{k} = {} against -dV/dq = {}",
                    g[k],
                    -dv
                );
            }
        }
    }
}

#[test]
fn a_joint_torque_acts_on_its_own_coordinate() {
    let m = models::by_name("chain3d_3").unwrap();
    let x = m.default_state();
    let inputs = [1.5, -2.0, 0.7];
    let fp = m.force_parts(0.0, &x, &inputs).unwrap().unwrap();
    for (i, want) in inputs.iter().enumerate() {
        let (name, f) = &fp.parts[1 + i];
        assert_eq!(name, &format!("torque{}", i + 1));
        for (k, v) in f.iter().enumerate() {
            let expect = if k == i { *want } else { 0.0 };
            assert!((v - expect).abs() < 1e-14, "{name}: {f:?}");
        }
    }
}
