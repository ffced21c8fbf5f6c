//! The ODE-system layer: finite-difference Jacobians against analytic ones, and
//! the model adapter with its input kinds.

mod common;

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    finite_difference_jacobian, jacobian_mismatch, Inputs, Model, ModelError, ModelSystem,
    OdeSystem, SolverKind, SolverOptions,
};
use common::{max_error, run};
use nalgebra::DMatrix;

#[test]
fn finite_differences_match_analytic_jacobians() {
    let vdp = VanDerPol { mu: 2.5 };
    let act = ActivatedOscillator {
        tau: 0.05,
        q0: 0.0,
        u0: 0.0,
        a0: 0.0,
    };
    let cases: [(&dyn OdeSystem, Vec<f64>); 5] = [
        (&vdp, vec![1.3, -0.7]),
        (&vdp, vec![-2.0, 4.0]),
        (&act, vec![0.1, 0.2, 0.3]),
        (&BlowUp { x0: 1.0 }, vec![123.0]),
        (
            &StiffRelaxation {
                lambda: 1000.0,
                x0: 0.0,
            },
            vec![0.5],
        ),
    ];
    for (sys, x) in cases {
        let m = jacobian_mismatch(sys, 0.3, &x)
            .unwrap()
            .expect("has a Jacobian");
        assert!(m < 1e-8, "mismatch {m} at {x:?}");
    }
}

/// f(x) = (x0^2 x1, sin x1 + 1e-3 x0): entries of very different size.
struct Scaled;

impl OdeSystem for Scaled {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        dx[0] = x[0] * x[0] * x[1];
        dx[1] = x[1].sin() + 1e-3 * x[0];
        Ok(())
    }
}

#[test]
fn finite_difference_step_scales_with_the_coordinate() {
    let x = [1.0e4, 2.0];
    let mut fd = DMatrix::zeros(2, 2);
    finite_difference_jacobian(&Scaled, 0.0, &x, &mut fd).unwrap();
    let exact = [[2.0 * x[0] * x[1], x[0] * x[0]], [1e-3, x[1].cos()]];
    for i in 0..2 {
        for j in 0..2 {
            let rel = (fd[(i, j)] - exact[i][j]).abs() / exact[i][j].abs();
            assert!(
                rel < 1e-8,
                "J[{i}][{j}] = {} vs {}",
                fd[(i, j)],
                exact[i][j]
            );
        }
    }
    assert_eq!(
        jacobian_mismatch(&Scaled, 0.0, &x).unwrap(),
        None,
        "no analytic Jacobian"
    );
}

/// Van der Pol with a sign error in one Jacobian entry.
struct WrongJacobian(VanDerPol);

impl OdeSystem for WrongJacobian {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {
        self.0.rhs(t, x, dx)
    }
    fn jacobian(&self, t: f64, x: &[f64], jac: &mut DMatrix<f64>) -> Result<bool, ModelError> {
        self.0.jacobian(t, x, jac)?;
        jac[(1, 0)] = -jac[(1, 0)];
        Ok(true)
    }
}

#[test]
fn the_jacobian_oracle_catches_a_wrong_entry() {
    let m = jacobian_mismatch(&WrongJacobian(VanDerPol { mu: 1.0 }), 0.0, &[1.0, 1.0])
        .unwrap()
        .unwrap();
    assert!(m > 1.0, "mismatch {m}");
}

