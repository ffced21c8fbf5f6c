//! `biomotion simulate MODEL [--out FILE.csv] [--plot FILE.png] ...`

use anyhow::{bail, Context, Result};
use biomotion::runtime::{ProgressHook, RunSummary, StopReason};
use biomotion::simulation::{PreparedRun, RunRequest};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Runs with more steps than this show a progress bar from the start; shorter
/// ones only once they have taken longer than [`SLOW_AFTER`].
const PROGRESS_STEPS: usize = 20_000;
const SLOW_AFTER: Duration = Duration::from_secs(1);

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// Solver: euler, semi-implicit-euler, rk4, dopri5, backward-euler, radau5, bdf (default: the model's).
    #[arg(long)]
    pub solver: Option<String>,
    /// Step in seconds (initial step for dopri5, radau5 and bdf; default: the model's).
    #[arg(long = "h", value_name = "STEP")]
    pub h: Option<f64>,
    /// End time in seconds (default: the model's).
    #[arg(long, value_name = "T")]
    pub t_end: Option<f64>,
    /// Set a parameter, e.g. `--set m2=2.0` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub set: Vec<(String, f64)>,
    /// Set an initial state entry, e.g. `--init phi1=0.5 --init phi1_dot=2` (repeatable).
    #[arg(long, value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub init: Vec<(String, f64)>,
    /// Set a constant input, e.g. `--input M_elbow=1.5` (repeatable; others are 0).
    #[arg(long, value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub input: Vec<(String, f64)>,
    /// Inputs over time from a table: CSV with a `t` or `time` column, or OpenSim
    /// `.sto`/`.mot`; columns named after the model's inputs (others are 0).
    #[arg(long = "inputs", value_name = "FILE")]
    pub inputs: Option<PathBuf>,
    /// Interpolation of the input table: linear (default) or cubic (natural spline).
    #[arg(long, value_name = "KIND")]
    pub interpolation: Option<String>,
    /// CSV output file: t, coordinates, speeds (NAME_dot, or a ball or free joint's declared names), outputs, then each muscle's work so far (trapezoidal over the samples); SI units.
    #[arg(long, value_name = "FILE.csv", required_unless_present = "plot")]
    pub out: Option<PathBuf>,
    /// Write every K-th step of a fixed-step run.
    #[arg(long, value_name = "K")]
    pub every: Option<usize>,
    /// Write samples DT seconds apart (dopri5: interpolated by its dense output).
    #[arg(long, value_name = "DT")]
    pub dt_out: Option<f64>,
    /// Refuse a run whose CSV would be larger than this many megabytes.
    #[arg(long, value_name = "MB")]
    pub max_output_mb: Option<f64>,
    /// Also plot the coordinates against time (PNG, or SVG for a `.svg` name).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Absolute tolerance (the adaptive solvers: dopri5, radau5, bdf).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Relative tolerance (the adaptive solvers: dopri5, radau5, bdf).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Start every muscle in static equilibrium at its initial length and activation
    /// (OpenSim's equilibrateMuscles), replacing the declared CE lengths.
    #[arg(long)]
    pub equilibrate: bool,
}

/// A progress bar on stderr (hidden when stderr is not a terminal), shown from the
/// start for long runs and after [`SLOW_AFTER`] for the others.
fn progress_bar(steps: Option<usize>) -> (ProgressBar, ProgressHook) {
    let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
    let style = ProgressStyle::with_template(
        "{spinner} simulating [{bar:40}] {percent:>3}% ({elapsed} elapsed, about {eta} left)",
    )
    .map(|s| s.progress_chars("=> "))
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    let shown = Arc::new(AtomicBool::new(false));
    if steps.is_some_and(|n| n > PROGRESS_STEPS) {
        bar.set_draw_target(ProgressDrawTarget::stderr());
        shown.store(true, Ordering::Relaxed);
    }
    let start = Instant::now();
    let hook_bar = bar.clone();
    let hook: ProgressHook = Arc::new(move |fraction: f64| {
        if !shown.load(Ordering::Relaxed) && start.elapsed() > SLOW_AFTER {
            hook_bar.set_draw_target(ProgressDrawTarget::stderr());
            shown.store(true, Ordering::Relaxed);
        }
        hook_bar.set_position((fraction * 1000.0).round() as u64);
    });
    (bar, hook)
}

