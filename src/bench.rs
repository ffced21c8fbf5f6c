//! `biomotion bench`: the cost of the generated n-link dynamics (planar `nlinkN`,
//! spatial `chain3d_N`) on this machine, one row per model (operations, the build script's derivation time, and
//! nanoseconds per call of accelerations, state derivative and Jacobian).
//!
//! Each figure is the median over repeats of the mean wall-clock time of a batch of
//! calls (a batch lasts at least `min_batch`), through the runtime `Model`
//! interface on one thread.  `cargo bench` (criterion) measures the same calls with
//! statistics; this command exists so a user can compare with other tools quickly.

use crate::runtime::Model;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Chain lengths of the table.
pub const SIZES: [usize; 8] = [1, 2, 3, 5, 8, 10, 20, 50];

/// Lengths of the spatial chains (`chain3d_N`) in the table.
pub const SPATIAL_SIZES: [usize; 7] = [1, 2, 3, 4, 6, 12, 30];

/// The other spatial models in the table (ball and free joints, the branched tree,
/// OpenSim's leg with its nine muscles), with their degrees of freedom.
pub const SPATIAL_MODELS: [(&str, usize); 4] = [
    ("top", 3),
    ("free_body3d", 6),
    ("gait3d", 21),
    ("leg6dof9musc", 6),
];

/// One row of the table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchRow {
    pub n: usize,
    pub model: String,
    /// operations in the generated mass matrix + forcing
    pub ops: usize,
    /// seconds the build script spent deriving and emitting the model
    pub derive_s: f64,
    pub accelerations_ns: f64,
    pub state_derivative_ns: f64,
    /// `None` when the model has no generated Jacobian
    pub jacobian_ns: Option<f64>,
    /// which clock the nanoseconds are: "wall"
    pub clock: &'static str,
}

/// Median of `repeats` batch means of `f`, in nanoseconds per call.
pub fn time_per_call(mut f: impl FnMut(), repeats: usize, min_batch: Duration) -> f64 {
    // size the batch so one batch takes at least `min_batch`
    let mut calls = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..calls {
            f();
        }
        if t.elapsed() >= min_batch || calls >= 1 << 30 {
            break;
        }
        calls *= 2;
    }
    let mut means: Vec<f64> = (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..calls {
                f();
            }
            t.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    means[means.len() / 2]
}

/// A non-trivial state of an n-link chain: angles 0.3 rad, speeds 0.5 rad/s (a unit
/// quaternion keeps its declared initial value).
pub fn bench_state(model: &dyn Model) -> Vec<f64> {
    let (n, nv) = (model.n_coordinates(), model.n_speeds());
    let mut x = model.default_state();
    let quaternions = model.quaternions();
    for (k, v) in x[..n].iter_mut().enumerate() {
        if !quaternions.iter().any(|&s| (s..s + 4).contains(&k)) {
            *v = 0.3;
        }
    }
    x[n..n + nv].fill(0.5);
    x
}

/// Measure one model.
pub fn measure(model: &dyn Model, n: usize, repeats: usize, min_batch: Duration) -> BenchRow {
    let x = bench_state(model);
    let inputs = vec![0.1; model.input_names().len()];
    let nx = model.n_states();
    let mut dx = vec![0.0; nx];
    let mut qdd = vec![0.0; model.n_speeds()];
    let mut jac = nalgebra::DMatrix::zeros(nx, nx);
    let has_jac = model.jacobian(0.0, &x, &inputs, &mut jac).unwrap_or(false);
    let acc = time_per_call(
        || {
            let _ = black_box(model.accelerations(black_box(&x), black_box(&inputs), &mut qdd));
        },
        repeats,
        min_batch,
    );
    let sd = time_per_call(
        || {
            let _ =
                black_box(model.state_derivative(0.0, black_box(&x), black_box(&inputs), &mut dx));
        },
        repeats,
        min_batch,
    );
    let jn = has_jac.then(|| {
        time_per_call(
            || {
                let _ = black_box(model.jacobian(0.0, black_box(&x), black_box(&inputs), &mut jac));
            },
            repeats,
            min_batch,
        )
    });
    BenchRow {
        n,
        model: model.name().to_string(),
        ops: model.op_count(),
        derive_s: model.derive_seconds(),
        accelerations_ns: acc,
        state_derivative_ns: sd,
        jacobian_ns: jn,
        clock: "wall",
    }
}

/// The table for every planar `nlinkN` of [`SIZES`] and spatial `chain3d_N` of
/// [`SPATIAL_SIZES`] that exists.
pub fn table(repeats: usize, min_batch: Duration) -> Vec<BenchRow> {
    let planar = SIZES.iter().map(|&n| (n, format!("nlink{n}")));
    let spatial = SPATIAL_SIZES.iter().map(|&n| (n, format!("chain3d_{n}")));
    let others = SPATIAL_MODELS.iter().map(|&(m, n)| (n, m.to_string()));
    planar
        .chain(spatial)
        .chain(others)
        .filter_map(|(n, name)| crate::models::by_name(&name).map(|m| (n, m)))
        .map(|(n, m)| measure(m.as_ref(), n, repeats, min_batch))
        .collect()
}
