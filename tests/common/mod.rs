//! Shared helpers of the integration tests: seeded random states and a
//! simulation runner.  No symbolic algebra here (that lives in tests/symbolic.rs).
#![allow(dead_code)]

pub mod cli;
pub mod fixtures;
pub mod forward_accuracy;
pub mod jacobian;
pub mod outputs;

use biomotion::runtime::{simulate, Inputs, ModelSystem, SolverKind, SolverOptions, Trajectory};
use biomotion::Model;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A random state: angles in (-pi, pi), speeds in (-5, 5) rad/s.
pub fn random_state(r: &mut StdRng, n: usize) -> Vec<f64> {
    let mut x: Vec<f64> = (0..n)
        .map(|_| r.random_range(-std::f64::consts::PI..std::f64::consts::PI))
        .collect();
    x.extend((0..n).map(|_| r.random_range(-5.0..5.0)));
    x
}

pub fn random_inputs(r: &mut StdRng, n: usize) -> Vec<f64> {
    (0..n).map(|_| r.random_range(-3.0..3.0)).collect()
}

pub fn run(
    model: &dyn Model,
    inputs: Vec<f64>,
    solver: SolverKind,
    h: f64,
    t_end: f64,
    x0: &[f64],
) -> Trajectory {
    let sys = ModelSystem::new(model, Inputs::Constant(inputs)).expect("inputs");
    let opts = SolverOptions::new(h, t_end);
    let mut traj = Trajectory::new();
    simulate(&sys, solver, x0, 0.0, &opts, &mut traj).expect("simulation runs");
    traj
}

/// max |a - b| / max(|b|, floor)
pub fn rel_err(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

/// `R` (body to ground) of a unit quaternion `[w, x, y, z]`.
pub fn rotation(q: &[f64]) -> [[f64; 3]; 3] {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}
