//! The chapter's experiments and exercises, by name (`biomotion experiment NAME`).
//!
//! Each experiment runs declared models (from `models/`) through the runtime, prints
//! a short table and writes its figure and data under an output directory.  One
//! file per chapter model: [`cyclist`], [`arm`], [`muscle`], [`knee`], [`javelin`].
//! The functions behind the tables are public so that the tests assert the same
//! numbers the command prints.

pub mod arm;
pub mod cyclist;
pub mod javelin;
pub mod knee;
pub mod landing;
pub mod muscle;

use crate::plot::{plot_figure, Figure, PlotError};
use crate::runtime::{
    simulate, Inputs, Model, ModelError, ModelSystem, RunSummary, SimulationError, SolverKind,
    SolverOptions, Trajectory,
};
use crate::setup::{model_by_name, SetupError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why an experiment could not be carried out (a run that stops by the chapter's
/// own rule, like the knee's eccentric abort, is a result, not an error).
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error("unknown experiment `{name}`; experiments are: {known}")]
    Unknown { name: String, known: String },
    #[error(transparent)]
    Setup(#[from] SetupError),
    #[error("model `{model}`: {cause}")]
    Model { model: String, cause: ModelError },
    #[error("{0}")]
    Run(String),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("writing `{path}`: {cause}")]
    Io {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{0}")]
    Option(String),
}

/// Settings shared by the experiments.
#[derive(Debug, Clone)]
pub struct ExperimentOptions {
    /// where figures and CSV files go (created if missing)
    pub out_dir: PathBuf,
    /// `simplex` or `annealing` (javelin-optimize)
    pub method: String,
    /// random seed (javelin-optimize with annealing)
    pub seed: u64,
}

impl Default for ExperimentOptions {
    fn default() -> Self {
        ExperimentOptions {
            out_dir: PathBuf::from("experiments"),
            method: "simplex".into(),
            seed: 1,
        }
    }
}

/// What an experiment found: a table, notes, and the files it wrote.
#[derive(Debug, Clone, Default)]
pub struct Report {
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    pub notes: Vec<String>,
    pub files: Vec<PathBuf>,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{}", self.title)?;
        let cols = self.header.len();
        let mut width = vec![0; cols];
        for row in std::iter::once(&self.header).chain(&self.rows) {
            for (i, c) in row.iter().enumerate().take(cols) {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let line = |row: &Vec<String>| {
            let mut s = String::new();
            for (i, c) in row.iter().enumerate().take(cols) {
                let _ = write!(s, "{}{c:>w$}", if i == 0 { "" } else { "  " }, w = width[i]);
            }
            s
        };
        if cols > 0 {
            writeln!(f, "{}", line(&self.header))?;
            for r in &self.rows {
                writeln!(f, "{}", line(r))?;
            }
        }
        for n in &self.notes {
            writeln!(f, "{n}")?;
        }
        for p in &self.files {
            writeln!(f, "wrote {}", p.display())?;
        }
        Ok(())
    }
}

type Runner = fn(&ExperimentOptions) -> Result<Report, ExperimentError>;

/// Every experiment: name, what it does, and its runner.
pub const EXPERIMENTS: &[(&str, &str, Runner)] = &[
    ("cyclist-printed", "Listing 1 as printed (Euler, h = 20 s) and with the text's h = 0.01 s, against the exact solution", cyclist::printed),
    ("cyclist-altitude-k", "k = 0.15 and k = 0.135 (1000 m): steady-state speed and when the run has settled", cyclist::drag_at_altitude),
    ("cyclist-step-size", "Fig. 4.9.3: forward Euler with h = 0.01, 2, 10, 20 s against the exact tanh solution", cyclist::step_size),
    ("cyclist-max-step", "exercise 1: the largest h with at most 5% speed error at every time", cyclist::max_step),
    ("cyclist-pedalling", "exercise 2: constant propulsive force, and constant power with a force cap", cyclist::pedalling),
    ("cyclist-altitude", "exercise 3: air drag that falls off with altitude along the slope", cyclist::altitude),
    ("arm-torques", "exercise 4: constant shoulder and elbow torques (Q1 = Ms - Me, Q2 = Me)", arm::torques),
    ("arm-vertical", "exercise 5: the arm in a vertical plane (double pendulum) against the horizontal arm", arm::vertical),
    ("muscle-ramp", "Listing 3 / Fig. 4.9.5: isometric, shortening ramp, isometric", muscle::ramp),
    ("muscle-eccentric", "exercise 6: the eccentric branch; isokinetic lengthening", muscle::eccentric),
    ("knee-extension", "Listing 4 / Fig. 4.9.6: force and knee angle for R_f = 0.033 and 0.066 m", knee::extension),
    ("knee-states", "exercise 7: the state variables of the knee model", knee::states),
    ("knee-moment-arm-sweep", "exercise 8: the moment arm that maximises angular velocity at full extension", knee::moment_arm_sweep),
    ("knee-activation", "exercise 9: activation dynamics (eq. 21, eq. 22) from A(0) = 0", knee::activation),
    ("javelin-throw", "the chapter's throw javelin([0.5 0 0.1])", javelin::throw),
    ("javelin-vacuum", "the javelin without air against the projectile formula", javelin::vacuum),
    ("javelin-optimize", "optimal release by Nelder-Mead simplex (--method simplex) or simulated annealing (--method annealing)", javelin::optimize),
    ("drop-landing-solvers", "issue 12: the drop landing by radau5, bdf, dopri5 and backward Euler, work against accuracy", landing::solvers),
];

/// Run the experiment called `name`.
pub fn run(name: &str, options: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let (_, _, f) = EXPERIMENTS
        .iter()
        .find(|(n, _, _)| *n == name)
        .ok_or_else(|| ExperimentError::Unknown {
            name: name.to_string(),
            known: EXPERIMENTS
                .iter()
                .map(|e| e.0)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    std::fs::create_dir_all(&options.out_dir).map_err(|cause| ExperimentError::Io {
        path: options.out_dir.clone(),
        cause,
    })?;
    f(options)
}

/// A model by name with parameters set.
pub fn model_with(name: &str, params: &[(&str, f64)]) -> Result<Box<dyn Model>, ExperimentError> {
    let mut m = model_by_name(name)?;
    for (k, v) in params {
        m.set_param(k, *v).map_err(|cause| ExperimentError::Model {
            model: name.to_string(),
            cause,
        })?;
    }
    Ok(m)
}

/// One run: every sample kept, and how it ended (a failed step keeps the samples
/// before it).
pub struct Outcome {
    pub trajectory: Trajectory,
    pub result: Result<RunSummary, SimulationError>,
}

impl Outcome {
    /// The last sample's time.
    pub fn t_final(&self) -> f64 {
        self.trajectory.times.last().copied().unwrap_or(f64::NAN)
    }
    /// The last sample's state.
    pub fn x_final(&self) -> &[f64] {
        self.trajectory
            .states
            .last()
            .map(|x| x.as_slice())
            .unwrap_or(&[])
    }
    /// `end time` or the stop event, or the error, as a short text.
    pub fn ending(&self) -> String {
        match &self.result {
            Ok(s) => match &s.stop {
                crate::runtime::StopReason::EndTime => "end time".to_string(),
                crate::runtime::StopReason::Event { name, .. } => name.clone(),
            },
            Err(e) => match e.step_error() {
                Some(se) => match &se.cause {
                    crate::runtime::StepFailure::Model(ModelError::Eccentric { .. }) => {
                        format!("eccentric abort at t = {:.4} s", se.t)
                    }
                    cause => format!("stopped at t = {:.4} s: {cause}", se.t),
                },
                None => e.to_string(),
            },
        }
    }
}

/// Run `model` from `x0` with `solver` and fixed step `h` to `t_end`, with the
/// model's declared stop conditions by the listings' sample-based rule (the run
/// ends at the first step where a condition holds, as in the chapter) and
/// constant `inputs` (zero if empty).
pub fn run_model(
    model: &dyn Model,
    solver: SolverKind,
    h: f64,
    t_end: f64,
    x0: &[f64],
    inputs: &[f64],
) -> Result<Outcome, ExperimentError> {
    let events = crate::simulation::stop_events_at_sample(model);
    run_model_with_events(model, solver, h, t_end, x0, inputs, events)
}

/// As [`run_model`], with the stop conditions located by root finding on the
/// solver's interpolant (the run ends at the crossing, not at the next step).
pub fn run_model_located(
    model: &dyn Model,
    solver: SolverKind,
    h: f64,
    t_end: f64,
    x0: &[f64],
    inputs: &[f64],
) -> Result<Outcome, ExperimentError> {
    let events = crate::simulation::stop_events(model);
    run_model_with_events(model, solver, h, t_end, x0, inputs, events)
}

fn run_model_with_events(
    model: &dyn Model,
    solver: SolverKind,
    h: f64,
    t_end: f64,
    x0: &[f64],
    inputs: &[f64],
    events: Vec<crate::runtime::StopEvent>,
) -> Result<Outcome, ExperimentError> {
    let inputs = if inputs.is_empty() {
        vec![0.0; model.input_names().len()]
    } else {
        inputs.to_vec()
    };
    let system = ModelSystem::new(model, Inputs::Constant(inputs)).map_err(|cause| {
        ExperimentError::Model {
            model: model.name().to_string(),
            cause,
        }
    })?;
    let mut options = SolverOptions::new(h, t_end);
    options.events = events;
    let mut trajectory = Trajectory::new();
    let result = simulate(&system, solver, x0, 0.0, &options, &mut trajectory);
    if let Err(SimulationError::InvalidOptions(m)) = &result {
        return Err(ExperimentError::Run(m.clone()));
    }
    Ok(Outcome { trajectory, result })
}

/// Run with the model's declared solver, step, end time and initial state.
pub fn run_default(model: &dyn Model) -> Result<Outcome, ExperimentError> {
    let s = model.default_settings();
    let solver =
        SolverKind::from_name(s.solver).map_err(|e| ExperimentError::Run(e.to_string()))?;
    run_model(model, solver, s.step, s.t_end, &model.default_state(), &[])
}

/// Output `name` of `model` along a trajectory.
pub fn output_series(
    model: &dyn Model,
    trajectory: &Trajectory,
    name: &str,
) -> Result<Vec<(f64, f64)>, ExperimentError> {
    let names = model.output_names();
    let k = names.iter().position(|n| n == name).ok_or_else(|| {
        ExperimentError::Run(format!("model `{}` has no output `{name}`", model.name()))
    })?;
    let inputs = vec![0.0; model.input_names().len()];
    let mut out = vec![0.0; names.len()];
    let mut v = Vec::with_capacity(trajectory.len());
    for (&t, x) in trajectory.times.iter().zip(&trajectory.states) {
        model
            .outputs(t, x, &inputs, &mut out)
            .map_err(|cause| ExperimentError::Model {
                model: model.name().to_string(),
                cause,
            })?;
        v.push((t, out[k]));
    }
    Ok(v)
}

/// State `name` of `model` along a trajectory, scaled.
pub fn state_series(
    model: &dyn Model,
    trajectory: &Trajectory,
    name: &str,
    scale: f64,
) -> Result<Vec<(f64, f64)>, ExperimentError> {
    let k = model
        .state_names()
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| {
            ExperimentError::Run(format!("model `{}` has no state `{name}`", model.name()))
        })?;
    Ok(trajectory
        .times
        .iter()
        .zip(&trajectory.states)
        .map(|(&t, x)| (t, x[k] * scale))
        .collect())
}

/// Write `columns` (name, values of equal length) as CSV to `dir/file`.
pub fn write_csv(
    dir: &Path,
    file: &str,
    columns: &[(&str, Vec<f64>)],
) -> Result<PathBuf, ExperimentError> {
    let path = dir.join(file);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}",
        columns.iter().map(|c| c.0).collect::<Vec<_>>().join(",")
    );
    let rows = columns.iter().map(|c| c.1.len()).max().unwrap_or(0);
    for r in 0..rows {
        let line: Vec<String> = columns
            .iter()
            .map(|c| c.1.get(r).map(|v| format!("{v:?}")).unwrap_or_default())
            .collect();
        let _ = writeln!(s, "{}", line.join(","));
    }
    std::fs::write(&path, s).map_err(|cause| ExperimentError::Io {
        path: path.clone(),
        cause,
    })?;
    Ok(path)
}

/// Draw `figure` to `dir/file`.
pub fn write_figure(dir: &Path, file: &str, figure: &Figure) -> Result<PathBuf, ExperimentError> {
    let path = dir.join(file);
    plot_figure(figure, &path)?;
    Ok(path)
}

/// `x` with `digits` decimals.
pub fn fmt(x: f64, digits: usize) -> String {
    format!("{x:.digits$}")
}
