//! Ours against OpenSim at equal error on OpenSim's own forward runs
//! (`tests/fixtures/<model>/forward_accuracy.json`, by
//! scripts/fixtures/forward_accuracy_opensim.py: leg6dof9musc with the pelvis locked
//! from its default state and from issue 33's start, arm26 at excitation 0.3; 0.3 s
//! each, OpenSim 4.6's Manager at accuracy 1e-4, 1e-6 and 1e-8 with the wall time of
//! its `integrate`, and a reference at 1e-10).
//!
//! For each run and each of our solver settings this measures the error (largest
//! joint-angle difference from OpenSim's reference at its 0.01 s reporting times) and
//! the time, in process (criterion: `simulate` from the start state, samples every
//! 0.01 s as OpenSim reports them) and as a whole `biomotion simulate` process (start-up,
//! model lookup, equilibrium, run and a CSV of the same samples).  Then for each OpenSim
//! accuracy it prints our cheapest setting whose error is no larger than OpenSim's there,
//! with both ratios.  Run with `cargo bench --bench opensim_forward`.

#[path = "../tests/common/forward_accuracy.rs"]
mod forward_accuracy;

use biomotion::models;
use biomotion::runtime::{simulate, Inputs, ModelSystem, SolverKind, SolverOptions, Trajectory};
use biomotion::Model;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use forward_accuracy::{deviation_deg, start, Run};
use serde_json::Value;
use std::hint::black_box;
use std::process::Command;
use std::time::{Duration, Instant};

const MODELS: [(&str, &str); 2] = [
    ("leg6dof9musc", "leg6dof9musc_pelvis_locked"),
    ("arm26", "arm26"),
];

/// Our settings: dopri5 over a range of tolerances, radau5 and bdf at a few.
fn settings() -> Vec<Run> {
    let mut v: Vec<Run> = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
        .into_iter()
        .map(|s| Run {
            solver: SolverKind::Dopri5,
            setting: s,
        })
        .collect();
    for s in [1e-4, 1e-6, 1e-8] {
        v.push(Run {
            solver: SolverKind::Radau5,
            setting: s,
        });
    }
    for s in [1e-4, 1e-6] {
        v.push(Run {
            solver: SolverKind::Bdf,
            setting: s,
        });
    }
    v
}

