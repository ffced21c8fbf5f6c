//! Cost of the generated dynamics per call: accelerations, state derivative and
//! Jacobian of every n-link model, and a full simulation of the arm (2 s at the
//! listing's h = 0.002 s); OpenSim's leg6dof9musc: its state derivative per call and
//! the 0.3 s forward run of `tests/leg6dof9musc.rs` (pelvis locked, every excitation
//! 0.2, muscles starting in static equilibrium).  Run with `cargo bench --bench dynamics`.

use biomotion::linkage;
use biomotion::models;

// sixteen contact spheres under a free block (the contact scale test)
#[path = "../tests/models/contact_grid.rs"]
mod contact_grid;
use biomotion::runtime::{
    simulate, Inputs, LastSample, Model, ModelSystem, OdeSystem, SolverKind, SolverOptions,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;

/// A fixed, non-trivial state: every angle 0.3 rad, every speed 0.5 rad/s.
fn state(n: usize) -> Vec<f64> {
    let mut x = vec![0.3; n];
    x.extend(vec![0.5; n]);
    x
}

macro_rules! per_model {
    ($c:expr, $($m:ident),*) => {$({
        use models::$m::*;
        let p = Params::default();
        let x = state(NQ);
        let (mut q, mut u, mut xs) = ([0.0; NQ], [0.0; NQ], [0.0; NX]);
        q.copy_from_slice(&x[..NQ]);
        u.copy_from_slice(&x[NQ..]);
        xs.copy_from_slice(&x);
        let inputs = [0.1; NI];
        $c.benchmark_group("accelerations").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
            b.iter(|| accelerations(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
        });
        $c.benchmark_group("state_derivative").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
            b.iter(|| state_derivative(black_box(&p), black_box(&xs), black_box(&inputs)))
        });
        $c.benchmark_group("accelerations_dense").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
            b.iter(|| accelerations_dense(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
        });
        $c.benchmark_group("accelerations_recursive").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
            b.iter(|| accelerations_recursive(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
        });
    })*};
}

macro_rules! jacobian_per_model {
    ($c:expr, $($m:ident),*) => {$({
        use models::$m::*;
        let p = Params::default();
        let x = state(NQ);
        let mut xs = [0.0; NX];
        xs.copy_from_slice(&x);
        let inputs = [0.1; NI];
        $c.benchmark_group("jacobian").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
            b.iter(|| jacobian(black_box(&p), black_box(&xs), black_box(&inputs)))
        });
    })*};
}

/// Spatial models (quaternions among the coordinates in some): at
/// `biomotion::bench::bench_state` (angles 0.3 rad, speeds 0.5, quaternions as declared).
macro_rules! spatial_per_model {
    ($c:expr, [$($m:ident),*], [$($j:ident),*]) => {
        $({
            use models::$m::*;
            let p = Params::default();
            let x = biomotion::bench::bench_state(&Model::default());
            let (mut q, mut u) = ([0.0; NQ], [0.0; NV]);
            q.copy_from_slice(&x[..NQ]);
            u.copy_from_slice(&x[NQ..NX]);
            let inputs = [0.1; NI];
            $c.benchmark_group("accelerations").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
                b.iter(|| accelerations(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
            });
            $c.benchmark_group("accelerations_dense").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
                b.iter(|| accelerations_dense(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
            });
            $c.benchmark_group("accelerations_recursive").bench_function(BenchmarkId::from_parameter(stringify!($m)), |b| {
                b.iter(|| accelerations_recursive(black_box(&p), black_box(&q), black_box(&u), black_box(&inputs)))
            });
        })*
        $({
            use models::$j::*;
            let p = Params::default();
            let x = biomotion::bench::bench_state(&Model::default());
            let mut xs = [0.0; NX];
            xs.copy_from_slice(&x[..NX]);
            let inputs = [0.1; NI];
            $c.benchmark_group("jacobian").bench_function(BenchmarkId::from_parameter(stringify!($j)), |b| {
                b.iter(|| jacobian(black_box(&p), black_box(&xs), black_box(&inputs)))
            });
        })*
    };
}

