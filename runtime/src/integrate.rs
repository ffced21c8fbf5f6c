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
//! - With an output interval the samples are at `t0 + k dt` whatever the steps:
//!   a fixed-step run whose step divides `dt` samples its own step states, other
//!   fixed-step runs interpolate inside the steps (cubic Hermite), adaptive runs
//!   use the method's dense output.
//! - Events ([`crate::events`]): a located stop event ends the run at the crossing
//!   of its function on the solver's interpolant (root-found to about `1e-12`
//!   relative in time), whose interpolated state is the last sample and the
//!   summary's `x_final`; a sample-based one at the first step end where it
//!   holds; non-terminal events are listed in [`RunSummary::events`].  Of several
//!   in one step, the earliest wins.
//! - Every run reports its solver statistics in [`RunSummary`]: steps, rejected
//!   steps, right-hand sides, Jacobians, factorisations, Newton iterations.
//! - Failures name the step number, its start time and size, and the last good
//!   state with its component names.

use crate::error::{NamedState, SimulationError, SinkError, StepError, StepFailure};
use crate::events::{locate_crossing, Crossing, Hermite, ReportedEvent, StopEvent, StopRule};
use crate::solver::{
    all_finite, check_derivative, AdaptiveStepper, BackwardEuler, Bdf, Dopri5, Euler, FixedStepper,
    ImplicitStats, Radau5, Rk4, SemiImplicitEuler, SolverKind, SolverOptions,
};
use crate::system::{Counted, OdeSystem};

/// Receives samples `(t, x)` as the run produces them.
pub trait SampleSink {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError>;
    /// Push out what the sink holds back (a file sink writes its rows in blocks);
    /// [`simulate`] calls it when a run ends, failed or not, so that the samples
    /// before a failure are in the file when the error is reported.
    fn flush(&mut self) -> Result<(), SinkError> {
        Ok(())
    }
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
    fn flush(&mut self) -> Result<(), SinkError> {
        let first = self.0.flush();
        self.1.flush()?;
        first
    }
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// Reached `t_end`.
    EndTime,
    /// A stop event ended the run at `t`: the located time of a located event,
    /// the first sample where a sample-based condition held, or the initial time
    /// when the condition already held there.
    Event { name: String, t: f64 },
}

/// What a successful run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    pub solver: SolverKind,
    pub t_start: f64,
    /// The time of the last sample: `t_end`, or the time of the stop event.
    pub t_final: f64,
    /// The last sample's state (at a located stop event, the interpolated state there).
    pub x_final: Vec<f64>,
    /// Accepted steps (a step in which a located stop event ended the run counts).
    pub steps: usize,
    /// Rejected step attempts (adaptive solvers).
    pub rejected_steps: usize,
    /// Right-hand side evaluations, including those for finite-difference Jacobians
    /// and the one or two of each fixed-step interpolant (steps where an event's
    /// function changed sign, or an output time fell inside the step).
    pub rhs_evaluations: usize,
    /// Analytic Jacobian evaluations.
    pub jacobian_evaluations: usize,
    /// Finite-difference Jacobians (implicit methods on a system without a Jacobian).
    pub fd_jacobians: usize,
    /// Newton iterations (implicit methods).
    pub newton_iterations: usize,
    /// LU factorisations of Newton matrices (implicit methods).
    pub factorizations: usize,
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
    /// The non-terminal (reported) events the run passed, in time order.
    pub events: Vec<ReportedEvent>,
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

/// The events of a run: each located event's `g` at the current state, and the
/// non-terminal crossings found so far.
struct Events<'a> {
    list: &'a [StopEvent],
    /// `g` at the state the next step starts from (NaN for sample-based events).
    g: Vec<f64>,
    /// `g` at the end of the step just taken.
    g_new: Vec<f64>,
    reported: Vec<ReportedEvent>,
    span: f64,
}

impl<'a> Events<'a> {
    fn new(list: &'a [StopEvent], span: f64) -> Self {
        Events {
            list,
            g: vec![f64::NAN; list.len()],
            g_new: vec![f64::NAN; list.len()],
            reported: Vec::new(),
            span,
        }
    }

    fn eval_into(list: &[StopEvent], t: f64, x: &[f64], out: &mut [f64]) {
        for (e, v) in list.iter().zip(out.iter_mut()) {
            if let StopRule::Located { g, .. } = &e.rule {
                *v = g(t, x);
            }
        }
    }

