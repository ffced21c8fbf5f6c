//! A simulation run as the command line describes it: a model by name, optional
//! solver, step, end time, parameters, initial values and constant inputs; the
//! samples go to a CSV file (flushed row by row) and optionally to a plot.

use crate::plot::{image_format, plot_trajectory, PlotError, PlotSamples};
use crate::runtime::{
    simulate, CsvSink, Inputs, Model, ModelSystem, ProgressHook, RunSummary, SimulationError,
    SinkError, SolverKind, SolverOptions, StopEvent, Tee, UnknownSolver,
};
use crate::setup::{apply_params, constant_inputs, initial_state, model_by_name, SetupError};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// At most this many samples are kept in memory for a plot.
pub const MAX_PLOT_POINTS: usize = 5000;

/// The stop events of a model's declared stop conditions (`stop { .. }`): each
/// ends a run at the first sample where its value is `>= 0`.
pub fn stop_events(model: &dyn Model) -> Vec<StopEvent> {
    let names = model.stop_names();
    if names.is_empty() {
        return Vec::new();
    }
    let shared: std::sync::Arc<dyn Model> = std::sync::Arc::from(model.boxed_clone());
    let count = names.len();
    names
        .into_iter()
        .enumerate()
        .map(|(i, name)| {
            let m = shared.clone();
            StopEvent {
                name,
                condition: std::sync::Arc::new(move |_t: f64, x: &[f64]| {
                    // checked after every step: no allocation for the usual few conditions
                    let mut small = [0.0f64; 8];
                    let mut large = Vec::new();
                    let v: &mut [f64] = if count <= small.len() {
                        &mut small[..count]
                    } else {
                        large.resize(count, 0.0);
                        &mut large
                    };
                    m.stop_values(x, v).is_ok() && v[i] >= 0.0
                }),
            }
        })
        .collect()
}

/// What the user asked for; `None` means the model's declared default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunRequest {
    pub model: String,
    pub solver: Option<String>,
    pub step: Option<f64>,
    pub t_end: Option<f64>,
    pub params: Vec<(String, f64)>,
    pub init: Vec<(String, f64)>,
    pub inputs: Vec<(String, f64)>,
    pub atol: Option<f64>,
    pub rtol: Option<f64>,
}

/// Why a run could not start, or failed outside the integration itself.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Setup(#[from] SetupError),
    #[error(transparent)]
    Solver(#[from] UnknownSolver),
    #[error("{0}")]
    Option(String),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("cannot create `{path}`: {cause}")]
    Create {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("writing `{path}` failed: {cause}")]
    Sink { path: PathBuf, cause: SinkError },
}

/// A run ready to go: the model with its parameters, the solver and the start.
pub struct PreparedRun {
    pub model: Box<dyn Model>,
    pub solver: SolverKind,
    pub options: SolverOptions,
    pub x0: Vec<f64>,
    pub inputs: Vec<f64>,
}

impl std::fmt::Debug for PreparedRun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedRun")
            .field("model", &self.model.name())
            .field("solver", &self.solver)
            .field("options", &self.options)
            .field("x0", &self.x0)
            .field("inputs", &self.inputs)
            .finish()
    }
}

fn positive(name: &str, v: f64) -> Result<f64, RunError> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(RunError::Option(format!(
            "{name} must be a positive number, got {v}"
        )))
    }
}

