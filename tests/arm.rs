//! The generated two-segment arm (Listing 2) against the listing's hand derivation,
//! and its simulated behaviour against the chapter's statements and conservation laws.

mod common;

use biomotion::hand::arm as hand;
use biomotion::hand_check::hand_params;
use biomotion::models::arm;
use biomotion::runtime::SolverKind;
use biomotion::Model;
use common::*;

/// 1000 random states, random torques and random parameters: mass matrix and
/// forcing equal the hand derivation (A..F) to 1e-12 relative.
#[test]
fn generated_equals_hand_derivation_numerically() {
    let mut r = rng(1);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let mut p = arm::Params::default();
        for name in ["m1", "m2", "I1", "I2", "d1", "cm1", "cm2"] {
            let v = p.get(name).unwrap() * (0.5 + rand::Rng::random::<f64>(&mut r));
            p.set(name, v).unwrap();
        }
        let x = random_state(&mut r, 2);
        let tq = random_inputs(&mut r, 2);
        let (q, u) = ([x[0], x[1]], [x[2], x[3]]);
        let (m, f) = arm::mass_matrix_and_forcing(&p, &q, &u, &[tq[0], tq[1]]);
        let (mh, fh) = hand::mass_matrix_and_forcing(&hand_params(&p), q, u, [tq[0], tq[1]]);
        let scale_m = mh[0][0].abs().max(mh[1][1].abs());
        let scale_f = fh[0].abs().max(fh[1].abs()).max(1e-300);
        for j in 0..2 {
            for k in 0..2 {
                worst = worst.max((m[(j, k)] - mh[j][k]).abs() / scale_m);
            }
            worst = worst.max((f[j] - fh[j]).abs() / scale_f);
        }
        let a = arm::accelerations(&p, &q, &u, &[tq[0], tq[1]]).unwrap();
        let ah = hand::accelerations(&hand_params(&p), q, u, [tq[0], tq[1]]);
        let scale_a = ah[0].abs().max(ah[1].abs()).max(1e-300);
        worst = worst
            .max((a[0] - ah[0]).abs() / scale_a)
            .max((a[1] - ah[1]).abs() / scale_a);
    }
    assert!(worst < 1e-12, "worst relative difference {worst:e}");
}

/// Angular momentum about the shoulder from the generated point kinematics:
/// sum of I w + m (r x v) over both segments.
fn angular_momentum(p: &arm::Params, x: &[f64]) -> f64 {
    let q = [x[0], x[1]];
    let u = [x[2], x[3]];
    let pts = arm::points(p, &q, &u);
    let idx = |name: &str| arm::POINT_NAMES.iter().position(|n| *n == name).unwrap();
    let g1 = pts[idx("upper_arm.com")];
    let g2 = pts[idx("forearm.com")];
    p.I1 * u[0]
        + p.I2 * u[1]
        + p.m1 * (g1[0] * g1[3] - g1[1] * g1[2])
        + p.m2 * (g2[0] * g2[3] - g2[1] * g2[2])
}

fn energy(model: &dyn Model, x: &[f64]) -> f64 {
    model.kinetic_energy(x).unwrap() + model.potential_energy(x).unwrap()
}

/// Worst relative drift of energy and angular momentum over a run.
fn drifts(h: f64, solver: SolverKind) -> (f64, f64) {
    let m = arm::Model::default();
    let x0 = m.default_state();
    let traj = run(&m, vec![0.0, 0.0], solver, h, 2.0, &x0);
    let (e0, l0) = (energy(&m, &x0), angular_momentum(&m.params, &x0));
    let mut de: f64 = 0.0;
    let mut dl: f64 = 0.0;
    for x in &traj.states {
        de = de.max(((energy(&m, x) - e0) / e0).abs());
        dl = dl.max(((angular_momentum(&m.params, x) - l0) / l0).abs());
    }
    (de, dl)
}

/// The listing's scheme (semi-implicit Euler, h = 0.002 s) keeps energy and angular
/// momentum to within its first-order error: small, and halving when h halves.
#[test]
fn listing_scheme_conserves_to_first_order() {
    let (e1, l1) = drifts(0.002, SolverKind::SemiImplicitEuler);
    let (e2, l2) = drifts(0.001, SolverKind::SemiImplicitEuler);
    assert!(
        e1 < 0.05 && l1 < 0.05,
        "drift at h=0.002: energy {e1:e}, momentum {l1:e}"
    );
    for (a, b, what) in [(e1, e2, "energy"), (l1, l2, "angular momentum")] {
        let ratio = a / b;
        assert!(
            (1.6..2.5).contains(&ratio),
            "{what} drift ratio under step halving {ratio} (first order expects 2)"
        );
    }
}

