//! The simulation driver: run a solver from `t0` to `t_end`, hand every sample to
//! a [`SampleSink`], stop early on events, and report failures with where they
//! happened.
//!
//! Guarantees:
//! - Fixed-step runs end at `t_end`.  Full steps of size `h` are labelled
//!   `t0 + k h` (no drift from accumulating `t += h`).  When `h` divides the span
//!   (to within `1e-9 h` plus round-off) the run is `n = round((t_end - t0) / h)`
//!   full steps, the last one labelled `t0 + n h`.  Otherwise the full steps
//!   that end before `t_end` are followed by one shortened step of size
//!   `t_end - t` labelled exactly `t_end` (a single step of the whole span when
//!   `h` exceeds it); [`RunSummary::shortened_last_step`] reports its size.
//! - The sink receives the initial state, then samples in increasing time, and
//!   always the final state.  When a run fails, every sample computed before the
//!   failure is already in the sink.
//! - Failures name the step number, its start time and size, and the last good
//!   state with its component names.

use crate::error::{NamedState, SimulationError, SinkError, StepError, StepFailure};
use crate::solver::{
    all_finite, BackwardEuler, Dopri5, Euler, FixedStepper, Rk4, SemiImplicitEuler, SolverKind,
    SolverOptions,
};
use crate::system::{Counted, OdeSystem};

/// Receives samples `(t, x)` as the run produces them.
pub trait SampleSink {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError>;
}

/// Keeps every sample in memory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    pub states: Vec<Vec<f64>>,
}

impl Trajectory {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn len(&self) -> usize {
        self.times.len()
    }
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
    /// The last sample.
    pub fn last(&self) -> Option<(f64, &[f64])> {
        Some((*self.times.last()?, self.states.last()?.as_slice()))
    }
    /// Time series of state component `i`.
    pub fn column(&self, i: usize) -> Vec<f64> {
        self.states.iter().map(|x| x[i]).collect()
    }
}

impl SampleSink for Trajectory {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        self.times.push(t);
        self.states.push(x.to_vec());
        Ok(())
    }
}

/// Keeps only the most recent sample (e.g. for optimizers that need the end state).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LastSample {
    pub t: f64,
    pub x: Vec<f64>,
    pub count: usize,
}

impl SampleSink for LastSample {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        self.t = t;
        self.x.clear();
        self.x.extend_from_slice(x);
        self.count += 1;
        Ok(())
    }
}

/// A closure as a sink.
pub struct FnSink<F>(pub F);

impl<F: FnMut(f64, &[f64]) -> Result<(), SinkError>> SampleSink for FnSink<F> {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        (self.0)(t, x)
    }
}

/// Sends every sample to two sinks (e.g. a CSV file and an in-memory trajectory).
pub struct Tee<'a>(pub &'a mut dyn SampleSink, pub &'a mut dyn SampleSink);

impl SampleSink for Tee<'_> {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        self.0.sample(t, x)?;
        self.1.sample(t, x)
    }
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// Reached `t_end`.
    EndTime,
    /// A stop event became true at the end of a step (or at the initial state).
    Event { name: String, t: f64 },
}

/// What a successful run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub solver: SolverKind,
    pub t_start: f64,
    pub t_final: f64,
    pub x_final: Vec<f64>,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (adaptive solvers).
    pub rejected_steps: usize,
    /// Right-hand side evaluations, including those for finite-difference Jacobians.
    pub rhs_evaluations: usize,
    /// Analytic Jacobian evaluations.
    pub jacobian_evaluations: usize,
    /// Finite-difference Jacobians (backward Euler on a system without a Jacobian).
    pub fd_jacobians: usize,
    /// Newton iterations (backward Euler).
    pub newton_iterations: usize,
    /// Samples handed to the sink.
    pub samples: usize,
    /// Smallest and largest accepted step (a shortened last step counts).
    pub min_step: f64,
    pub max_step: f64,
    /// Size of the last step taken (0 if no step was taken).
    pub last_step: f64,
    /// Fixed-step runs whose span is not a multiple of the step: the size of the
    /// final, shortened step that ended the run exactly at `t_end` (`None` when
    /// the step divides the span, when a stop event ended the run before that
    /// step, and for dopri5, which always lands its last step on `t_end`).
    pub shortened_last_step: Option<f64>,
    pub stop: StopReason,
}