fn rows(n: usize) -> String {
    if n == 1 {
        "1 row".to_string()
    } else {
        format!("{n} rows")
    }
}

/// The solver statistics line of a run's summary.
fn statistics(s: &RunSummary) -> String {
    format!(
        "solver statistics: {} steps, {} rejected, {} right-hand sides, {} analytic and {} finite-difference Jacobians, {} factorizations, {} Newton iterations",
        s.steps,
        s.rejected_steps,
        s.rhs_evaluations,
        s.jacobian_evaluations,
        s.fd_jacobians,
        s.factorizations,
        s.newton_iterations
    )
}

pub fn run(a: Args) -> Result<()> {
    let inputs: Vec<(&str, &std::path::Path)> =
        a.inputs.iter().map(|p| ("--inputs", p.as_path())).collect();
    let outputs: Vec<(&str, &std::path::Path)> = [("--out", &a.out), ("--plot", &a.plot)]
        .into_iter()
        .filter_map(|(f, p)| Some((f, p.as_deref()?)))
        .collect();
    super::paths::distinct(&inputs, &outputs)?;
    let request = RunRequest {
        model: a.model.clone(),
        solver: a.solver,
        step: a.h,
        t_end: a.t_end,
        params: a.set,
        init: a.init,
        inputs: a.input,
        atol: a.atol,
        rtol: a.rtol,
        every: a.every,
        dt_out: a.dt_out,
        max_output_mb: a.max_output_mb,
        input_table: a.inputs.clone(),
        interpolation: a.interpolation.clone(),
        equilibrate: a.equilibrate,
    };
    let prepared = PreparedRun::new(&request).context("cannot set up the simulation")?;
    let (bar, hook) = progress_bar(prepared.fixed_steps());
    let outcome = prepared
        .run(a.out.as_deref(), a.plot.as_deref(), Some(hook))
        .with_context(|| format!("cannot simulate `{}`", a.model))?;
    bar.finish_and_clear();

    let written = match &a.out {
        Some(path) => format!("{} written to {}", rows(outcome.rows), path.display()),
        None => "no CSV asked for".to_string(),
    };
    if let (Some(path), Some(Err(e))) = (&a.plot, &outcome.plot) {
        eprintln!("error: plotting to `{}` failed: {e}", path.display());
    }
    match &outcome.result {
        Ok(summary) => {
            let stop = match &summary.stop {
                StopReason::EndTime => String::new(),
                StopReason::Event { name, t } => format!(", stopped by `{name}` at t = {t}"),
            };
            let last = match summary.shortened_last_step {
                Some(h) => format!(" (the last shortened to {h:.6} s to end at t_end)"),
                None => String::new(),
            };
            println!(
                "{}: {} from t = {} to {} s in {} step{}{last}{stop}; {written}",
                a.model,
                outcome.solver,
                summary.t_start,
                summary.t_final,
                summary.steps,
                if summary.steps == 1 { "" } else { "s" },
            );
            println!("{}", statistics(summary));
            for e in &summary.events {
                println!("event `{}` ({}) at t = {}", e.name, e.crossing, e.t);
            }
            if let Some(path) = &a.plot {
                if let Some(Ok(())) = outcome.plot {
                    println!("plot written to {}", path.display());
                }
            }
        }
        Err(e) => {
            let plotted = match (&a.plot, &outcome.plot) {
                (Some(p), Some(Ok(()))) => format!(", plotted to {}", p.display()),
                _ => String::new(),
            };
            let kept = match &a.out {
                Some(path) => format!(
                    "{} up to the failure {} in {}",
                    rows(outcome.rows),
                    if outcome.rows == 1 { "is" } else { "are" },
                    path.display()
                ),
                None => "no CSV asked for".to_string(),
            };
            bail!("simulation of `{}` failed: {e}\n({kept}{plotted})", a.model,);
        }
    }
    if matches!(outcome.plot, Some(Err(_))) {
        bail!("the plot could not be written (the CSV is complete)");
    }
    Ok(())
}