fn fixture(model: &str) -> Value {
    let path = format!(
        "{}/tests/fixtures/{model}/forward_accuracy.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("JSON")
}

/// The `biomotion simulate` command of a run: the fixture's start as flags.
fn command(model: &dyn Model, case: &Value, run: Run, out: &std::path::Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_biomotion"));
    c.args([
        "simulate",
        model.name(),
        "--solver",
        run.solver.name(),
        "--t-end",
        "0.3",
    ]);
    c.args(["--dt-out", "0.01", "--out"]).arg(out);
    let tol = format!("{:e}", run.setting);
    c.args(["--rtol", &tol, "--atol", &tol]);
    let names = model.state_names();
    for (q, v) in case["initial"]["coordinates"].as_object().unwrap() {
        if names.iter().any(|n| n == q) {
            c.args(["--init", &format!("{q}={}", v.as_f64().unwrap())]);
        }
    }
    for m in model.muscle_names() {
        let s = &case["initial"]["muscles"][m.as_str()];
        c.args([
            "--init",
            &format!("{m}_A={}", s["activation"].as_f64().unwrap()),
        ]);
        c.args([
            "--init",
            &format!("{m}_L_CE={}", s["fiber_length"].as_f64().unwrap()),
        ]);
        c.args([
            "--input",
            &format!("e_{m}={}", s["excitation"].as_f64().unwrap()),
        ]);
    }
    if case["start"]["equilibrate"].as_bool().unwrap() {
        c.arg("--equilibrate");
    }
    c
}

/// Fastest of `n` runs of `f` (seconds).
fn fastest(n: usize, mut f: impl FnMut()) -> f64 {
    (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn opensim_forward(c: &mut Criterion) {
    let scratch = std::env::temp_dir().join(format!("biomotion-bench-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let mut summary = String::new();
    for (fixture_name, model_name) in MODELS {
        let f = fixture(fixture_name);
        let model = models::by_name(model_name).unwrap();
        let angles: Vec<String> = f["settings"]["angles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_str().unwrap().to_string())
            .collect();
        for case in f["runs"].as_array().unwrap() {
            let name = case["name"].as_str().unwrap();
            let (x0, e) = start(model.as_ref(), case);
            let sys = ModelSystem::new(model.as_ref(), Inputs::Constant(e)).unwrap();
            // (run, error, in-process s, process s)
            let mut ours: Vec<(Run, f64, f64, f64)> = Vec::new();
            for run in settings() {
                let mut opts =
                    SolverOptions::new(0.0, 0.3).with_tolerances(run.setting, run.setting);
                opts.output_interval = Some(0.01);
                let mut traj = Trajectory::new();
                if let Err(err) = simulate(&sys, run.solver, &x0, 0.0, &opts, &mut traj) {
                    summary += &format!("{model_name} {name}, {run}: fails: {err}\n");
                    continue;
                }
                // the same run again in this process must complete too (arm26's wrap
                // jets are cached per thread: a repeated run can differ in the last bits)
                let repeated = (0..3).find_map(|_| {
                    simulate(&sys, run.solver, &x0, 0.0, &opts, &mut Trajectory::new()).err()
                });
                if let Some(err) = repeated {
                    summary +=
                        &format!("{model_name} {name}, {run}: completes once, then fails: {err}\n");
                    continue;
                }
                let error = deviation_deg(
                    model.as_ref(),
                    &angles,
                    &traj,
                    &case["reference"]["trajectory"],
                );
                let id = format!("{model_name}_{name}/{}_{:e}", run.solver, run.setting);
                c.benchmark_group("opensim_forward_0.3s").bench_function(
                    BenchmarkId::from_parameter(&id),
                    |b| {
                        b.iter(|| {
                            let mut t = Trajectory::new();
                            simulate(&sys, run.solver, black_box(&x0), 0.0, &opts, &mut t).unwrap();
                            t
                        })
                    },
                );
                let in_process = fastest(21, || {
                    let mut t = Trajectory::new();
                    simulate(&sys, run.solver, black_box(&x0), 0.0, &opts, &mut t).unwrap();
                });
                let out = scratch.join("run.csv");
                let process = fastest(11, || {
                    let o = command(model.as_ref(), case, run, &out).output().unwrap();
                    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                });
                ours.push((run, error, in_process, process));
            }
            summary += &format!("\n{model_name} {name} (0.3 s):\n");
            for (run, err, t, p) in &ours {
                summary += &format!(
                    "  ours {run}: error {err:.2e} deg, {:.3} ms in process, {:.2} ms as a process\n",
                    t * 1e3,
                    p * 1e3
                );
            }
            for acc in case["accuracies"].as_array().unwrap() {
                let (a, err, wall) = (
                    acc["accuracy"].as_f64().unwrap(),
                    acc["error_deg"].as_f64().unwrap(),
                    acc["wall_time_fastest_s"].as_f64().unwrap(),
                );
                let pick = |k: fn(&(Run, f64, f64, f64)) -> f64| {
                    ours.iter()
                        .filter(|o| o.1 <= err)
                        .min_by(|x, y| k(x).total_cmp(&k(y)))
                        .copied()
                };
                summary += &format!(
                    "  OpenSim accuracy {a:e}: error {err:.2e} deg, {:.1} ms\n",
                    wall * 1e3
                );
                match (pick(|o| o.2), pick(|o| o.3)) {
                    (Some(n), Some(p)) => {
                        summary += &format!(
                            "    equal error, in process: {} ({:.2e} deg) {:.3} ms = {:.0}x; as a process: {} ({:.2e} deg) {:.2} ms = {:.0}x\n",
                            n.0, n.1, n.2 * 1e3, wall / n.2, p.0, p.1, p.3 * 1e3, wall / p.3
                        );
                    }
                    _ => summary += "    none of our settings is as accurate\n",
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    eprintln!("\n== ours against OpenSim at equal error ==\n{summary}");
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1));
    targets = opensim_forward
}
criterion_main!(benches);