/// Calls the progress hook when the fraction done has advanced by 1/1000.
struct Progress<'o> {
    hook: Option<&'o (dyn Fn(f64) + Send + Sync)>,
    t0: f64,
    span: f64,
    last: f64,
}

impl<'o> Progress<'o> {
    fn new(opts: &'o SolverOptions, t0: f64) -> Self {
        let p = Progress {
            hook: opts.progress.as_deref(),
            t0,
            span: opts.t_end - t0,
            last: 0.0,
        };
        if let Some(h) = p.hook {
            h(0.0);
        }
        p
    }
    fn update(&mut self, t: f64) {
        if let Some(h) = self.hook {
            let f = if self.span > 0.0 {
                ((t - self.t0) / self.span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            if f - self.last >= 1e-3 {
                self.last = f;
                h(f);
            }
        }
    }
    fn finish(&mut self, t: f64) {
        if let Some(h) = self.hook {
            let f = if self.span > 0.0 {
                ((t - self.t0) / self.span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            if f != self.last {
                h(f);
            }
        }
    }
}

/// State shared by the fixed-step and adaptive loops.
struct Run<'a> {
    solver: SolverKind,
    names: Vec<String>,
    opts: &'a SolverOptions,
    sink: &'a mut dyn SampleSink,
    samples: usize,
    last_sample_t: f64,
    min_step: f64,
    max_step: f64,
}

impl Run<'_> {
    fn emit(&mut self, t: f64, x: &[f64]) -> Result<(), SimulationError> {
        self.sink
            .sample(t, x)
            .map_err(|source| SimulationError::Sink { t, source })?;
        self.samples += 1;
        self.last_sample_t = t;
        Ok(())
    }

    /// First stop event that is true at `(t, x)`.
    fn event(&self, t: f64, x: &[f64]) -> Option<StopReason> {
        self.opts
            .stop_events
            .iter()
            .find(|e| (e.condition)(t, x))
            .map(|e| StopReason::Event {
                name: e.name.clone(),
                t,
            })
    }

    fn fail(&self, step: usize, t: f64, h: f64, x: &[f64], cause: StepFailure) -> SimulationError {
        SimulationError::Step(Box::new(StepError {
            solver: self.solver.name(),
            step,
            t,
            h,
            state: NamedState::new(&self.names, x),
            cause,
        }))
    }

    fn non_finite(&self, t_new: f64, x_new: &[f64]) -> StepFailure {
        StepFailure::NonFinite {
            t: t_new,
            state: NamedState::new(&self.names, x_new),
        }
    }

    /// The rules that hold only at accepted states ([`OdeSystem::check_accepted`]),
    /// at the state `x` that step `next_step` would start from: a failure is reported
    /// as that step's, as if its first evaluation had found it.
    fn check_accepted(
        &self,
        system: &dyn OdeSystem,
        next_step: usize,
        t: f64,
        h: f64,
        x: &[f64],
    ) -> Result<(), SimulationError> {
        system
            .check_accepted(t, x)
            .map_err(|e| self.fail(next_step, t, h, x, StepFailure::Model(e)))
    }

    fn record_step(&mut self, h: f64) {
        self.min_step = self.min_step.min(h);
        self.max_step = self.max_step.max(h);
    }
}

/// Statistics a loop returns to [`simulate`].
struct LoopEnd {
    t: f64,
    x: Vec<f64>,
    steps: usize,
    rejected: usize,
    /// Size of the last step taken (0 if none).
    last_step: f64,
    /// The shortened final step of a fixed-step run, if it was taken.
    shortened: Option<f64>,
    stop: StopReason,
}

/// Run `solver` on `system` from `(t0, x0)` to `opts.t_end`, sending samples to `sink`.
pub fn simulate(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
    sink: &mut dyn SampleSink,
) -> Result<RunSummary, SimulationError> {
    validate_options(system, solver, x0, t0, opts)?;
    let counted = Counted::new(system);
    let mut run = Run {
        solver,
        names: system.state_names(),
        opts,
        sink,
        samples: 0,
        last_sample_t: f64::NAN,
        min_step: f64::INFINITY,
        max_step: 0.0,
    };
    let mut progress = Progress::new(opts, t0);
    run.emit(t0, x0)?;

    let dim = system.dim();
    let (mut newton_iterations, mut fd_jacobians) = (0, 0);
    let end = if let Some(stop) = run.event(t0, x0) {
        LoopEnd {
            t: t0,
            x: x0.to_vec(),
            steps: 0,
            rejected: 0,
            last_step: 0.0,
            shortened: None,
            stop,
        }
    } else {
        run.check_accepted(&counted, 1, t0, opts.step, x0)?;
        match solver {
            SolverKind::Euler => run_fixed(
                &mut Euler::new(dim),
                &counted,
                &mut run,
                x0,
                t0,
                &mut progress,
            )?,
            SolverKind::SemiImplicitEuler => run_fixed(
                &mut SemiImplicitEuler::new(dim, system.n_coordinates(), system.n_speeds()),
                &counted,
                &mut run,
                x0,
                t0,
                &mut progress,
            )?,
            SolverKind::Rk4 => run_fixed(
                &mut Rk4::new(dim),
                &counted,
                &mut run,
                x0,
                t0,
                &mut progress,
            )?,
            SolverKind::BackwardEuler => {
                let mut be = BackwardEuler::new(dim, opts.max_newton_iter, opts.newton_tol);
                let end = run_fixed(&mut be, &counted, &mut run, x0, t0, &mut progress)?;
                newton_iterations = be.newton_iterations;
                fd_jacobians = be.fd_jacobians;
                end
            }
            SolverKind::Dopri5 => run_adaptive(&counted, &mut run, x0, t0, &mut progress)?,
        }
    };
    progress.finish(end.t);
    Ok(RunSummary {
        solver,
        t_start: t0,
        t_final: end.t,
        x_final: end.x,
        steps: end.steps,
        rejected_steps: end.rejected,
        rhs_evaluations: counted.rhs_calls(),
        jacobian_evaluations: counted.jacobian_calls(),
        fd_jacobians,
        newton_iterations,
        samples: run.samples,
        min_step: if end.steps > 0 { run.min_step } else { 0.0 },
        max_step: run.max_step,
        last_step: end.last_step,
        shortened_last_step: end.shortened,
        stop: end.stop,
    })
}

/// Reject options that would make a run meaningless before taking any step:
/// the checks [`simulate`] makes first, for callers that want to fail before
/// they create output files.
pub fn validate_options(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
) -> Result<(), SimulationError> {
    let bad = |m: String| Err(SimulationError::InvalidOptions(m));
    if x0.len() != system.dim() {
        return Err(SimulationError::StateLength {
            expected: system.dim(),
            got: x0.len(),
        });
    }
    if !all_finite(x0) {
        return Err(SimulationError::NonFiniteInitialState {
            state: NamedState::new(&system.state_names(), x0),
        });
    }
    if let Err(why) = system.check_manifold(x0) {
        return bad(format!("initial state: {why}"));
    }
    if !t0.is_finite() || !opts.t_end.is_finite() || opts.t_end < t0 {
        return bad(format!(
            "need finite t0 <= t_end, got t0 = {t0}, t_end = {}",
            opts.t_end
        ));
    }
    if let Some(dt) = opts.output_interval {
        if !(dt > 0.0 && dt.is_finite()) {
            return bad(format!("output interval must be positive, got {dt}"));
        }
    }
    if solver.is_adaptive() {
        if !opts.step.is_finite() {
            return bad(format!("initial step must be finite, got {}", opts.step));
        }
        if !(opts.atol >= 0.0 && opts.rtol >= 0.0 && opts.atol + opts.rtol > 0.0) {
            return bad(format!(
                "tolerances must be non-negative and not both zero, got atol = {}, rtol = {}",
                opts.atol, opts.rtol
            ));
        }
        let factors_ok = opts.safety > 0.0
            && opts.safety <= 1.0
            && opts.min_factor > 0.0
            && opts.min_factor < 1.0
            && opts.max_factor > 1.0;
        if !factors_ok {
            return bad(format!(
                "need 0 < safety <= 1, 0 < min_factor < 1 < max_factor, got {}, {}, {}",
                opts.safety, opts.min_factor, opts.max_factor
            ));
        }
        let bounds_ok = opts.h_min >= 0.0 && opts.h_max > 0.0 && opts.h_min <= opts.h_max;
        if !bounds_ok {
            return bad(format!(
                "need 0 <= h_min <= h_max, got {} and {}",
                opts.h_min, opts.h_max
            ));
        }
    } else if !(opts.step > 0.0 && opts.step.is_finite()) {
        return bad(format!("step must be positive, got {}", opts.step));
    }
    if solver == SolverKind::SemiImplicitEuler
        && system.n_coordinates() + system.n_speeds() > system.dim()
    {
        return bad(format!(
            "semi-implicit Euler needs 2 n_coordinates <= dim, got n = {}, dim = {}",
            system.n_coordinates(),
            system.dim()
        ));
    }
    let newton_ok = opts.max_newton_iter >= 1 && opts.newton_tol > 0.0;
    if solver == SolverKind::BackwardEuler && !newton_ok {
        return bad(format!(
            "backward Euler needs max_newton_iter >= 1 and newton_tol > 0, got {} and {}",
            opts.max_newton_iter, opts.newton_tol
        ));
    }
    Ok(())
}

/// The fixed-step grid from `t0` to `t_end`: the number of full steps of size
/// `h`, and the size of a final shortened step if `h` does not divide the span.
///
/// `h` divides the span when `t0 + n h` is within `1e-9 h` (plus the round-off
/// of computing it) of `t_end` for `n = round(span / h)`: then there is no
/// shortened step, so round-off never adds a sliver step.
pub fn fixed_grid(t0: f64, t_end: f64, h: f64) -> (usize, Option<f64>) {
    let span = t_end - t0;
    if span <= 0.0 {
        return (0, None);
    }
    let tol = 1e-9 * h + 4.0 * f64::EPSILON * (t0.abs() + t_end.abs());
    let n = (span / h).round();
    if n >= 1.0 && (t0 + n * h - t_end).abs() <= tol {
        return (n as usize, None);
    }
    // The full steps are those that end before t_end by more than `tol`; the
    // quotient's round-off can put the floor one off either way.
    let mut n = (span / h).floor();
    if n > 0.0 && t0 + n * h > t_end - tol {
        n -= 1.0;
    } else if t0 + (n + 1.0) * h <= t_end - tol {
        n += 1.0;
    }
    (n as usize, Some(t_end - (t0 + n * h)))
}

/// Fixed-step loop: full step `k` goes from `t0 + (k-1) h` to `t0 + k h`; a
/// shortened last step (see [`fixed_grid`]) ends exactly at `t_end`.
fn run_fixed(
    stepper: &mut dyn FixedStepper,
    system: &dyn OdeSystem,
    run: &mut Run<'_>,
    x0: &[f64],
    t0: f64,
    progress: &mut Progress<'_>,
) -> Result<LoopEnd, SimulationError> {
    let h = run.opts.step;
    let t_end = run.opts.t_end;
    let (n_full, shortened) = fixed_grid(t0, t_end, h);
    let n_steps = n_full + usize::from(shortened.is_some());
    let every = run
        .opts
        .output_interval
        .map_or(1, |dt| ((dt / h).round() as usize).max(1));
    let mut x = x0.to_vec();
    let mut x_new = x.clone();
    let mut t_now = t0;
    let mut last_step = 0.0;
    for k in 1..=n_steps {
        let t = t0 + (k - 1) as f64 * h;
        let (h_k, t_new) = match shortened {
            Some(h_last) if k > n_full => (h_last, t_end),
            _ => (h, t0 + k as f64 * h),
        };
        x_new.copy_from_slice(&x);
        if let Err(cause) = stepper.step(system, t, h_k, &mut x_new) {
            return Err(run.fail(k, t, h_k, &x, cause));
        }
        if !all_finite(&x_new) {
            let cause = run.non_finite(t_new, &x_new);
            return Err(run.fail(k, t, h_k, &x, cause));
        }
        system.project(&mut x_new);
        std::mem::swap(&mut x, &mut x_new);
        t_now = t_new;
        last_step = h_k;
        run.record_step(h_k);
        let stop = run.event(t_new, &x);
        if k % every == 0 || k == n_steps || stop.is_some() {
            run.emit(t_new, &x)?;
        }
        progress.update(t_new);
        if let Some(stop) = stop {
            return Ok(LoopEnd {
                t: t_new,
                x,
                steps: k,
                rejected: 0,
                last_step,
                shortened: shortened.filter(|_| k > n_full),
                stop,
            });
        }
        if k < n_steps {
            run.check_accepted(system, k + 1, t_new, h, &x)?;
        }
    }
    Ok(LoopEnd {
        t: t_now,
        x,
        steps: n_steps,
        rejected: 0,
        last_step,
        shortened,
        stop: StopReason::EndTime,
    })
}

/// Adaptive loop for dopri5.  Steps are clamped only to land on `t_end`; with an
/// output interval, samples on the grid `t0 + k dt` come from dense output.
fn run_adaptive(
    system: &dyn OdeSystem,
    run: &mut Run<'_>,
    x0: &[f64],
    t0: f64,
    progress: &mut Progress<'_>,
) -> Result<LoopEnd, SimulationError> {
    let opts = run.opts;
    let t_end = opts.t_end;
    let span = t_end - t0;
    let mut x = x0.to_vec();
    let mut x_prev = x.clone();
    let mut dense = vec![0.0; x.len()];
    let mut dp = Dopri5::new(x.len(), opts);
    let (mut steps, mut rejected) = (0usize, 0usize);
    let mut last_step = 0.0;
    if span == 0.0 {
        return Ok(LoopEnd {
            t: t0,
            x,
            steps,
            rejected,
            last_step,
            shortened: None,
            stop: StopReason::EndTime,
        });
    }
    let mut h = if opts.step > 0.0 {
        opts.step.min(span).min(opts.h_max)
    } else {
        dp.initial_step(system, t0, &x, span)
            .map_err(|c| run.fail(1, t0, 0.0, &x, c))?
    };
    // Output grid t0 + j dt, j = 1..=n_out (j = 0 was the initial sample).
    let grid = opts.output_interval.map(|dt| {
        let n_out = ((span / dt) * (1.0 + 1e-12)).floor() as usize;
        (dt, n_out)
    });
    let mut next_out = 1usize;
    let mut t = t0;
    while t < t_end {
        if steps + rejected >= opts.max_steps {
            let cause = StepFailure::TooManySteps {
                max_steps: opts.max_steps,
            };
            return Err(run.fail(steps + 1, t, h, &x, cause));
        }
        // Stretch or shrink the step to land exactly on t_end rather than leave a sliver.
        let remaining = t_end - t;
        let last = h * 1.01 >= remaining;
        let h_try = if last { remaining } else { h };
        x_prev.copy_from_slice(&x);
        let acc = dp
            .step(system, t, &mut x, h_try)
            .map_err(|c| run.fail(steps + 1, t, h_try, &x_prev, c))?;
        steps += 1;
        rejected += acc.rejected;
        let t_new = if last && acc.h == h_try {
            t_end
        } else {
            t + acc.h
        };
        if !all_finite(&x) {
            let cause = run.non_finite(t_new, &x);
            return Err(run.fail(steps, t, acc.h, &x_prev, cause));
        }
        // the next step starts from the projected state; its first stage stays the
        // FSAL derivative of the unprojected one: the accelerations do not depend on
        // a quaternion's length (the rotation is that of q / |q|), and the quaternion
        // rates differ by the drift, which is within the step's local error
        system.project(&mut x);
        run.record_step(acc.h);
        last_step = acc.h;
        h = acc.h_next;
        let stop = run.event(t_new, &x);
        match grid {
            None => run.emit(t_new, &x)?,
            Some((dt, n_out)) => {
                while next_out <= n_out {
                    let t_out = t0 + next_out as f64 * dt;
                    if (t_out - t_new).abs() <= 1e-9 * dt {
                        run.emit(t_out, &x)?;
                    } else if t_out < t_new {
                        dp.dense_output(t_out, &mut dense);
                        system.project(&mut dense);
                        run.emit(t_out, &dense)?;
                    } else {
                        break;
                    }
                    next_out += 1;
                }
                // The end of the run is always sampled.
                let at_end = t_new == t_end || stop.is_some();
                if at_end && (t_new - run.last_sample_t).abs() > 1e-9 * dt {
                    run.emit(t_new, &x)?;
                }
            }
        }
        progress.update(t_new);
        t = t_new;
        if let Some(stop) = stop {
            return Ok(LoopEnd {
                t,
                x,
                steps,
                rejected,
                last_step,
                shortened: None,
                stop,
            });
        }
        if t < t_end {
            run.check_accepted(system, steps + 1, t, h, &x)?;
        }
    }
    Ok(LoopEnd {
        t,
        x,
        steps,
        rejected,
        last_step,
        shortened: None,
        stop: StopReason::EndTime,
    })
}
