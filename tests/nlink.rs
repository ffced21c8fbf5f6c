//! The n-link pendulums against independent derivations: Newton-Euler by hand for
//! n = 1 and 2, the energy balance dE/dt = T . u for every n, Kane against
//! Lagrange, and the generated Jacobian against finite differences.

mod common;

use biomotion::models;
use biomotion::runtime::{jacobian_mismatch, Inputs, ModelSystem, SolverKind};
use biomotion::Model;
use common::*;

/// n = 1 by hand: (I1 + m1 d1^2) q1'' = T1 - m1 g d1 cos q1.
#[test]
fn one_link_matches_newton_euler() {
    use models::nlink1::*;
    let p = Params::default();
    let mut r = rng(11);
    for _ in 0..200 {
        let x = random_state(&mut r, 1);
        let t = random_inputs(&mut r, 1);
        let a = accelerations(&p, &[x[0]], &[x[1]], &[t[0]]).unwrap()[0];
        let hand = (t[0] - p.m1 * p.g * p.d1 * x[0].cos()) / (p.I1 + p.m1 * p.d1 * p.d1);
        assert!(rel_err(a, hand, 1.0) < 1e-12, "q1'' {a} vs hand {hand}");
    }
}

/// n = 2 by hand (relative angles; h = m2 l1 d2 sin q2):
/// M11 = I1 + I2 + m1 d1^2 + m2 (l1^2 + d2^2 + 2 l1 d2 cos q2), M12 = I2 + m2 (d2^2 + l1 d2 cos q2),
/// M22 = I2 + m2 d2^2; f1 = T1 + h (2 u1 u2 + u2^2) - g ((m1 d1 + m2 l1) cos q1 + m2 d2 cos(q1 + q2)),
/// f2 = T2 - h u1^2 - g m2 d2 cos(q1 + q2).
#[test]
fn two_links_match_newton_euler() {
    use models::nlink2::*;
    let p = Params::default();
    let mut r = rng(12);
    for _ in 0..200 {
        let x = random_state(&mut r, 2);
        let t = random_inputs(&mut r, 2);
        let (q1, q2, u1, u2) = (x[0], x[1], x[2], x[3]);
        let (m, f) = mass_matrix_and_forcing(&p, &[q1, q2], &[u1, u2], &[t[0], t[1]]);
        let h = p.m2 * p.l1 * p.d2 * q2.sin();
        let c12 = (q1 + q2).cos();
        let m11 = p.I1
            + p.I2
            + p.m1 * p.d1 * p.d1
            + p.m2 * (p.l1 * p.l1 + p.d2 * p.d2 + 2.0 * p.l1 * p.d2 * q2.cos());
        let m12 = p.I2 + p.m2 * (p.d2 * p.d2 + p.l1 * p.d2 * q2.cos());
        let m22 = p.I2 + p.m2 * p.d2 * p.d2;
        let f1 = t[0] + h * (2.0 * u1 * u2 + u2 * u2)
            - p.g * ((p.m1 * p.d1 + p.m2 * p.l1) * q1.cos() + p.m2 * p.d2 * c12);
        let f2 = t[1] - h * u1 * u1 - p.g * p.m2 * p.d2 * c12;
        for (got, want) in [
            (m[(0, 0)], m11),
            (m[(0, 1)], m12),
            (m[(1, 0)], m12),
            (m[(1, 1)], m22),
        ] {
            assert!(rel_err(got, want, 1.0) < 1e-12, "M entry {got} vs {want}");
        }
        for (got, want) in [(f[0], f1), (f[1], f2)] {
            assert!(rel_err(got, want, 1.0) < 1e-12, "f entry {got} vs {want}");
        }
    }
}

fn all() -> Vec<Box<dyn Model>> {
    [
        "nlink1", "nlink2", "nlink3", "nlink5", "nlink8", "nlink10", "nlink20",
    ]
    .iter()
    .map(|n| models::by_name(n).expect(n))
    .collect()
}