    /// At the initial state: the first stop event that already holds there.
    fn start(&mut self, t0: f64, x0: &[f64]) -> Option<StopReason> {
        Self::eval_into(self.list, t0, x0, &mut self.g);
        self.list
            .iter()
            .zip(&self.g)
            .find(|(e, g)| match &e.rule {
                StopRule::AtSample(condition) => condition(t0, x0),
                StopRule::Located {
                    direction,
                    terminal,
                    ..
                } => *terminal && direction.holds_at_start(**g),
            })
            .map(|(e, _)| StopReason::Event {
                name: e.name.clone(),
                t: t0,
            })
    }

    /// At the end `(t1, x1)` of a step: evaluate every located `g`; whether one
    /// changed sign in its direction (so the step's interpolant is needed) or a
    /// sample-based condition holds.
    fn step_end(&mut self, t1: f64, x1: &[f64]) -> (bool, bool) {
        Self::eval_into(self.list, t1, x1, &mut self.g_new);
        let mut crossed = false;
        let mut at_sample = false;
        for (i, e) in self.list.iter().enumerate() {
            match &e.rule {
                StopRule::AtSample(condition) => at_sample |= condition(t1, x1),
                StopRule::Located { direction, .. } => {
                    crossed |= direction.crossing(self.g[i], self.g_new[i]).is_some()
                }
            }
        }
        (crossed, at_sample)
    }

    /// The events of the step `[t0, t1]` ending at `x1`: each located crossing by
    /// root finding on `interp` (the solver's interpolant, projected), and the
    /// sample-based conditions at `t1`.  The earliest terminal one (the first
    /// declared on a tie) ends the run: its time and state are returned (the
    /// state in `x_event`).  Non-terminal crossings up to that time are reported.
    fn locate(
        &mut self,
        t0: f64,
        t1: f64,
        x1: &[f64],
        interp: &mut dyn FnMut(f64, &mut [f64]),
        x_event: &mut [f64],
    ) -> Option<(f64, StopReason)> {
        let tol = crate::events::time_tolerance(t0, t1, self.span);
        let mut found: Vec<(f64, usize, Option<Crossing>)> = Vec::new();
        for (i, e) in self.list.iter().enumerate() {
            match &e.rule {
                StopRule::AtSample(condition) => {
                    if condition(t1, x1) {
                        found.push((t1, i, None));
                    }
                }
                StopRule::Located { g, direction, .. } => {
                    let Some(crossing) = direction.crossing(self.g[i], self.g_new[i]) else {
                        continue;
                    };
                    // reduce a falling crossing to a rising one of -g
                    let s = if crossing == Crossing::Rising {
                        1.0
                    } else {
                        -1.0
                    };
                    let (t, _) =
                        locate_crossing(t0, s * self.g[i], t1, s * self.g_new[i], tol, |t| {
                            interp(t, x_event);
                            s * g(t, x_event)
                        });
                    found.push((t, i, Some(crossing)));
                }
            }
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let terminal = found
            .iter()
            .find(|(_, i, _)| self.list[*i].is_terminal())
            .copied();
        let until = terminal.map_or(f64::INFINITY, |(t, _, _)| t);
        for &(t, i, crossing) in &found {
            if let (Some(crossing), false) = (crossing, self.list[i].is_terminal()) {
                if t <= until {
                    self.reported.push(ReportedEvent {
                        name: self.list[i].name.clone(),
                        t,
                        crossing,
                    });
                }
            }
        }
        let (t, i, _) = terminal?;
        interp(t, x_event);
        Some((
            t,
            StopReason::Event {
                name: self.list[i].name.clone(),
                t,
            },
        ))
    }

    /// The step is done: its end state is where the next one starts.
    fn advance(&mut self) {
        std::mem::swap(&mut self.g, &mut self.g_new);
    }
}

/// Output times `t0 + j dt`, `j = 1..=n_out` (`j = 0` is the initial sample).
struct OutputGrid {
    t0: f64,
    dt: f64,
    n_out: usize,
    next: usize,
}

impl OutputGrid {
    fn new(t0: f64, span: f64, dt: f64) -> Self {
        OutputGrid {
            t0,
            dt,
            n_out: ((span / dt) * (1.0 + 1e-12)).floor() as usize,
            next: 1,
        }
    }

    fn next_time(&self) -> Option<f64> {
        (self.next <= self.n_out).then_some(self.t0 + self.next as f64 * self.dt)
    }

