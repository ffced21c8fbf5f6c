//! Custom joints (OpenSim's CustomJoint): a chain declared with them equals the same
//! chain of revolute joints (itself equal to Pinocchio, tests/spatial.rs); a leg with a
//! knee centre moving on splines of the knee angle and a patella driven by the knee
//! angle has the transforms composed by hand, velocities equal to differences of
//! positions, its energy kept under RK4, Kane's equations equal to Lagrange's and its
//! Jacobian equal to differences.

#![deny(warnings)]
#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::models::chain3d_3;
use biomotion::runtime::{jacobian_mismatch, Inputs, Model, ModelSystem, SolverKind};
use rand::Rng;

#[path = "models/custom_chain.rs"]
mod custom_chain;
#[path = "models/custom_knee.rs"]
mod custom_knee;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn a_chain_of_custom_joints_equals_the_revolute_chain() {
    let (pa, pb) = (
        chain3d_3::Params::default(),
        custom_chain::Params::default(),
    );
    let mut r = common::rng(11);
    for _ in 0..20 {
        let x = common::random_state(&mut r, 3);
        let i = common::random_inputs(&mut r, 3);
        let (q, u) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
        let inputs = [i[0], i[1], i[2]];
        let (ma, fa) = chain3d_3::mass_matrix_and_forcing(&pa, &q, &u, &inputs);
        let (mb, fb) = custom_chain::mass_matrix_and_forcing(&pb, &q, &u, &inputs);
        for k in 0..9 {
            assert!(
                close(ma.as_slice()[k], mb.as_slice()[k], 1e-12),
                "M {ma} vs {mb}"
            );
        }
        for k in 0..3 {
            assert!(close(fa[k], fb[k], 1e-12), "f {fa} vs {fb}");
        }
        let (oa, ob) = (
            chain3d_3::orientations(&pa, &q, &u),
            custom_chain::orientations(&pb, &q, &u),
        );
        for (a, b) in oa.iter().zip(&ob) {
            for k in 0..10 {
                assert!(close(a[k], b[k], 1e-12), "frame {a:?} vs {b:?}");
            }
        }
    }
}

fn matmul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

/// `R^T v`.
fn mul_t(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| r[k][i] * v[k]).sum())
}

fn about(axis: usize, a: f64) -> [[f64; 3]; 3] {
    let (c, s) = (a.cos(), a.sin());
    let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
    let mut r = [[0.0; 3]; 3];
    r[axis][axis] = 1.0;
    r[i][i] = c;
    r[j][j] = c;
    r[i][j] = -s;
    r[j][i] = s;
    r
}

fn frames(q: &[f64; 3], u: &[f64; 3]) -> [[f64; 10]; 3] {
    custom_knee::orientations(&custom_knee::Params::default(), q, u)
}

/// At knee angles that are knots of the splines, the transforms take the knots' values:
/// the femur turned `Rz(flexion) Rx(adduction) Ry(-0.0139)` about the hip at
/// `[0, 0.9, 0]`, the tibia's origin at the translation splines' values in the femur's
/// frame and turned by the knee angle about z, the patella at its splines' values in the
/// tibia's frame, turned by its rotation spline's value.
#[test]
fn custom_transforms_compose_as_declared() {
    let (hf, ha) = (0.4, -0.15);
    // -0.349066: a knot of both knee translations and both patella translations
    let k = -0.349066;
    let o = frames(&[hf, ha, k], &[0.0; 3]);
    let r_f = matmul(&matmul(&about(2, hf), &about(0, ha)), &about(1, -0.0139));
    let got_f = common::rotation(&o[0][3..7]);
    for i in 0..3 {
        assert!(close(o[0][i], [0.0, 0.9, 0.0][i], 1e-14));
        for j in 0..3 {
            assert!(close(got_f[i][j], r_f[i][j], 1e-13), "{got_f:?} vs {r_f:?}");
        }
    }
    let d: [f64; 3] = std::array::from_fn(|i| o[1][i] - o[0][i]);
    let in_femur = mul_t(&r_f, d);
    let want = [-0.00117378, -0.466695, 0.0];
    for i in 0..3 {
        assert!(close(in_femur[i], want[i], 1e-13), "{in_femur:?}");
    }
    let r_t = matmul(&r_f, &about(2, k));
    let got_t = common::rotation(&o[1][3..7]);
    let dp: [f64; 3] = std::array::from_fn(|i| o[2][i] - o[1][i]);
    let in_tibia = mul_t(&got_t, dp);
    let want = [0.0527029, -0.0246096, 0.0024];
    for i in 0..3 {
        for j in 0..3 {
            assert!(close(got_t[i][j], r_t[i][j], 1e-13));
        }
        assert!(close(in_tibia[i], want[i], 1e-13), "{in_tibia:?}");
    }
    // -0.526391: a knot of the patella's rotation (0.270177 rad about z)
    let k = -0.526391;
    let o = frames(&[hf, ha, k], &[0.0; 3]);
    let r_t = common::rotation(&o[1][3..7]);
    let r_p = common::rotation(&o[2][3..7]);
    let rel = matmul(
        &std::array::from_fn(|i| std::array::from_fn(|j| r_t[j][i])),
        &r_p,
    );
    let want = about(2, 0.270177);
    for i in 0..3 {
        for j in 0..3 {
            assert!(close(rel[i][j], want[i][j], 1e-13), "{rel:?}");
        }
    }
}