fn dynamics(c: &mut Criterion) {
    per_model!(c, arm, nlink1, nlink2, nlink3, nlink5, nlink8, nlink10, nlink20, nlink50);
    jacobian_per_model!(c, arm, nlink1, nlink2, nlink3, nlink5, nlink8, nlink10, nlink20, nlink50);
    spatial_per_model!(
        c,
        [chain3d_6, chain3d_12, chain3d_30, top, free_body3d, gait3d],
        [chain3d_6, chain3d_12, chain3d_30, top, free_body3d, gait3d]
    );
}

fn simulation(c: &mut Criterion) {
    let model = models::by_name("arm").unwrap();
    let x0 = model.default_state();
    let sys = ModelSystem::new(model.as_ref(), Inputs::Constant(vec![0.0; 2])).unwrap();
    let opts = SolverOptions::new(0.002, 2.0);
    for solver in [SolverKind::SemiImplicitEuler, SolverKind::Rk4] {
        c.bench_function(&format!("simulate_arm_2s/{}", solver.name()), |b| {
            b.iter(|| {
                let mut last = LastSample::default();
                simulate(&sys, solver, black_box(&x0), 0.0, &opts, &mut last).unwrap();
                last
            })
        });
    }
}

/// leg6dof9musc with the pelvis locked, every excitation 0.2, activations 0.05 and
/// fibers in static equilibrium (OpenSim's `equilibrateMuscles`).
fn leg_start() -> (Vec<f64>, Vec<f64>) {
    use models::leg6dof9musc_pelvis_locked as leg;
    let m = leg::Model::default();
    let mut x = leg::DEFAULT_STATE.to_vec();
    for i in 0..leg::NM {
        x[leg::NX + 2 * i + 1] = 0.05;
    }
    let e = vec![0.2; leg::NI];
    m.equilibrate_muscles(0.0, &mut x, &e).unwrap();
    (x, e)
}

