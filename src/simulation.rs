//! A simulation run as the command line describes it: a model by name, optional
//! solver, step, end time, output interval, parameters, initial values, and inputs
//! (constants or a table over time); the samples go to a CSV file (whole rows,
//! flushed as written) and optionally to a plot.

use crate::plot::{image_format, plot_trajectory, PlotError, PlotSamples};
use crate::runtime::{
    simulate, validate_options, BindOptions, CsvSink, Direction, InputTable, Inputs, Interpolation,
    Model, ModelSystem, ProgressHook, RunSummary, SimulationError, SinkError, SolverKind,
    SolverOptions, StopEvent, Tee, UnknownSolver,
};
use crate::setup::{apply_params, constant_inputs, initial_state, model_by_name, SetupError};
use std::fs::File;
use std::path::{Path, PathBuf};

/// At most this many samples are kept in memory for a plot.
pub const MAX_PLOT_POINTS: usize = 5000;

/// Default limit on the CSV a run may write, in megabytes (`--max-output-mb`).
pub const DEFAULT_MAX_OUTPUT_MB: f64 = 1024.0;

/// Characters a CSV value takes at most (shortest round-trip `f64`, sign, comma).
const BYTES_PER_VALUE: f64 = 25.0;

/// The stop events of a model's declared stop conditions (`stop { .. }`), located:
/// each ends a run where its value crosses from `< 0` to `>= 0`, found by root
/// finding on the solver's interpolant (a value already `>= 0` at the start stops
/// the run there).  The default for `simulate`.
pub fn stop_events(model: &dyn Model) -> Vec<StopEvent> {
    stop_value_events(model, Declared::Stops, |name, value| {
        StopEvent::located(name, Direction::Rising, move |_t: f64, x: &[f64]| {
            // a value the model cannot evaluate counts as not crossed
            value(x).unwrap_or(f64::NAN)
        })
    })
}

/// The same stop conditions with the chapter listings' sample-based rule: each
/// ends a run at the first sample (step end) where its value is `>= 0`, so the
/// event time is late by up to one step.  The chapter's experiments use it to
/// reproduce the listings' numbers.
pub fn stop_events_at_sample(model: &dyn Model) -> Vec<StopEvent> {
    stop_value_events(model, Declared::Stops, |name, value| {
        StopEvent::at_sample(name, move |_t: f64, x: &[f64]| {
            value(x).is_some_and(|v| v >= 0.0)
        })
    })
}

/// The model's declared events (`events { .. }`): each zero crossing, either way, is
/// located on the solver's interpolant and reported; the run goes on.
pub fn reported_events(model: &dyn Model) -> Vec<StopEvent> {
    stop_value_events(model, Declared::Events, |name, value| {
        StopEvent::reported(name, Direction::Either, move |_t: f64, x: &[f64]| {
            value(x).unwrap_or(f64::NAN)
        })
    })
}

/// Which of a model's declared conditions.
#[derive(Clone, Copy)]
enum Declared {
    Stops,
    Events,
}

