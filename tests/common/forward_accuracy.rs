//! OpenSim's forward runs at three accuracies and a tight reference
//! (`tests/fixtures/<model>/forward_accuracy.json`, by
//! scripts/fixtures/forward_accuracy_opensim.py) against ours with every solver:
//! the start the fixture names, our own muscle equilibrium where it asks for one,
//! and the joint angles at its reporting times.

use biomotion::runtime::{simulate, Inputs, ModelSystem, SolverKind, SolverOptions, Trajectory};
use biomotion::Model;
use serde_json::Value;

/// One of our runs: a solver with its step (fixed-step) or tolerances (adaptive).
#[derive(Debug, Clone, Copy)]
pub struct Run {
    pub solver: SolverKind,
    /// fixed step, or the tolerance (rtol = atol) of an adaptive method
    pub setting: f64,
}

impl Run {
    fn options(self, t_end: f64, dt: f64) -> SolverOptions {
        let mut o = if self.solver.is_adaptive() {
            SolverOptions::new(0.0, t_end).with_tolerances(self.setting, self.setting)
        } else {
            SolverOptions::new(self.setting, t_end)
        };
        o.output_interval = Some(dt);
        o
    }
}

impl std::fmt::Display for Run {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = if self.solver.is_adaptive() {
            "tolerance"
        } else {
            "h"
        };
        write!(f, "{} at {what} {:e}", self.solver, self.setting)
    }
}

/// The state of a fixture run's start: its coordinates (zero speeds), each muscle's
/// activation as given, the fiber lengths from our equilibrium if the run asks
/// for it (else OpenSim's defaults, in the fixture), and the excitations.
pub fn start(model: &dyn Model, run: &Value) -> (Vec<f64>, Vec<f64>) {
    let names = model.state_names();
    let mut x = model.default_state();
    let index = |n: &str| {
        names
            .iter()
            .position(|s| s == n)
            .unwrap_or_else(|| panic!("no state `{n}` in {names:?}"))
    };
    for (c, v) in run["initial"]["coordinates"].as_object().unwrap() {
        if let Some(k) = names.iter().position(|s| s == c) {
            x[k] = v.as_f64().unwrap();
        }
    }
    let nq = model.n_coordinates();
    x[nq..nq + model.n_speeds()].fill(0.0);
    let muscles = model.muscle_names();
    let mut e = vec![0.0; model.input_names().len()];
    for m in &muscles {
        let s = &run["initial"]["muscles"][m.as_str()];
        x[index(&format!("{m}_L_CE"))] = s["fiber_length"].as_f64().unwrap();
        x[index(&format!("{m}_A"))] = s["activation"].as_f64().unwrap();
        let k = model
            .input_names()
            .iter()
            .position(|i| *i == format!("e_{m}"))
            .expect("an excitation input per muscle");
        e[k] = s["excitation"].as_f64().unwrap();
    }
    if run["start"]["equilibrate"].as_bool().unwrap() {
        model
            .equilibrate_muscles(0.0, &mut x, &e)
            .expect("equilibrium");
    }
    (x, e)
}

/// The largest joint-angle difference (degrees) of `traj` from `rows` at their times.
pub fn deviation_deg(model: &dyn Model, angles: &[String], traj: &Trajectory, rows: &Value) -> f64 {
    let names = model.state_names();
    let cols: Vec<usize> = angles
        .iter()
        .map(|a| names.iter().position(|s| s == a).expect("an angle state"))
        .collect();
    let mut worst: f64 = 0.0;
    for row in rows.as_array().unwrap() {
        let t = row["time"].as_f64().unwrap();
        let k = traj
            .times
            .iter()
            .position(|s| (s - t).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no sample at t = {t}"));
        for (a, &c) in angles.iter().zip(&cols) {
            worst = worst.max((traj.states[k][c] - row[a.as_str()].as_f64().unwrap()).abs());
        }
    }
    worst.to_degrees()
}

/// One of our runs against OpenSim's: its largest joint-angle difference (degrees)
/// from OpenSim's reference and from OpenSim's run at the accuracy nearest ours
/// (the reference for a fixed-step run), and OpenSim's own error there.
#[derive(Debug, Clone)]
pub struct Compared {
    pub case: String,
    pub run: Run,
    pub vs_reference: f64,
    pub vs_same_accuracy: f64,
    pub opensim_error: f64,
}

/// Each of `runs` from each of the fixture's starts: it completes, and its joint
/// angles are compared with OpenSim's.
pub fn compare(model: &dyn Model, fixture: &Value, runs: &[Run]) -> Vec<Compared> {
    let s = &fixture["settings"];
    let t_end = s["end_time"].as_f64().unwrap();
    let dt = s["report_interval"].as_f64().unwrap();
    let angles: Vec<String> = s["angles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap().to_string())
        .collect();
    let mut report = Vec::new();
    for case in fixture["runs"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let (x0, e) = start(model, case);
        let sys = ModelSystem::new(model, Inputs::Constant(e)).unwrap();
        for &run in runs {
            let mut traj = Trajectory::new();
            simulate(
                &sys,
                run.solver,
                &x0,
                0.0,
                &run.options(t_end, dt),
                &mut traj,
            )
            .unwrap_or_else(|err| panic!("{} {name}, {run}: {err}", model.name()));
            let vs_reference =
                deviation_deg(model, &angles, &traj, &case["reference"]["trajectory"]);
            let nearest = case["accuracies"]
                .as_array()
                .unwrap()
                .iter()
                .min_by(|a, b| {
                    let d =
                        |v: &Value| (v["accuracy"].as_f64().unwrap().ln() - run.setting.ln()).abs();
                    d(a).total_cmp(&d(b))
                })
                .unwrap();
            let vs_same_accuracy = if run.solver.is_adaptive() {
                deviation_deg(model, &angles, &traj, &nearest["trajectory"])
            } else {
                vs_reference
            };
            let c = Compared {
                case: name.to_string(),
                run,
                vs_reference,
                vs_same_accuracy,
                opensim_error: nearest["error_deg"].as_f64().unwrap(),
            };
            eprintln!(
                "{} {name}, {run}: {:.2e} deg from OpenSim's reference, {:.2e} from OpenSim at accuracy {:e} (whose own error is {:.2e})",
                model.name(),
                c.vs_reference,
                c.vs_same_accuracy,
                nearest["accuracy"].as_f64().unwrap(),
                c.opensim_error
            );
            report.push(c);
        }
    }
    report
}