fn musculoskeletal(c: &mut Criterion) {
    use models::leg6dof9musc_pelvis_locked as leg;
    let (x0, e) = leg_start();
    let p = leg::Params::default();
    let x: [f64; leg::NS] = std::array::from_fn(|i| x0[i]);
    let inputs: [f64; leg::NI] = std::array::from_fn(|i| e[i]);
    c.benchmark_group("state_derivative").bench_function(
        BenchmarkId::from_parameter("leg6dof9musc_pelvis_locked"),
        |b| b.iter(|| leg::state_derivative(black_box(&p), 0.0, black_box(&x), &inputs)),
    );
    // the whole state's Jacobian: skeleton, muscle lengths, fiber lengths, activations
    c.benchmark_group("jacobian").bench_function(
        BenchmarkId::from_parameter("leg6dof9musc_pelvis_locked"),
        |b| b.iter(|| leg::jacobian(black_box(&p), 0.0, black_box(&x), &inputs)),
    );
    // arm26, whose BIClong wraps an ellipsoid computed at run time: states along the
    // elbow's range, cycled so that the per-thread cache of wrap jets (which answers a
    // state's repeated requests) is missed, as in a simulation
    {
        use models::arm26;
        let p = arm26::Params::default();
        let states: Vec<[f64; arm26::NS]> = (0..64)
            .map(|k| {
                let mut x = arm26::DEFAULT_STATE;
                x[0] = 0.3;
                x[1] = 0.1 + 2.0 * k as f64 / 63.0;
                x
            })
            .collect();
        let inputs = [0.2; arm26::NI];
        let mut k = 0;
        c.benchmark_group("state_derivative").bench_function(
            BenchmarkId::from_parameter("arm26"),
            |b| {
                b.iter(|| {
                    k = (k + 1) % states.len();
                    arm26::state_derivative(black_box(&p), 0.0, black_box(&states[k]), &inputs)
                })
            },
        );
        c.benchmark_group("jacobian")
            .bench_function(BenchmarkId::from_parameter("arm26"), |b| {
                b.iter(|| {
                    k = (k + 1) % states.len();
                    arm26::jacobian(black_box(&p), 0.0, black_box(&states[k]), &inputs)
                })
            });
    }
    // one ellipsoid wrap's jet by order (0: the length; 1: and its gradient; 2: and its
    // Hessian), for a line across the long axis (OpenSim's fan of 298 closest points)
    // and one nearly along it (its cross-section, no fan); the ends move a little from
    // call to call, so the jet cache is missed
    {
        use biomotion::runtime::wrapping::{
            ellipsoid_jet, Method, ELLIPSOID_ARGS, ELLIPSOID_ENDS_AT,
        };
        // radii, no side, the hybrid method, then the ends
        let jet_args = |ends: [f64; 6]| {
            let mut a = [0.0; ELLIPSOID_ARGS];
            a[..ELLIPSOID_ENDS_AT].copy_from_slice(&[
                0.045,
                0.03,
                0.025,
                -1.0,
                0.0,
                Method::Hybrid.code(),
            ]);
            a[ELLIPSOID_ENDS_AT..].copy_from_slice(&ends);
            a
        };
        let across = jet_args([0.035, 0.03, 0.03, -0.03, -0.035, -0.028]);
        let along = jet_args([0.06, 0.012, 0.004, -0.055, -0.002, 0.008]);
        for (label, args) in [("fan", across), ("cross_section", along)] {
            for order in [0u8, 1, 2] {
                let mut k = 0u32;
                c.benchmark_group("ellipsoid_jet").bench_function(
                    BenchmarkId::from_parameter(format!("{label}_order{order}")),
                    |b| {
                        b.iter(|| {
                            k = k.wrapping_add(1);
                            let mut a = args;
                            a[ELLIPSOID_ENDS_AT] += f64::from(k % 1024) * 1e-9;
                            ellipsoid_jet(black_box(&a), order)[1]
                        })
                    },
                );
            }
        }
    }
    let model = models::by_name("leg6dof9musc_pelvis_locked").unwrap();
    // every joint's reaction: the state derivative, the muscle elements, then the
    // generated Newton-Euler of the subtrees with the paths' wrenches
    c.benchmark_group("joint_reactions").bench_function(
        BenchmarkId::from_parameter("leg6dof9musc_pelvis_locked"),
        |b| b.iter(|| model.joint_reactions(0.0, black_box(&x0), &e).unwrap()),
    );
    let sys = ModelSystem::new(model.as_ref(), Inputs::Constant(e)).unwrap();
    let mut dopri = SolverOptions::new(0.0, 0.3);
    dopri.rtol = 1e-4;
    dopri.atol = 1e-4;
    let mut radau = SolverOptions::new(0.0, 0.3);
    (radau.rtol, radau.atol) = (1e-4, 1e-4);
    for (solver, opts, label) in [
        (SolverKind::Dopri5, dopri, "dopri5_tol1e-4"),
        (SolverKind::Radau5, radau, "radau5_tol1e-4"),
        (SolverKind::Rk4, SolverOptions::new(1e-3, 0.3), "rk4_h1e-3"),
    ] {
        c.bench_function(&format!("simulate_leg6dof9musc_0.3s/{label}"), |b| {
            b.iter(|| {
                let mut last = LastSample::default();
                simulate(&sys, solver, black_box(&x0), 0.0, &opts, &mut last).unwrap();
                last
            })
        });
    }
    // backward Euler (h = 1 ms, 0.3 s) on the generated Jacobian and on central
    // differences of the state derivative (the same system without its Jacobian)
    let be = SolverOptions::new(1e-3, 0.3);
    let differenced = WithoutJacobian(&sys);
    for (system, label) in [
        (&sys as &dyn OdeSystem, "generated_jacobian"),
        (&differenced as &dyn OdeSystem, "finite_differences"),
    ] {
        let mut last = LastSample::default();
        let s = simulate(system, SolverKind::BackwardEuler, &x0, 0.0, &be, &mut last).unwrap();
        eprintln!(
            "backward Euler, leg6dof9musc 0.3 s, {label}: {} RHS evaluations, {} Jacobians, {} by differences",
            s.rhs_evaluations, s.jacobian_evaluations, s.fd_jacobians
        );
        c.bench_function(
            &format!("simulate_leg6dof9musc_0.3s/backward_euler_h1e-3_{label}"),
            |b| {
                b.iter(|| {
                    let mut last = LastSample::default();
                    simulate(
                        system,
                        SolverKind::BackwardEuler,
                        black_box(&x0),
                        0.0,
                        &be,
                        &mut last,
                    )
                    .unwrap();
                    last
                })
            },
        );
    }
}