/// One event per declared stop condition (or event), from a function of the state that
/// gives the condition's value (`None` when the model cannot evaluate it).
fn stop_value_events(
    model: &dyn Model,
    which: Declared,
    make: impl Fn(String, Box<dyn Fn(&[f64]) -> Option<f64> + Send + Sync>) -> StopEvent,
) -> Vec<StopEvent> {
    let names = match which {
        Declared::Stops => model.stop_names(),
        Declared::Events => model.event_names(),
    };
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
            let value = move |x: &[f64]| -> Option<f64> {
                // evaluated after every step: no allocation for the usual few conditions
                let mut small = [0.0f64; 8];
                let mut large = Vec::new();
                let v: &mut [f64] = if count <= small.len() {
                    &mut small[..count]
                } else {
                    large.resize(count, 0.0);
                    &mut large
                };
                match which {
                    Declared::Stops => m.stop_values(x, v),
                    Declared::Events => m.event_values(x, v),
                }
                .ok()
                .map(|()| v[i])
            };
            make(name, Box::new(value))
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
    /// write every k-th step of a fixed-step run (`--every`)
    pub every: Option<usize>,
    /// write samples this far apart in time (`--dt-out`; dense output for dopri5)
    pub dt_out: Option<f64>,
    /// refuse a run whose CSV would be larger (`--max-output-mb`)
    pub max_output_mb: Option<f64>,
    /// an input table over time (CSV, `.sto`, `.mot`), and how to interpolate it
    pub input_table: Option<PathBuf>,
    pub interpolation: Option<String>,
    /// start each muscle in static equilibrium (`--equilibrate`, OpenSim's
    /// `equilibrateMuscles`), at the constant inputs
    pub equilibrate: bool,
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
    /// the bound input table, when the inputs come from one
    pub table: Option<crate::runtime::BoundTable>,
    /// rows the CSV will have (an estimate for dopri5 without `--dt-out`: `None`)
    pub expected_rows: Option<usize>,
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
            "{name} must be a positive number, got {}",
            crate::number::number(v)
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
        let mut x0 = initial_state(
            model.as_ref(),
            request.init.iter().map(|(k, v)| (k.as_str(), *v)),
        )?;
        let inputs = constant_inputs(
            model.as_ref(),
            request.inputs.iter().map(|(k, v)| (k.as_str(), *v)),
        )?;
        if request.equilibrate {
            model
                .equilibrate_muscles(0.0, &mut x0, &inputs)
                .map_err(|e| RunError::Option(format!("cannot equilibrate the muscles: {e}")))?;
        }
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
            if !solver.is_adaptive() {
                return Err(RunError::Option(format!(
                    "--atol/--rtol only apply to the adaptive solvers (dopri5, radau5, bdf), not {solver}"
                )));
            }
            let check = |name: &str, v: f64| {
                if v >= 0.0 && v.is_finite() {
                    Ok(v)
                } else {
                    Err(RunError::Option(format!(
                        "{name} must be a non-negative number, got {}",
                        crate::number::number(v)
                    )))
                }
            };
            options.atol = check("--atol", request.atol.unwrap_or(options.atol))?;
            options.rtol = check("--rtol", request.rtol.unwrap_or(options.rtol))?;
        }
        let fixed_steps = fixed_step_count(t_end, step);
        if !solver.is_adaptive() && fixed_steps as f64 > 1e10 {
            return Err(RunError::Option(format!(
                "t_end / h = {} / {} = {} steps is too many; use a larger --h",
                crate::number::number(t_end),
                crate::number::number(step),
                crate::number::rounded(t_end / step, 3)
            )));
        }
        // --- what is written: every step, every k-th, or on a time grid
        let expected_rows = match (request.every, request.dt_out) {
            (Some(_), Some(_)) => {
                return Err(RunError::Option(
                    "give --every or --dt-out, not both".into(),
                ))
            }
            (Some(0), _) => return Err(RunError::Option("--every must be at least 1".into())),
            (Some(k), None) => {
                if solver.is_adaptive() {
                    return Err(RunError::Option(format!(
                        "--every counts fixed steps; {solver} chooses its own: use --dt-out"
                    )));
                }
                options.output_interval = Some(k as f64 * step);
                Some(fixed_steps.div_ceil(k) + 1)
            }
            (None, Some(dt)) => {
                let dt = positive("--dt-out", dt)?;
                if !solver.is_adaptive() && ((dt / step).round() * step - dt).abs() > 1e-9 * dt {
                    return Err(RunError::Option(format!(
                        "--dt-out {} is not a multiple of the step {} of the fixed-step solver {solver}; use a multiple of it",
                        crate::number::number(dt),
                        crate::number::number(step)
                    )));
                }
                options.output_interval = Some(dt);
                Some((t_end / dt).floor() as usize + 2)
            }
            (None, None) => (!solver.is_adaptive()).then_some(fixed_steps + 1),
        };
        // --- inputs from a table over time
        let table = match &request.input_table {
            None => {
                if request.interpolation.is_some() {
                    return Err(RunError::Option(
                        "--interpolation applies to an input table (--inputs FILE)".into(),
                    ));
                }
                None
            }
            Some(path) => {
                if !request.inputs.is_empty() {
                    return Err(RunError::Option(
                        "give inputs either as --input NAME=VALUE or as a table (--inputs FILE), not both".into(),
                    ));
                }
                let interpolation = match request.interpolation.as_deref() {
                    None => Interpolation::Linear,
                    Some(name) => Interpolation::from_name(name).ok_or_else(|| {
                        RunError::Option(format!(
                            "unknown interpolation `{name}`; use linear or cubic"
                        ))
                    })?,
                };
                let t = InputTable::from_path(path).map_err(|e| RunError::Option(e.to_string()))?;
                let (first, last) = t.range();
                if first > 0.0 || last < t_end {
                    return Err(RunError::Option(format!(
                        "the input table `{}` covers t = {first} to {last} s, the run 0 to {t_end} s: extend the table or shorten the run with --t-end",
                        path.display()
                    )));
                }
                let bound = t
                    .bind(&model.input_names(), BindOptions::new(interpolation))
                    .map_err(|e| RunError::Option(e.to_string()))?;
                Some(bound)
            }
        };
        // the model's declared stop conditions (full extension, landing, ...)
        options.events = stop_events(model.as_ref());
        // and its declared events, reported as they happen (contact onset, ...)
        options.events.extend(reported_events(model.as_ref()));
        let prepared = PreparedRun {
            model,
            solver,
            options,
            x0,
            inputs,
            table,
            expected_rows,
        };
        // every option the solver checks, before any file is created
        let system = prepared.system()?;
        validate_options(&system, solver, &prepared.x0, 0.0, &prepared.options)
            .map_err(|e| RunError::Option(e.to_string()))?;
        drop(system);
        let limit = request.max_output_mb.unwrap_or(DEFAULT_MAX_OUTPUT_MB);
        if !(limit > 0.0) {
            return Err(RunError::Option(format!(
                "--max-output-mb must be positive, got {limit}"
            )));
        }
        if let Some(rows) = prepared.expected_rows {
            let outputs = prepared.model.output_names();
            let work = crate::runtime::work::Work::new(&prepared.model.muscle_names(), &outputs);
            let columns = 1 + prepared.model.n_states() + outputs.len() + work.names().len();
            let mb = rows as f64 * columns as f64 * BYTES_PER_VALUE / 1e6;
            if mb > limit {
                return Err(RunError::Option(format!(
                    "the CSV would have {rows} rows of {columns} columns (up to {mb:.0} MB), more than --max-output-mb {limit}: write fewer samples with --every K or --dt-out DT, or raise the limit"
                )));
            }
        }
        Ok(prepared)
    }

    /// The model bound to its inputs.
    pub fn system(&self) -> Result<ModelSystem<'_>, RunError> {
        let inputs = match &self.table {
            Some(t) => Inputs::Table(t.clone()),
            None => Inputs::Constant(self.inputs.clone()),
        };
        ModelSystem::new(self.model.as_ref(), inputs).map_err(|cause| {
            RunError::Setup(SetupError::Model {
                model: self.model.name().to_string(),
                cause,
            })
        })
    }

    /// Number of steps of a fixed-step run (`None` for dopri5, which chooses its steps).
    pub fn fixed_steps(&self) -> Option<usize> {
        (!self.solver.is_adaptive())
            .then(|| fixed_step_count(self.options.t_end, self.options.step))
    }

    /// Run, writing every sample to the CSV file at `csv` (when given) and keeping
    /// samples for a plot at `plot`.  Returns an error only when the run could not
    /// start; a failing integration is reported in [`RunOutcome::result`] after the CSV
    /// holds every sample computed before the failure (and the plot, if asked for,
    /// shows them).
    pub fn run(
        mut self,
        csv: Option<&Path>,
        plot: Option<&Path>,
        progress: Option<ProgressHook>,
    ) -> Result<RunOutcome, RunError> {
        if csv.is_none() && plot.is_none() {
            return Err(RunError::Option(
                "nothing to write: give --out FILE.csv, --plot FILE.png, or both".into(),
            ));
        }
        if let Some(path) = plot {
            image_format(path)?;
        }
        self.options.progress = progress;
        let system = self.system()?;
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
        let mut sink = match csv {
            Some(path) => Some(
                CsvSink::for_model_whole_rows(create(path)?, &system).map_err(|cause| {
                    RunError::Sink {
                        path: path.to_path_buf(),
                        cause,
                    }
                })?,
            ),
            None => None,
        };
        // Long runs are thinned out for the plot; dopri5 without an output grid
        // samples only its accepted steps, which are few: keep them all.
        let mut plot_samples = match self.expected_rows {
            Some(n) => PlotSamples::for_expected(n, MAX_PLOT_POINTS),
            None => PlotSamples::every(1),
        };
        let (x0, solver) = (self.x0.clone(), self.solver);
        let result = match (&mut sink, plot.is_some()) {
            (Some(sink), true) => {
                let mut tee = Tee(sink, &mut plot_samples);
                simulate(&system, solver, &x0, 0.0, &self.options, &mut tee)
            }
            (Some(sink), false) => simulate(&system, solver, &x0, 0.0, &self.options, sink),
            (None, _) => simulate(&system, solver, &x0, 0.0, &self.options, &mut plot_samples),
        };
        let rows = sink.as_ref().map_or(0, |s| s.rows());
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

/// Steps of a fixed-step run to `t_end` with step `h`: full steps, and a shortened
/// last one when `h` does not divide the span (the runtime's rule).
pub fn fixed_step_count(t_end: f64, h: f64) -> usize {
    let (full, shortened) = crate::runtime::fixed_grid(0.0, t_end, h);
    full + usize::from(shortened.is_some())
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