/// RK4 conserves both to fourth order: halving h cuts the drift about 16-fold.
#[test]
fn rk4_converges_under_step_halving() {
    let (e1, l1) = drifts(0.004, SolverKind::Rk4);
    let (e2, l2) = drifts(0.002, SolverKind::Rk4);
    assert!(e1 < 1e-4 && l1 < 1e-4, "rk4 drift {e1:e} {l1:e}");
    for (a, b) in [(e1, e2), (l1, l2)] {
        let ratio = a / b;
        assert!(
            ratio > 10.0 && ratio < 40.0,
            "rk4 drift ratio {ratio} (fourth order expects 16)"
        );
    }
    // and the listing's scheme converges to RK4's trajectory at first order: the
    // largest angle error over the first second halves with the step (over longer
    // spans the fast momentum exchange makes these steps pre-asymptotic)
    let m = arm::Model::default();
    let x0 = m.default_state();
    let h_ref = 0.0001;
    let reference = run(&m, vec![0.0; 2], SolverKind::Rk4, h_ref, 1.0, &x0);
    let max_err = |h: f64| {
        let tr = run(&m, vec![0.0; 2], SolverKind::SemiImplicitEuler, h, 1.0, &x0);
        let stride = (h / h_ref).round() as usize;
        tr.states
            .iter()
            .enumerate()
            .map(|(k, x)| (x[0] - reference.states[k * stride][0]).abs())
            .fold(0.0, f64::max)
    };
    let (e_a, e_b) = (max_err(0.001), max_err(0.0005));
    // a broken scheme would be off by radians; a first-order one by a few hundredths
    assert!(
        e_a < 0.2,
        "semi-implicit Euler at h = 1 ms is {e_a} rad off"
    );
    let ratio = e_a / e_b;
    assert!(
        (1.6..2.6).contains(&ratio),
        "semi-implicit Euler error ratio {ratio} under step halving (first order expects 2)"
    );
}

/// The chapter: momentum moves between the segments in a cycle of about 300 ms;
/// segment 2 briefly moves backwards in each cycle; about one revolution in 2 s.
#[test]
fn chapter_behaviour() {
    let m = arm::Model::default();
    let x0 = m.default_state();
    let traj = run(
        &m,
        vec![0.0; 2],
        SolverKind::SemiImplicitEuler,
        0.002,
        2.0,
        &x0,
    );
    // cycle: time between successive maxima of the forearm's angular velocity
    let w2: Vec<f64> = traj.states.iter().map(|x| x[3]).collect();
    let mut peaks = Vec::new();
    for i in 1..w2.len() - 1 {
        if w2[i] > w2[i - 1] && w2[i] >= w2[i + 1] && w2[i] > 0.0 {
            peaks.push(traj.times[i]);
        }
    }
    assert!(
        peaks.len() >= 4,
        "expected several exchange cycles in 2 s, found {}",
        peaks.len()
    );
    let period = (peaks[peaks.len() - 1] - peaks[0]) / (peaks.len() - 1) as f64;
    assert!(
        (0.2..0.4).contains(&period),
        "exchange cycle {period} s, chapter says about 0.3 s"
    );
    // backwards motion of segment 2 in each cycle
    for w in peaks.windows(2) {
        let backwards = traj
            .times
            .iter()
            .zip(&w2)
            .any(|(t, v)| *t > w[0] && *t < w[1] && *v < 0.0);
        assert!(
            backwards,
            "segment 2 does not move backwards between {} and {}",
            w[0], w[1]
        );
    }
    // one revolution in two seconds (the whole arm: mean of both angles)
    let last = traj.states.last().unwrap();
    let turns = ((last[0] - x0[0]) + (last[1] - x0[1])) / 2.0 / std::f64::consts::TAU;
    assert!(
        (0.7..1.3).contains(&turns),
        "the arm turned {turns} revolutions in 2 s, chapter says about one"
    );
}