/// Issue 12's drop landing and the sixteen-contact block: per call, and the landing's
/// 0.4 s by radau5, bdf, dopri5 (tolerance 1e-6) and backward Euler (1 ms), with the shipped
/// friction transition velocity (0.2 m/s) and Simbody's default (0.01 m/s).
fn contact(c: &mut Criterion) {
    use models::drop_landing as leg;
    let p = leg::Params::default();
    let x: [f64; leg::NS] = leg::DEFAULT_STATE;
    c.benchmark_group("state_derivative")
        .bench_function(BenchmarkId::from_parameter("drop_landing"), |b| {
            b.iter(|| leg::state_derivative(black_box(&p), 0.0, black_box(&x), &[]))
        });
    c.benchmark_group("jacobian")
        .bench_function(BenchmarkId::from_parameter("drop_landing"), |b| {
            b.iter(|| leg::jacobian(black_box(&p), 0.0, black_box(&x), &[]))
        });
    // sixteen contacts in 3-D, the block pressed 2 mm into the ground, sliding
    {
        use contact_grid as grid;
        let p = grid::Params::default();
        let mut x: [f64; grid::NS] = grid::DEFAULT_STATE;
        x[1] = 0.028;
        c.benchmark_group("state_derivative")
            .bench_function(BenchmarkId::from_parameter("contact_grid"), |b| {
                b.iter(|| grid::state_derivative(black_box(&p), black_box(&x), &[]))
            });
        c.benchmark_group("jacobian")
            .bench_function(BenchmarkId::from_parameter("contact_grid"), |b| {
                b.iter(|| grid::jacobian(black_box(&p), black_box(&x), &[]))
            });
    }
    for v_t in [0.2, 0.01] {
        let mut model = leg::Model::default();
        model.params.v_transition = v_t;
        let sys = ModelSystem::new(&model, Inputs::Constant(vec![])).unwrap();
        let tol = SolverOptions::new(1e-4, 0.4).with_tolerances(1e-6, 1e-6);
        let mut runs = vec![
            (SolverKind::Radau5, tol.clone(), "radau5_tol1e-6"),
            (SolverKind::Bdf, tol.clone(), "bdf_tol1e-6"),
            (SolverKind::Dopri5, tol, "dopri5_tol1e-6"),
        ];
        if v_t == 0.2 {
            runs.push((
                SolverKind::BackwardEuler,
                SolverOptions::new(1e-3, 0.4),
                "backward_euler_h1e-3",
            ));
        }
        for (solver, opts, label) in runs {
            c.bench_function(&format!("drop_landing_0.4s_vt{v_t}/{label}"), |b| {
                b.iter(|| {
                    let mut last = LastSample::default();
                    simulate(&sys, solver, black_box(&x), 0.0, &opts, &mut last).unwrap();
                    last
                })
            });
        }
    }
}

/// A system's state derivative without its Jacobian: the solvers difference it.
struct WithoutJacobian<'a>(&'a dyn OdeSystem);

impl OdeSystem for WithoutJacobian<'_> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn n_coordinates(&self) -> usize {
        self.0.n_coordinates()
    }
    fn n_speeds(&self) -> usize {
        self.0.n_speeds()
    }
    fn rhs(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), biomotion::runtime::ModelError> {
        self.0.rhs(t, x, dx)
    }
    fn state_names(&self) -> Vec<String> {
        self.0.state_names()
    }
    fn check_accepted(&self, t: f64, x: &[f64]) -> Result<(), biomotion::runtime::ModelError> {
        self.0.check_accepted(t, x)
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = dynamics, simulation, musculoskeletal, contact
}
criterion_main!(benches);