/// Power balance for every n: d(T + V)/dt = sum_i T_i q_i' (joint torques with
/// relative angles), dE/dt from central differences of the generated energies
/// along the generated state derivative.
#[test]
fn energy_balance_every_n() {
    let mut r = rng(13);
    for m in all() {
        let n = m.n_coordinates();
        for _ in 0..20 {
            let x = random_state(&mut r, n);
            let t = random_inputs(&mut r, n);
            let mut dx = vec![0.0; 2 * n];
            m.state_derivative(0.0, &x, &t, &mut dx).unwrap();
            let e = |s: f64| {
                let y: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + s * b).collect();
                m.kinetic_energy(&y).unwrap() + m.potential_energy(&y).unwrap()
            };
            let eps = 1e-6;
            let de_dt = (e(eps) - e(-eps)) / (2.0 * eps);
            let power: f64 = (0..n).map(|i| t[i] * x[n + i]).sum();
            let scale = m.kinetic_energy(&x).unwrap().abs() + power.abs() + 1.0;
            assert!(
                (de_dt - power).abs() / scale < 1e-6,
                "{}: dE/dt {de_dt} vs T.u {power}",
                m.name()
            );
        }
    }
}

/// The mass matrix is symmetric positive definite at random configurations.
#[test]
fn mass_matrix_symmetric_positive_definite() {
    let mut r = rng(14);
    for m in all() {
        let n = m.n_coordinates();
        let mut mm = nalgebra::DMatrix::zeros(n, n);
        for _ in 0..20 {
            let x = random_state(&mut r, n);
            m.mass_matrix(&x, &mut mm).unwrap();
            assert!(
                (&mm - mm.transpose()).amax() < 1e-12 * mm.amax(),
                "{} mass matrix not symmetric",
                m.name()
            );
            assert!(
                mm.clone().cholesky().is_some(),
                "{} mass matrix not positive definite",
                m.name()
            );
        }
    }
}

/// Kane's method and Lagrange's equations give the same M and f (every model
/// small enough to carry both derivations).
#[test]
fn kane_equals_lagrange() {
    macro_rules! check {
        ($($m:ident),*) => {$({
            use models::$m::*;
            assert_eq!(cross_check::METHOD, "lagrange");
            let p = Params::default();
            let mut r = rng(15);
            for _ in 0..100 {
                let x = random_state(&mut r, NQ);
                let t = random_inputs(&mut r, NI);
                let (mut q, mut u, mut i) = ([0.0; NQ], [0.0; NQ], [0.0; NI]);
                q.copy_from_slice(&x[..NQ]);
                u.copy_from_slice(&x[NQ..]);
                i.copy_from_slice(&t);
                let (mk, fk) = mass_matrix_and_forcing(&p, &q, &u, &i);
                let (ml, fl) = cross_check::mass_matrix_and_forcing(&p, &q, &u, &i);
                let dm = (mk - ml).amax() / mk.amax();
                let df = (fk - fl).amax() / fk.amax().max(1.0);
                assert!(dm < 1e-12 && df < 1e-11, "{}: Kane vs Lagrange differ: M {dm:e}, f {df:e}", stringify!($m));
            }
        })*};
    }
    check!(arm, nlink1, nlink2, nlink3, nlink5, nlink8, nlink10);
}

/// Largest difference between central differences of the generated state
/// derivative at step `h` and the generated Jacobian, relative to the largest entry.
fn fd_gap(m: &dyn Model, x: &[f64], t: &[f64], h: f64) -> f64 {
    let n = x.len();
    let mut ja = nalgebra::DMatrix::zeros(n, n);
    assert!(
        m.jacobian(0.0, x, t, &mut ja).unwrap(),
        "{} has no symbolic Jacobian",
        m.name()
    );
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        m.state_derivative(0.0, &xp, t, &mut fp).unwrap();
        m.state_derivative(0.0, &xm, t, &mut fm).unwrap();
        for i in 0..n {
            worst = worst.max(((fp[i] - fm[i]) / (2.0 * h) - ja[(i, j)]).abs());
        }
    }
    worst / ja.amax()
}