    /// Whether an output time falls inside a step ending at `t1` (not at its end).
    fn inside(&self, t1: f64) -> bool {
        self.next_time().is_some_and(|t| t < t1 - 1e-9 * self.dt)
    }

    /// Emit the output times up to a step's end `(t1, x1)`: inside the step from
    /// `interp`, and a time within `1e-9 dt` of `t1` with `x1` (labelled with the
    /// output time).  With `before_event`, only the times more than `1e-9 dt`
    /// before `t1`: the event's own sample follows.
    fn emit_through(
        &mut self,
        run: &mut Run<'_>,
        t1: f64,
        x1: &[f64],
        before_event: bool,
        interp: &mut dyn FnMut(f64, &mut [f64]),
        buf: &mut [f64],
    ) -> Result<(), SimulationError> {
        while let Some(t_out) = self.next_time() {
            if t_out < t1 - 1e-9 * self.dt {
                interp(t_out, buf);
                run.emit(t_out, buf)?;
            } else if !before_event && (t_out - t1).abs() <= 1e-9 * self.dt {
                run.emit(t_out, x1)?;
            } else {
                break;
            }
            self.next += 1;
        }
        Ok(())
    }

    /// The grid's samples through a step ending at `(t1, x1)` ([`Grid::emit_through`]),
    /// and `(t1, x1)` itself `at_end` of the run, which is always sampled.
    #[allow(clippy::too_many_arguments)]
    fn emit_step(
        &mut self,
        run: &mut Run<'_>,
        t1: f64,
        x1: &[f64],
        before_event: bool,
        at_end: bool,
        interp: &mut dyn FnMut(f64, &mut [f64]),
        buf: &mut [f64],
    ) -> Result<(), SimulationError> {
        self.emit_through(run, t1, x1, before_event, interp, buf)?;
        if at_end && (before_event || (t1 - run.last_sample_t).abs() > 1e-9 * self.dt) {
            run.emit(t1, x1)?;
        }
        Ok(())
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
    events: Events<'a>,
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

    /// A sample the sink refused at the step's end `(t, x)`: where the rules of accepted
    /// states apply there (`check`) their failure comes first (a muscle's output is NaN
    /// where the listing's rule aborts, and the rule is the cause).
    #[allow(clippy::too_many_arguments)]
    fn refused_sample(
        &self,
        system: &dyn OdeSystem,
        refused: SimulationError,
        check: bool,
        next_step: usize,
        t: f64,
        h: f64,
        x: &[f64],
    ) -> SimulationError {
        match check.then(|| self.check_accepted(system, next_step, t, h, x)) {
            Some(Err(rule)) => rule,
            _ => refused,
        }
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
    implicit: ImplicitStats,
    stop: StopReason,
}

impl LoopEnd {
    /// A run that took no step.
    fn at_start(t0: f64, x0: &[f64], stop: StopReason) -> Self {
        LoopEnd {
            t: t0,
            x: x0.to_vec(),
            steps: 0,
            rejected: 0,
            last_step: 0.0,
            shortened: None,
            implicit: ImplicitStats::default(),
            stop,
        }
    }
}

/// Run `solver` on `system` from `(t0, x0)` to `opts.t_end`, sending samples to `sink`.
///
/// Events ([`SolverOptions::events`]) are checked at the initial state (a stop
/// event that holds there ends the run at `t0`) and at every step end; a located
/// one's crossing is found on the solver's interpolant (see [`crate::events`]).
pub fn simulate(
    system: &dyn OdeSystem,
    solver: SolverKind,
    x0: &[f64],
    t0: f64,
    opts: &SolverOptions,
    sink: &mut dyn SampleSink,
) -> Result<RunSummary, SimulationError> {
    let result = simulate_unflushed(system, solver, x0, t0, opts, &mut *sink);
    let flushed = sink.flush();
    match (result, flushed) {
        (Ok(summary), Err(source)) => Err(SimulationError::Sink {
            t: summary.t_final,
            source,
        }),
        // a failed run's own error comes first
        (result, _) => result,
    }
}

fn simulate_unflushed(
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
        events: Events::new(&opts.events, opts.t_end - t0),
    };
    let mut progress = Progress::new(opts, t0);
    run.emit(t0, x0)?;

    let dim = system.dim();
    let end = if let Some(stop) = run.events.start(t0, x0) {
        LoopEnd::at_start(t0, x0, stop)
    } else {
        run.check_accepted(&counted, 1, t0, opts.step, x0)?;
        let (run, p) = (&mut run, &mut progress);
        match solver {
            SolverKind::Euler => run_fixed(&mut Euler::new(dim), &counted, run, x0, t0, p)?,
            SolverKind::SemiImplicitEuler => {
                let (nq, nv) = (system.n_coordinates(), system.n_speeds());
                let mut s = SemiImplicitEuler::new(dim, nq, nv);
                run_fixed(&mut s, &counted, run, x0, t0, p)?
            }
            SolverKind::Rk4 => run_fixed(&mut Rk4::new(dim), &counted, run, x0, t0, p)?,
            SolverKind::BackwardEuler => {
                let mut be = BackwardEuler::new(dim, opts.max_newton_iter, opts.newton_tol);
                run_fixed(&mut be, &counted, run, x0, t0, p)?
            }
            SolverKind::Dopri5 => {
                run_adaptive(&mut Dopri5::new(dim, opts), &counted, run, x0, t0, p)?
            }
            SolverKind::Radau5 => {
                run_adaptive(&mut Radau5::new(dim, opts), &counted, run, x0, t0, p)?
            }
            SolverKind::Bdf => run_adaptive(&mut Bdf::new(dim, opts), &counted, run, x0, t0, p)?,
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
        fd_jacobians: end.implicit.fd_jacobians,
        newton_iterations: end.implicit.newton_iterations,
        factorizations: end.implicit.factorizations,
        samples: run.samples,
        min_step: if end.steps > 0 { run.min_step } else { 0.0 },
        max_step: run.max_step,
        last_step: end.last_step,
        shortened_last_step: end.shortened,
        events: std::mem::take(&mut run.events.reported),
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
        return Err(SimulationError::InitialState(why));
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

/// How a fixed-step run samples: every `k`-th step, or at output times.
enum FixedOutput {
    Every(usize),
    Grid(OutputGrid),
}

/// Fixed-step loop: full step `k` goes from `t0 + (k-1) h` to `t0 + k h`; a
/// shortened last step (see [`fixed_grid`]) ends exactly at `t_end`.
///
/// The step's interpolant (cubic Hermite of the ends' states and derivatives) is
/// built only for steps where a located event's function changed sign or an output
/// time falls inside: `f(t1, x1)` is one right-hand side, `f(t0, x0)` comes from
/// the method when it evaluated it (Euler, semi-implicit Euler, RK4), from the
/// previous step's interpolant, or is one more.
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
    let mut output = match run.opts.output_interval {
        None => FixedOutput::Every(1),
        Some(dt) => {
            let k = (dt / h).round();
            if k >= 1.0 && (k * h - dt).abs() <= 1e-9 * dt {
                FixedOutput::Every(k as usize)
            } else {
                FixedOutput::Grid(OutputGrid::new(t0, t_end - t0, dt))
            }
        }
    };
    let dim = x0.len();
    let mut x = x0.to_vec();
    let mut x_new = x.clone();
    let (mut f0, mut f1) = (vec![0.0; dim], vec![0.0; dim]);
    // f1 holds f(t, x) of the current state (the previous step's interpolant)
    let mut f1_current = false;
    let mut x_event = vec![0.0; dim];
    let mut buf = vec![0.0; dim];
    let mut t_now = t0;
    let mut last_step = 0.0;
    let end =
        |k: usize, t: f64, x: Vec<f64>, last_step: f64, stepper: &dyn FixedStepper, stop| LoopEnd {
            t,
            x,
            steps: k,
            rejected: 0,
            last_step,
            shortened: shortened.filter(|_| k > n_full),
            implicit: stepper.implicit_stats(),
            stop,
        };
    for k in 1..=n_steps {
        let t = t0 + (k - 1) as f64 * h;
        let (h_k, t_new) = match shortened {
            Some(h_last) if k > n_full => (h_last, t_end),
            _ => (h, t0 + k as f64 * h),
        };
        let split = match fixed_step(stepper, system, t, h_k, &x, &mut x_new, run.opts.h_min) {
            Ok(split) => split,
            Err(cause) => return Err(run.fail(k, t, h_k, &x, cause)),
        };
        if !all_finite(&x_new) {
            let cause = run.non_finite(t_new, &x_new);
            return Err(run.fail(k, t, h_k, &x, cause));
        }
        system.project(&mut x_new);
        // x: the step's start, x_new its end
        last_step = h_k;
        run.record_step(h_k);
        let (crossed, at_sample) = run.events.step_end(t_new, &x_new);
        let grid_inside = matches!(&output, FixedOutput::Grid(g) if g.inside(t_new));
        let interpolate = crossed || grid_inside;
        if interpolate {
            // after a split step the method's start derivative is its last half's
            match stepper.start_derivative().filter(|_| !split) {
                Some(d) => f0.copy_from_slice(d),
                None if f1_current => f0.copy_from_slice(&f1),
                None => system
                    .rhs(t, &x, &mut f0)
                    .map_err(|e| run.fail(k, t, h_k, &x, e.into()))?,
            }
            system
                .rhs(t_new, &x_new, &mut f1)
                .map_err(|e| run.fail(k, t, h_k, &x, e.into()))?;
            check_derivative(system, t_new, &x_new, &f1).map_err(|e| run.fail(k, t, h_k, &x, e))?;
        }
        f1_current = interpolate;
        let hermite = Hermite {
            t0: t,
            h: t_new - t,
            x0: &x,
            f0: &f0,
            x1: &x_new,
            f1: &f1,
        };
        let mut interp = |s: f64, out: &mut [f64]| {
            if s == t_new {
                out.copy_from_slice(hermite.x1);
            } else {
                hermite.eval(s, out);
                system.project(out);
            }
        };
        let stop = if crossed || at_sample {
            run.events
                .locate(t, t_new, &x_new, &mut interp, &mut x_event)
        } else {
            None
        };
        run.events.advance();
        let t_stop = stop.as_ref().map(|s| s.0);
        let emitted = match &mut output {
            FixedOutput::Every(every) => {
                if let Some(ts) = t_stop.filter(|&ts| ts < t_new) {
                    run.emit(ts, &x_event)
                } else if k % *every == 0 || k == n_steps || t_stop.is_some() {
                    run.emit(t_new, &x_new)
                } else {
                    Ok(())
                }
            }
            FixedOutput::Grid(grid) => {
                let (t_last, x_last) = match t_stop {
                    Some(ts) if ts < t_new => (ts, &x_event),
                    _ => (t_new, &x_new),
                };
                let stopped = t_stop.is_some();
                let at_end = k == n_steps || stopped;
                grid.emit_step(run, t_last, x_last, stopped, at_end, &mut interp, &mut buf)
            }
        };
        if let Err(e) = emitted {
            let check = t_stop.is_none() && k < n_steps;
            return Err(run.refused_sample(system, e, check, k + 1, t_new, h, &x_new));
        }
        progress.update(t_stop.unwrap_or(t_new));
        if let Some((ts, stop)) = stop {
            let x_final = if ts < t_new { x_event } else { x_new };
            return Ok(end(k, ts, x_final, last_step, stepper, stop));
        }
        std::mem::swap(&mut x, &mut x_new);
        t_now = t_new;
        if k < n_steps {
            run.check_accepted(system, k + 1, t_new, h, &x)?;
        }
    }
    Ok(end(
        n_steps,
        t_now,
        x,
        last_step,
        stepper,
        StopReason::EndTime,
    ))
}

/// One step of a fixed-step method from `(t, x)` into `x_new`; whether it was split.
///
/// A trial state the model refuses ([`crate::ModelError::is_state_refusal`]: a stage
/// or Newton iterate that overshoots into a state a muscle cannot take) makes the
/// method cross the step in sub-steps instead, as an adaptive method shortens a
/// step: a refused sub-step is halved (down to `h_min`, then [`StepFailure::Refused`]),
/// an accepted one lets the next double, and the step still ends at `t + h`.  A
/// sub-step must also end at a state the model takes (Euler does not evaluate its
/// end), except the last, whose end is the next step's start.
fn fixed_step(
    stepper: &mut dyn FixedStepper,
    system: &dyn OdeSystem,
    t: f64,
    h: f64,
    x: &[f64],
    x_new: &mut [f64],
    h_min: f64,
) -> Result<bool, StepFailure> {
    x_new.copy_from_slice(x);
    let mut cause = match stepper.step(system, t, h, x_new) {
        Ok(()) => return Ok(false),
        Err(e) => e.refusal()?,
    };
    // A refused start state is an accepted state the model no longer takes (a
    // method that does not evaluate its end point stepped there): no shorter
    // step helps, so the run ends naming the state itself.
    let mut dx = vec![0.0; x.len()];
    system.rhs(t, x, &mut dx).map_err(StepFailure::Model)?;
    let t_end = t + h;
    let (mut t_sub, mut x_sub) = (t, x.to_vec());
    let mut s = 0.5 * h;
    loop {
        if s < h_min || t_sub + s == t_sub {
            return Err(StepFailure::Refused {
                h: s,
                h_min,
                cause: Box::new(cause),
            });
        }
        let last = t_sub + s >= t_end;
        let s_k = if last { t_end - t_sub } else { s };
        x_new.copy_from_slice(&x_sub);
        let outcome = stepper.step(system, t_sub, s_k, x_new).and_then(|()| {
            if !all_finite(x_new) {
                return Err(StepFailure::NonFinite {
                    t: t_sub + s_k,
                    state: crate::error::NamedState::new(&system.state_names(), x_new),
                });
            }
            system.project(x_new);
            if !last {
                system
                    .rhs(t_sub + s_k, x_new, &mut dx)
                    .map_err(StepFailure::Model)?;
            }
            Ok(())
        });
        match outcome {
            Ok(()) if last => return Ok(true),
            Ok(()) => {
                t_sub += s_k;
                x_sub.copy_from_slice(x_new);
                s *= 2.0;
            }
            Err(e) => {
                cause = e.refusal()?;
                s *= 0.5;
            }
        }
    }
}

/// Adaptive loop (any [`AdaptiveStepper`]).  Steps are clamped only to land on
/// `t_end`; with an output interval, samples on the grid `t0 + k dt` come from
/// the method's dense output, which also locates the events.
fn run_adaptive(
    stepper: &mut dyn AdaptiveStepper,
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
    let mut unprojected = x.clone();
    let mut dense = vec![0.0; x.len()];
    let mut x_event = vec![0.0; x.len()];
    let (mut steps, mut rejected) = (0usize, 0usize);
    let mut last_step = 0.0;
    let end = |t, x, steps, rejected, last_step, stepper: &dyn AdaptiveStepper, stop| LoopEnd {
        t,
        x,
        steps,
        rejected,
        last_step,
        shortened: None,
        implicit: stepper.implicit_stats(),
        stop,
    };
    if span == 0.0 {
        return Ok(end(t0, x, 0, 0, 0.0, stepper, StopReason::EndTime));
    }
    let mut h = if opts.step > 0.0 {
        opts.step.min(span).min(opts.h_max)
    } else {
        stepper
            .initial_step(system, t0, &x, span)
            .map_err(|c| run.fail(1, t0, 0.0, &x, c))?
    };
    let mut grid = opts.output_interval.map(|dt| OutputGrid::new(t0, span, dt));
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
        let acc = stepper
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
        // the next step starts from the projected state
        unprojected.copy_from_slice(&x);
        system.project(&mut x);
        if x != unprojected {
            stepper.state_changed();
        }
        run.record_step(acc.h);
        last_step = acc.h;
        h = acc.h_next;
        let (crossed, at_sample) = run.events.step_end(t_new, &x);
        let stepper_ref: &dyn AdaptiveStepper = stepper;
        let mut interp = |s: f64, out: &mut [f64]| {
            if s == t_new {
                out.copy_from_slice(&x);
            } else {
                stepper_ref.dense_output(s, out);
                system.project(out);
            }
        };
        let stop = if crossed || at_sample {
            run.events.locate(t, t_new, &x, &mut interp, &mut x_event)
        } else {
            None
        };
        run.events.advance();
        let t_stop = stop.as_ref().map(|s| s.0);
        let (t_last, x_last) = match t_stop {
            Some(ts) if ts < t_new => (ts, &x_event),
            _ => (t_new, &x),
        };
        let emitted = match &mut grid {
            None => run.emit(t_last, x_last),
            Some(grid) => {
                let stopped = t_stop.is_some();
                let at_end = t_new == t_end || stopped;
                grid.emit_step(
                    run,
                    t_last,
                    x_last,
                    stopped,
                    at_end,
                    &mut interp,
                    &mut dense,
                )
            }
        };
        if let Err(e) = emitted {
            let check = t_stop.is_none() && t_new < t_end;
            return Err(run.refused_sample(system, e, check, steps + 1, t_new, h, &x));
        }
        progress.update(t_last);
        if let Some((ts, stop)) = stop {
            let x_final = if ts < t_new { x_event } else { x };
            return Ok(end(ts, x_final, steps, rejected, last_step, stepper, stop));
        }
        t = t_new;
        if t < t_end {
            run.check_accepted(system, steps + 1, t, h, &x)?;
        }
    }
    Ok(end(
        t,
        x,
        steps,
        rejected,
        last_step,
        stepper,
        StopReason::EndTime,
    ))
}