/// Velocities (points and frames) equal central differences of positions along the
/// motion: the knee centre's and the patella's spline rates included.
#[test]
fn custom_joint_velocities_equal_differences_of_positions() {
    let p = custom_knee::Params::default();
    let mut r = common::rng(5);
    let h = 1e-6;
    for _ in 0..10 {
        let q: [f64; 3] = [
            r.random_range(-1.0..1.0),
            r.random_range(-0.4..0.4),
            r.random_range(-2.0..0.1),
        ];
        let u: [f64; 3] = std::array::from_fn(|_| r.random_range(-3.0..3.0));
        let at = |s: f64| -> [f64; 3] { std::array::from_fn(|i| q[i] + s * u[i]) };
        let (pp, pm) = (
            custom_knee::points(&p, &at(h), &u),
            custom_knee::points(&p, &at(-h), &u),
        );
        let pts = custom_knee::points(&p, &q, &u);
        for (k, pt) in pts.iter().enumerate() {
            for i in 0..3 {
                let fd = (pp[k][i] - pm[k][i]) / (2.0 * h);
                assert!(
                    (pt[3 + i] - fd).abs() < 1e-7,
                    "{} v{i} {} vs {fd}",
                    custom_knee::POINT_NAMES[k],
                    pt[3 + i]
                );
            }
        }
        // body-fixed angular velocity: R^T dR/dt = [w]x
        let (fp, fm, f0) = (frames(&at(h), &u), frames(&at(-h), &u), frames(&q, &u));
        for b in 0..3 {
            let (rp, rm, r0) = (
                common::rotation(&fp[b][3..7]),
                common::rotation(&fm[b][3..7]),
                common::rotation(&f0[b][3..7]),
            );
            let rd: [[f64; 3]; 3] =
                std::array::from_fn(|i| std::array::from_fn(|j| (rp[i][j] - rm[i][j]) / (2.0 * h)));
            let r0t = std::array::from_fn(|i| std::array::from_fn(|j| r0[j][i]));
            let w = matmul(&r0t, &rd);
            let fd = [w[2][1], w[0][2], w[1][0]];
            for i in 0..3 {
                assert!(
                    (f0[b][7 + i] - fd[i]).abs() < 1e-7,
                    "body {b}: {:?} vs {fd:?}",
                    &f0[b][7..]
                );
            }
        }
    }
}

/// Largest change of `T + V` over 1 s of RK4 at step `h` with no inputs.
fn energy_drift(h: f64, x0: &[f64], t_end: f64) -> (f64, f64, f64) {
    let m = custom_knee::Model::default();
    let traj = common::run(&m, vec![], SolverKind::Rk4, h, t_end, x0);
    let k = custom_knee::Params::default().k_knee;
    let e = |x: &[f64]| {
        m.kinetic_energy(x).unwrap()
            + m.potential_energy(x).unwrap()
            + 0.5 * k * (x[2] + 1.0).powi(2)
    };
    let e0 = e(&x0);
    let worst = traj
        .states
        .iter()
        .fold(0.0f64, |w, x| w.max((e(x) - e0).abs()));
    // the knee swings through the splines' pieces
    let knee = traj.states.iter().map(|x| x[2]);
    let (lo, hi) = (
        knee.clone().fold(f64::MAX, f64::min),
        knee.fold(f64::MIN, f64::max),
    );
    (worst, e0, hi - lo)
}

/// `T + V` (with the knee spring's `k (q + 1)^2 / 2`) is kept: to round-off order
/// between the splines' knots, and to 1e-9 relative while the knee crosses knots of
/// the knee and patella splines (where their third derivatives jump, so RK4 loses its
/// order there).
#[test]
fn the_leg_with_custom_joints_keeps_its_energy() {
    // the knee swings between -0.934 and -1.024 rad: no knot crossed
    let (w, e0, _) = energy_drift(1e-4, &[0.8, -0.2, -1.0, -1.0, 0.3, -1.0], 1.0);
    assert!(w < 1e-11 * e0, "energy drift {w:e} of {e0} between knots");
    // the knee swings between -1.202 and -0.757 rad, over the knots at -1.0472 and -0.698
    let (w, e0, span) = energy_drift(1e-4, &[0.3, 0.1, -1.2, 0.2, -0.1, -0.5], 1.0);
    assert!(span > 0.4, "the knee moved {span} rad");
    assert!(w < 1e-9 * e0, "energy drift {w:e} of {e0} across knots");
}

#[test]
fn custom_joints_kane_equals_lagrange_and_the_jacobian_equals_differences() {
    let p = custom_knee::Params::default();
    assert_eq!(custom_knee::cross_check::METHOD, "lagrange");
    let mut r = common::rng(8);
    for _ in 0..10 {
        let q: [f64; 3] = [
            r.random_range(-1.0..1.0),
            r.random_range(-0.4..0.4),
            r.random_range(-2.0..0.1),
        ];
        let u: [f64; 3] = std::array::from_fn(|_| r.random_range(-3.0..3.0));
        let (m1, f1) = custom_knee::mass_matrix_and_forcing(&p, &q, &u, &[]);
        let (m2, f2) = custom_knee::cross_check::mass_matrix_and_forcing(&p, &q, &u, &[]);
        for k in 0..9 {
            assert!(
                close(m1.as_slice()[k], m2.as_slice()[k], 1e-11),
                "M {m1} vs {m2}"
            );
        }
        for k in 0..3 {
            assert!(close(f1[k], f2[k], 1e-10), "f {f1} vs {f2}");
        }
        let m = custom_knee::Model::default();
        let system = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
        let x: Vec<f64> = q.iter().chain(&u).cloned().collect();
        let worst = jacobian_mismatch(&system, 0.0, &x)
            .unwrap()
            .expect("a generated Jacobian");
        assert!(worst < 1e-6, "Jacobian mismatch {worst:e}");
    }
}