#[test]
fn model_system_binds_constant_inputs() {
    let model = SpringModel {
        mass: 2.0,
        stiffness: 8.0,
    };
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![3.0])).unwrap();
    assert_eq!((sys.dim(), sys.n_coordinates()), (2, 1));
    assert_eq!(sys.state_names(), vec!["q", "q_dot"]);
    let mut dx = [0.0; 2];
    sys.rhs(0.0, &[0.5, -1.0], &mut dx).unwrap();
    assert_eq!(dx, [-1.0, (-8.0 * 0.5 + 3.0) / 2.0]);
    let mut out = [0.0; 2];
    sys.outputs(0.0, &[0.5, -1.0], &mut out).unwrap();
    assert_eq!(out, [-4.0, 0.5 * 2.0 * 1.0 + 0.5 * 8.0 * 0.25]);
    assert!(jacobian_mismatch(&sys, 0.0, &[0.5, -1.0]).unwrap().unwrap() < 1e-9);
    // Static equilibrium under the constant force: q = F / k, at rest.
    let (traj, _) = run(
        &sys,
        SolverKind::Rk4,
        &[3.0 / 8.0, 0.0],
        &SolverOptions::new(0.01, 1.0),
    );
    assert!(max_error(&traj, |_| vec![3.0 / 8.0, 0.0]) < 1e-15);
}

#[test]
fn model_system_rejects_wrong_input_lengths() {
    let model = SpringModel::default();
    let e = ModelSystem::new(&model, Inputs::Constant(vec![1.0, 2.0]))
        .err()
        .unwrap();
    assert_eq!(
        e,
        ModelError::InputLength {
            model: "spring",
            expected: 1,
            got: 2
        }
    );
    let sys = ModelSystem::new(&model, Inputs::from_vec_fn(|_, _| vec![])).unwrap();
    let e = sys.rhs(0.0, &[0.0, 0.0], &mut [0.0; 2]).unwrap_err();
    assert_eq!(
        e,
        ModelError::InputLength {
            model: "spring",
            expected: 1,
            got: 0
        }
    );
}

#[test]
fn time_inputs_drive_the_model_and_keep_the_analytic_jacobian() {
    let model = SpringModel::default();
    let sys = ModelSystem::new(&model, Inputs::time(|t, u| u[0] = t)).unwrap();
    let mut jac = DMatrix::zeros(2, 2);
    assert!(sys.jacobian(0.0, &[0.0, 0.0], &mut jac).unwrap());
    let (traj, _) = run(
        &sys,
        SolverKind::Rk4,
        &model.default_state(),
        &SolverOptions::new(0.01, 5.0),
    );
    let err = max_error(&traj, |t| model.exact_ramp_response(t));
    assert!(err < 1e-8, "ramp response error {err}");
}

#[test]
fn feedback_inputs_use_finite_differences_for_the_jacobian() {
    // F = -c q' (a damper in feedback): the model's own Jacobian would miss it.
    let model = SpringModel {
        mass: 1.0,
        stiffness: 4.0,
    };
    let c = 0.8;
    let sys = ModelSystem::new(&model, Inputs::feedback(move |_, x, u| u[0] = -c * x[1])).unwrap();
    let mut jac = DMatrix::zeros(2, 2);
    assert!(!sys.jacobian(0.0, &[0.1, 0.2], &mut jac).unwrap());
    finite_difference_jacobian(&sys, 0.0, &[0.1, 0.2], &mut jac).unwrap();
    assert!(
        (jac[(1, 1)] + c).abs() < 1e-9,
        "d q''/d q' = {}",
        jac[(1, 1)]
    );
    // Damped oscillator q'' + c q' + 4 q = 0 from q = 1: exact underdamped solution.
    let wd = (4.0 - c * c / 4.0f64).sqrt();
    let exact = |t: f64| {
        let e = (-c * t / 2.0).exp();
        let q = e * ((wd * t).cos() + c / (2.0 * wd) * (wd * t).sin());
        let u = -e * (4.0 / wd) * (wd * t).sin();
        vec![q, u]
    };
    let (traj, s) = run(
        &sys,
        SolverKind::BackwardEuler,
        &[1.0, 0.0],
        &SolverOptions::new(1e-4, 2.0),
    );
    assert!(s.fd_jacobians > 0);
    let err = max_error(&traj, exact);
    assert!(err < 1e-3, "damped oscillator error {err}");
}