/// The symbolic Jacobian of the state derivative is the limit of central finite
/// differences: the gap is small and shrinks like h^2 (a wrong Jacobian would
/// leave a gap that does not shrink).  The runtime's own check agrees for the
/// small models.
#[test]
fn jacobian_matches_finite_differences() {
    let mut r = rng(16);
    let mut list = all();
    list.push(models::by_name("arm").unwrap());
    // above the forward-mode partials' size, the analytical derivatives alone
    list.push(models::by_name("nlink50").unwrap());
    for m in &list {
        let n = m.n_coordinates();
        for _ in 0..3 {
            let x = random_state(&mut r, n);
            let t = random_inputs(&mut r, n);
            let (coarse, fine) = (
                fd_gap(m.as_ref(), &x, &t, 1e-3),
                fd_gap(m.as_ref(), &x, &t, 1e-4),
            );
            assert!(
                fine < 1e-6,
                "{}: Jacobian vs finite differences {fine:e}",
                m.name()
            );
            assert!(
                fine < 1e-11 || coarse / fine > 20.0,
                "{}: gap does not shrink like h^2: {coarse:e} -> {fine:e}",
                m.name()
            );
            if n <= 10 {
                let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(t.clone())).unwrap();
                let mismatch = jacobian_mismatch(&sys, 0.0, &x)
                    .unwrap()
                    .expect("analytic Jacobian");
                assert!(
                    mismatch < 1e-6,
                    "{}: runtime Jacobian check {mismatch:e}",
                    m.name()
                );
            }
        }
    }
}

/// Without gravity and torques a chain pinned at the origin keeps its angular momentum
/// about the origin (the pin's force passes through it); the generated `H_z` equals
/// `sum m (x vy - y vx) + I omega` from the centres of mass the model reports.
#[test]
fn angular_momentum_about_the_pin_is_kept_without_gravity() {
    let mut m = biomotion::models::by_name("nlink3").unwrap();
    m.set_param("g", 0.0).unwrap();
    let names = m.output_names();
    let col = |n: &str| names.iter().position(|x| x == n).unwrap();
    let (hz, ke) = (col("H_z"), col("kinetic_energy"));
    let mut out = vec![0.0; names.len()];
    let x0 = [0.3, -0.8, 1.2, 1.5, -2.0, 0.7];
    let traj = run(m.as_ref(), vec![0.0; 3], SolverKind::Rk4, 0.0005, 5.0, &x0);
    m.outputs(0.0, &x0, &[0.0; 3], &mut out).unwrap();
    let h0 = out[hz];
    // by hand from the reported centres of mass (link k: mass 1 + 0.1 k, I = m l^2 / 12)
    let mut hand = 0.0;
    let mut omega = 0.0;
    for k in 1..=3 {
        let mk = 1.0 + 0.1 * k as f64;
        omega += x0[2 + k];
        let (x, y) = (
            out[col(&format!("link{k}_com_x"))],
            out[col(&format!("link{k}_com_y"))],
        );
        let (vx, vy) = (
            out[col(&format!("link{k}_com_vx"))],
            out[col(&format!("link{k}_com_vy"))],
        );
        hand += mk * (x * vy - y * vx) + mk * 0.25 / 12.0 * omega;
    }
    assert!(
        (h0 - hand).abs() < 1e-12 * h0.abs().max(1.0),
        "H_z {h0} vs {hand}"
    );
    let mut worst = 0.0f64;
    for x in &traj.states {
        m.outputs(0.0, x, &[0.0; 3], &mut out).unwrap();
        worst = worst.max((out[hz] - h0).abs());
        assert!(out[ke].is_finite());
    }
    assert!(worst < 1e-9 * h0.abs(), "H_z drift {worst:e} of {h0}");
}