impl PreparedRun {
    /// Resolve names and defaults; every user error is reported here, before any file
    /// is written.
    pub fn new(request: &RunRequest) -> Result<Self, RunError> {
        let mut model = model_by_name(&request.model)?;
        apply_params(
            model.as_mut(),
            request.params.iter().map(|(k, v)| (k.as_str(), *v)),
        )?;
        let x0 = initial_state(
            model.as_ref(),
            request.init.iter().map(|(k, v)| (k.as_str(), *v)),
        )?;
        let inputs = constant_inputs(
            model.as_ref(),
            request.inputs.iter().map(|(k, v)| (k.as_str(), *v)),
        )?;
        let settings = model.default_settings();
        let solver = SolverKind::from_name(request.solver.as_deref().unwrap_or(settings.solver))?;
        let step = positive("--h", request.step.unwrap_or(settings.step))?;
        let t_end = request.t_end.unwrap_or(settings.t_end);
        if !(t_end >= 0.0 && t_end.is_finite()) {
            return Err(RunError::Option(format!(
                "--t-end must be a non-negative number, got {t_end}"
            )));
        }
        let mut options = SolverOptions::new(step, t_end);
        if request.atol.is_some() || request.rtol.is_some() {
            if solver != SolverKind::Dopri5 {
                return Err(RunError::Option(format!(
                    "--atol/--rtol only apply to the adaptive solver dopri5, not {solver}"
                )));
            }
            let check = |name: &str, v: f64| {
                if v >= 0.0 && v.is_finite() {
                    Ok(v)
                } else {
                    Err(RunError::Option(format!(
                        "{name} must be a non-negative number, got {v}"
                    )))
                }
            };
            options.atol = check("--atol", request.atol.unwrap_or(options.atol))?;
            options.rtol = check("--rtol", request.rtol.unwrap_or(options.rtol))?;
        }
        let fixed_steps = (t_end / step).round();
        if !solver.is_adaptive() && fixed_steps > 1e10 {
            return Err(RunError::Option(format!(
                "t_end / h = {fixed_steps:e} steps is too many; use a larger --h"
            )));
        }
        // the model's declared stop conditions (full extension, landing, ...)
        options.stop_events = stop_events(model.as_ref());
        Ok(PreparedRun {
            model,
            solver,
            options,
            x0,
            inputs,
        })
    }

    /// Number of steps of a fixed-step run (`None` for dopri5, which chooses its steps).
    pub fn fixed_steps(&self) -> Option<usize> {
        (!self.solver.is_adaptive())
            .then(|| (self.options.t_end / self.options.step).round() as usize)
    }

    /// Run, writing every sample to the CSV file at `csv` (and keeping samples for a
    /// plot at `plot`).  Returns an error only when the run could not start; a failing
    /// integration is reported in [`RunOutcome::result`] after the CSV holds every
    /// sample computed before the failure (and the plot, if asked for, shows them).
    pub fn run(
        mut self,
        csv: &Path,
        plot: Option<&Path>,
        progress: Option<ProgressHook>,
    ) -> Result<RunOutcome, RunError> {
        if let Some(path) = plot {
            image_format(path)?;
        }
        self.options.progress = progress;
        let system = ModelSystem::new(self.model.as_ref(), Inputs::Constant(self.inputs.clone()))
            .map_err(|cause| {
            RunError::Setup(SetupError::Model {
                model: self.model.name().to_string(),
                cause,
            })
        })?;
        let create = |path: &Path| {
            File::create(path).map_err(|cause| RunError::Create {
                path: path.to_path_buf(),
                cause,
            })
        };
        if let Some(path) = plot {
            // Fail before the run, not after it, when the plot cannot be written.
            create(path)?;
        }
        let file = create(csv)?;
        let mut sink =
            CsvSink::for_model(BufWriter::new(file), &system).map_err(|cause| RunError::Sink {
                path: csv.to_path_buf(),
                cause,
            })?;
        // Fixed-step runs sample every step: thin long ones out for the plot.  dopri5
        // samples only its accepted steps, which are few: keep them all.
        let mut plot_samples = match self.fixed_steps() {
            Some(n) => PlotSamples::for_expected(n + 1, MAX_PLOT_POINTS),
            None => PlotSamples::every(1),
        };
        let result = if plot.is_some() {
            let mut tee = Tee(&mut sink, &mut plot_samples);
            simulate(&system, self.solver, &self.x0, 0.0, &self.options, &mut tee)
        } else {
            simulate(
                &system,
                self.solver,
                &self.x0,
                0.0,
                &self.options,
                &mut sink,
            )
        };
        let rows = sink.rows();
        drop(sink);
        let plot = plot.map(|path| {
            let trajectory = plot_samples.finish();
            plot_trajectory(self.model.as_ref(), &trajectory, path)
        });
        Ok(RunOutcome {
            solver: self.solver,
            rows,
            result,
            plot,
        })
    }
}

/// What a run produced.
#[derive(Debug)]
pub struct RunOutcome {
    pub solver: SolverKind,
    /// Data rows in the CSV file.
    pub rows: usize,
    /// The integration's summary, or where it failed.
    pub result: Result<RunSummary, SimulationError>,
    /// The plot's result, when one was asked for.
    pub plot: Option<Result<(), PlotError>>,
}
