//! Muscle lengths as regression polynomials of the joint angles with the ranges they hold
//! over (`valid`), and muscles sharing their properties (`defaults`):
//! `tests/models/regression_lengths.rs` against hand derivatives of its polynomials, and
//! against the same model with every field written out.

// the tests use only some of each generated module
#![allow(dead_code)]

use biomotion::linkage;
use biomotion::runtime::{
    jacobian_mismatch, simulate, Inputs, LastSample, Model, ModelError, ModelSystem, SolverKind,
    SolverOptions, StepFailure,
};

#[path = "models/regression_lengths.rs"]
mod regression_lengths;
#[path = "models/regression_lengths_explicit.rs"]
mod regression_lengths_explicit;

use regression_lengths as shared;
use regression_lengths_explicit as explicit;

/// A small deterministic generator (the states need no statistics, only spread).
fn states(n: usize) -> Vec<[f64; shared::NS]> {
    let mut s = 0x2545f4914f6cdd1du64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let knee = -1.9 + 1.9 * next();
            let ankle = -0.5 + 0.9 * next();
            [
                knee,
                ankle,
                4.0 * next() - 2.0,
                4.0 * next() - 2.0,
                0.045 + 0.02 * next(),
                0.05 + 0.5 * next(),
                0.045 + 0.02 * next(),
                0.05 + 0.5 * next(),
            ]
        })
        .collect()
}

#[test]
fn moment_arms_are_the_polynomials_derivatives() {
    let p = shared::Params::default();
    for x in states(50) {
        let q = [x[0], x[1]];
        let (knee, ankle) = (q[0], q[1]);
        let l = shared::muscle_lengths(0.0, &p, &q, &[]);
        let r = shared::moment_arms(0.0, &p, &q, &[]);
        // L_g = 0.45 + 0.03 knee - 0.04 ankle + 0.01 knee ankle + 0.002 knee^2
        let lg = 0.45 + 0.03 * knee - 0.04 * ankle + 0.01 * knee * ankle + 0.002 * knee * knee;
        let ls = 0.30 - 0.04 * ankle + 0.003 * ankle * ankle;
        let rg = [
            -(0.03 + 0.01 * ankle + 0.004 * knee),
            -(-0.04 + 0.01 * knee),
        ];
        let rs = [0.0, -(-0.04 + 0.006 * ankle)];
        assert!((l[0] - lg).abs() < 1e-15 && (l[1] - ls).abs() < 1e-15);
        for k in 0..2 {
            assert!(
                (r[0][k] - rg[k]).abs() < 1e-15,
                "{k}: {} vs {}",
                r[0][k],
                rg[k]
            );
            assert!(
                (r[1][k] - rs[k]).abs() < 1e-15,
                "{k}: {} vs {}",
                r[1][k],
                rs[k]
            );
        }
    }
}

#[test]
fn shared_defaults_give_the_model_written_out() {
    let (a, b) = (shared::Model::default(), explicit::Model::default());
    assert_eq!(a.muscle_names(), b.muscle_names());
    assert_eq!(a.state_names(), b.state_names());
    for x in states(50) {
        let (mut da, mut db) = ([0.0; shared::NS], [0.0; shared::NS]);
        a.state_derivative(0.0, &x, &[], &mut da).unwrap();
        b.state_derivative(0.0, &x, &[], &mut db).unwrap();
        assert_eq!(da, db, "at {x:?}");
    }
    // the soleus keeps its own excitation over the shared one: its activation rises
    // towards 0.2, the gastrocnemius's towards 0.3 (he: A' = (u - A) / T_act when
    // rising)
    let x = [-0.3, 0.1, 0.0, 0.0, 0.056, 0.0, 0.05, 0.0];
    let mut dx = [0.0; shared::NS];
    a.state_derivative(0.0, &x, &[], &mut dx).unwrap();
    let act = shared::MUSCLE_STATES.map(|(_, a)| a.unwrap());
    assert!(dx[act[0]] > 0.0 && dx[act[1]] > 0.0);
    assert!(dx[act[0]] > dx[act[1]], "{} vs {}", dx[act[0]], dx[act[1]]);
    let m = shared::Model::default();
    let worst = jacobian_mismatch(
        &ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap(),
        0.0,
        &states(1)[0],
    )
    .unwrap()
    .expect("a generated Jacobian");
    assert!(worst < 1e-6, "Jacobian against differences: {worst:e}");
}

#[test]
fn a_run_that_leaves_a_valid_range_stops_naming_the_muscle() {
    let m = shared::Model::default();
    assert_eq!(m.valid_ranges().len(), 3);
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    // the knee straightening fast (10 rad/s): it passes 0.1 rad, the end of gastrocnemius's range
    let mut x0 = m.default_state();
    x0[0] = 0.08;
    x0[2] = 10.0;
    for solver in [SolverKind::Rk4, SolverKind::Dopri5, SolverKind::Bdf] {
        let opts = SolverOptions::new(1e-3, 0.5);
        let mut last = LastSample::default();
        let e = simulate(&sys, solver, &x0, 0.0, &opts, &mut last).unwrap_err();
        let step = e.step_error().expect("a failed step");
        match &step.cause {
            StepFailure::Model(ModelError::OutsideValidRange {
                muscle,
                coordinate,
                value,
                from,
                to,
            }) => {
                assert_eq!((*muscle, *coordinate), ("gastrocnemius", "knee"));
                assert!(*value > *to && (*from, *to) == (-2.0, 0.1), "{value}");
            }
            other => panic!("{}: {other}", solver.name()),
        }
        // the state that left it is the last written and the one the error names
        assert!(last.x[0] > 0.1, "{}: {}", solver.name(), last.x[0]);
        assert_eq!(step.state.values, last.x, "{}", solver.name());
        let text = e.to_string();
        assert!(
            text.contains("gastrocnemius") && text.contains("t = "),
            "{text}"
        );
    }
    // inside the ranges it runs
    let mut last = LastSample::default();
    simulate(
        &sys,
        SolverKind::Rk4,
        &m.default_state(),
        0.0,
        &SolverOptions::new(1e-3, 0.05),
        &mut last,
    )
    .unwrap();
}

#[test]
fn a_moment_arm_sweep_stays_in_the_valid_ranges() {
    let m = shared::Model::default();
    // the soleus over its ankle range: its arm 0.04 - 0.006 ankle, the polynomial's
    let s = biomotion::moment_arms::sweep(&m, Some("soleus"), "ankle", -0.6, 0.5, 12).unwrap();
    for (v, r) in s.values.iter().zip(&s.arms[0]) {
        assert!((r - (0.04 - 0.006 * v)).abs() < 1e-15, "{v}: {r}");
    }
    // beyond it the sweep is an error naming the muscle and the range
    let e = biomotion::moment_arms::sweep(&m, Some("soleus"), "ankle", -0.6, 0.7, 12)
        .unwrap_err()
        .to_string();
    assert!(e.contains("soleus") && e.contains("0.5"), "{e}");
    // the soleus does not cross the knee: its sweep over the knee is not held to the
    // gastrocnemius's knee range
    assert!(biomotion::moment_arms::sweep(&m, Some("soleus"), "knee", -2.5, 0.5, 5).is_ok());
    assert!(biomotion::moment_arms::sweep(&m, None, "knee", -2.5, 0.5, 5).is_err());
}
