//! Events located by root finding on each solver's interpolant, against crossing
//! times known in closed form (a projectile landing, an oscillator reaching a
//! value); non-terminal events, events at the start, two in one step, the
//! sample-based rule; dense output at requested times; solver statistics.
//!
//! The bound on a located time against the exact one, for the fixed-step methods
//! (whose interpolant is the cubic Hermite `H` of the step's end states `x_a`,
//! `x_b` and derivatives `f(x_a)`, `f(x_b)`), for an event `g = +-(x_i - c)`:
//! `H_i(t) - x_i(t)` is the Hermite interpolant of the end errors plus the
//! interpolation error of the exact solution, so with the basis functions
//! (`h00 + h01 = 1`, both >= 0; `|h10|, |h11| <= 4/27`)
//!
//! `|H_i(t) - x_i(t)| <= max(|e_a,i|, |e_b,i|) + 4/27 h (|df_a,i| + |df_b,i|) + h^4 max|x_i''''| / 384`
//!
//! (`e` the state errors at the step's ends, `df` the errors of their derivatives,
//! both measured against the exact solution).  At the located time `g(H(t*)) ~ 0`,
//! so `|g(x(t*))|` is at most that plus the residual, and by the mean value theorem
//! `|t* - t_exact| <= |g(x(t*))| / min |dg/dt|` between the two times.  The bound is
//! the method's own accuracy at that step: nothing in it is fitted.  For dopri5 the
//! same bound is used: its continuous extension is fourth order (local error
//! `O(h^5)`, `solver/dopri5.rs`), more accurate than a cubic Hermite of the same ends.

mod common;

use biomotion_runtime::solver::{
    AdaptiveStepper, BackwardEuler, Dopri5, Euler, FixedStepper, Rk4, SemiImplicitEuler,
};
use biomotion_runtime::test_problems::{ExponentialDecay, HarmonicOscillator, Projectile};
use biomotion_runtime::{
    Crossing, Direction, OdeSystem, SolverKind, SolverOptions, StopReason, Trajectory,
};
use common::run;

const ALL: [SolverKind; 7] = SolverKind::ALL;

fn oscillator() -> HarmonicOscillator {
    HarmonicOscillator {
        omega: 2.0,
        q0: 1.0,
        u0: 0.5,
    }
}

fn projectile() -> Projectile {
    Projectile {
        g: 9.81,
        y0: 1.5,
        vx0: 3.0,
        vy0: 4.0,
    }
}

/// The located stop time and final state; panics unless a stop event `name` ended it.
fn stopped_at(s: &biomotion_runtime::RunSummary, name: &str) -> f64 {
    match &s.stop {
        StopReason::Event { name: n, t } if n == name => {
            assert_eq!(*t, s.t_final);
            *t
        }
        other => panic!("{}: stopped for {other:?}", s.solver),
    }
}

#[test]
fn rk4_and_tight_dopri5_locate_the_exact_crossing_to_1e_9_s() {
    let osc = oscillator();
    let proj = projectile();
    let c = 0.3;
    let t_osc = osc.crossing_time(c, false);
    let t_land = proj.landing_time();
    for (solver, opts) in [
        (SolverKind::Rk4, SolverOptions::new(1e-3, 5.0)),
        (
            SolverKind::Dopri5,
            SolverOptions::new(0.0, 5.0).with_tolerances(1e-13, 1e-13),
        ),
    ] {
        let o = opts
            .clone()
            .with_located_stop("down to c", Direction::Falling, move |_, x| x[0] - c);
        let (traj, s) = run(&osc, solver, &osc.initial_state(), &o);
        let t = stopped_at(&s, "down to c");
        eprintln!(
            "{solver}: oscillator located {t:.15}, exact {t_osc:.15}, error {:e}",
            t - t_osc
        );
        assert!((t - t_osc).abs() < 1e-9, "{solver}: {t} vs {t_osc}");
        assert_eq!(traj.last().unwrap(), (t, s.x_final.as_slice()));
        assert!((s.x_final[0] - c).abs() < 1e-12);

        let o = opts.with_located_stop("landed", Direction::Rising, |_, x| -x[1]);
        let (traj, s) = run(&proj, solver, &proj.initial_state(), &o);
        let t = stopped_at(&s, "landed");
        eprintln!(
            "{solver}: landing located {t:.15}, exact {t_land:.15}, error {:e}",
            t - t_land
        );
        assert!((t - t_land).abs() < 1e-9, "{solver}: {t} vs {t_land}");
        assert_eq!(traj.last().unwrap(), (t, s.x_final.as_slice()));
        // -y >= 0 at the located time, and |y| within |y'| times the time tolerance
        assert!(
            s.x_final[1] <= 0.0 && s.x_final[1] > -1e-10,
            "y = {:e}",
            s.x_final[1]
        );
        let before = &traj.states[traj.len() - 2];
        assert!(before[1] > 0.0);
    }
}

/// One step of `solver` from `(t, x)` of size `h`, and the step's interpolant at
/// `t_star` (Hermite for the fixed-step methods, dopri5's and radau5's dense output;
/// bdf's steps are replayed by [`replay_run`]).
fn replay_step(
    solver: SolverKind,
    sys: &dyn OdeSystem,
    opts: &SolverOptions,
    t: f64,
    x: &[f64],
    h: f64,
    t_star: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let mut x1 = x.to_vec();
    let mut at = vec![0.0; n];
    if solver.is_adaptive() {
        let mut dp: Box<dyn AdaptiveStepper> = match solver {
            SolverKind::Dopri5 => Box::new(Dopri5::new(n, opts)),
            SolverKind::Radau5 => Box::new(biomotion_runtime::solver::Radau5::new(n, opts)),
            _ => unreachable!("{solver} is replayed by replay_run"),
        };
        let acc = dp.step(sys, t, &mut x1, h).unwrap();
        assert_eq!(acc.h, h);
        dp.dense_output(t_star, &mut at);
        return (x1, at);
    }
    let mut stepper: Box<dyn FixedStepper> = match solver {
        SolverKind::Euler => Box::new(Euler::new(n)),
        SolverKind::SemiImplicitEuler => Box::new(SemiImplicitEuler::new(
            n,
            sys.n_coordinates(),
            sys.n_speeds(),
        )),
        SolverKind::Rk4 => Box::new(Rk4::new(n)),
        SolverKind::BackwardEuler => {
            Box::new(BackwardEuler::new(n, opts.max_newton_iter, opts.newton_tol))
        }
        SolverKind::Dopri5 | SolverKind::Radau5 | SolverKind::Bdf => unreachable!(),
    };
    stepper.step(sys, t, h, &mut x1).unwrap();
    let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
    sys.rhs(t, x, &mut f0).unwrap();
    sys.rhs(t + h, &x1, &mut f1).unwrap();
    let herm = biomotion_runtime::events::Hermite {
        t0: t,
        h,
        x0: x,
        f0: &f0,
        x1: &x1,
        f1: &f1,
    };
    herm.eval(t_star, &mut at);
    (x1, at)
}

/// A multistep method's step depends on the steps before it, not only on its start
/// state: replay the run as the driver takes it (without events; these systems have
/// nothing to project) through the step that starts at `t_a`, and return that step's
/// end state and its interpolant at `t_star`.
fn replay_run(
    sys: &dyn OdeSystem,
    opts: &SolverOptions,
    x0: &[f64],
    t_a: f64,
    t_star: f64,
) -> (Vec<f64>, Vec<f64>) {
    let n = x0.len();
    let mut s = biomotion_runtime::solver::Bdf::new(n, opts);
    let mut x = x0.to_vec();
    let mut t = 0.0;
    let span = opts.t_end;
    let mut h = if opts.step > 0.0 {
        opts.step.min(span).min(opts.h_max)
    } else {
        s.initial_step(sys, t, &x, span).unwrap()
    };
    loop {
        let remaining = opts.t_end - t;
        let last = h * 1.01 >= remaining;
        let h_try = if last { remaining } else { h };
        let acc = AdaptiveStepper::step(&mut s, sys, t, &mut x, h_try).unwrap();
        if t == t_a {
            let mut at = vec![0.0; n];
            s.dense_output(t_star, &mut at);
            return (x, at);
        }
        assert!(t < t_a, "the replay passed t_a = {t_a} at {t}");
        t = if last && acc.h == h_try {
            opts.t_end
        } else {
            t + acc.h
        };
        h = acc.h_next;
    }
}

/// The bound of the module documentation on `|t* - t_exact|` for an event on state
/// component `i` (`|dg/dx_i| = 1`).
#[allow(clippy::too_many_arguments)]
fn time_bound(
    sys: &dyn OdeSystem,
    exact: &dyn Fn(f64) -> Vec<f64>,
    i: usize,
    m4: f64,
    (t_a, x_a): (f64, &[f64]),
    (t_b, x_b): (f64, &[f64]),
    residual: f64,
    t_star: f64,
    t_exact: f64,
) -> f64 {
    let n = x_a.len();
    let h = t_b - t_a;
    let (ea, eb) = (exact(t_a), exact(t_b));
    let (mut fa, mut fb, mut fea, mut feb) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    sys.rhs(t_a, x_a, &mut fa).unwrap();
    sys.rhs(t_b, x_b, &mut fb).unwrap();
    sys.rhs(t_a, &ea, &mut fea).unwrap();
    sys.rhs(t_b, &eb, &mut feb).unwrap();
    // (plus the rounding of evaluating the exact solution, a few ulps)
    let rounding = 8.0 * f64::EPSILON * (1.0 + ea[i].abs().max(eb[i].abs()));
    let state = (x_a[i] - ea[i]).abs().max((x_b[i] - eb[i]).abs()) + rounding;
    let slope = 4.0 / 27.0 * h * ((fa[i] - fea[i]).abs() + (fb[i] - feb[i]).abs());
    let interpolation = h.powi(4) * m4 / 384.0;
    // |dg/dt| = |x_i'| along the exact solution, between the two times
    let (lo, hi) = (t_star.min(t_exact), t_star.max(t_exact));
    let min_rate = (0..=20)
        .map(|k| {
            let t = lo + (hi - lo) * k as f64 / 20.0;
            let mut f = vec![0.0; n];
            sys.rhs(t, &exact(t), &mut f).unwrap();
            f[i].abs()
        })
        .fold(f64::INFINITY, f64::min);
    (state + slope + interpolation + residual) / min_rate
}

#[test]
fn every_solver_stops_where_its_own_interpolant_crosses() {
    let osc = oscillator();
    let proj = projectile();
    let (a_osc, _) = osc.amplitude_phase();
    let c = 0.3;
    // (system, exact, component, max |x_i''''|, event, direction, exact time)
    type Exact = Box<dyn Fn(f64) -> Vec<f64>>;
    let cases: [(&dyn OdeSystem, Exact, usize, f64, f64, bool); 2] = [
        (
            &osc,
            Box::new(move |t| osc.exact(t)),
            0,
            osc.omega.powi(4) * a_osc,
            osc.crossing_time(c, false),
            false,
        ),
        (
            &proj,
            Box::new(move |t| proj.exact(t)),
            1,
            0.0,
            proj.landing_time(),
            true,
        ),
    ];
    for (sys, exact, i, m4, t_exact, is_projectile) in cases {
        for solver in ALL {
            let h = 0.01;
            let base = if solver == SolverKind::Dopri5 {
                SolverOptions::new(0.0, 5.0)
            } else {
                SolverOptions::new(h, 5.0)
            };
            // g = -y (landing), g = c - q (the oscillator coming down to c): rising
            let opts = base
                .clone()
                .with_located_stop("event", Direction::Rising, move |_, x| {
                    if is_projectile {
                        -x[1]
                    } else {
                        c - x[0]
                    }
                });
            let g = |x: &[f64]| if is_projectile { -x[1] } else { c - x[0] };
            let x0 = if is_projectile {
                proj.initial_state()
            } else {
                osc.initial_state()
            };
            let (traj, s) = run(sys, solver, &x0, &opts);
            let t_star = stopped_at(&s, "event");
            // the step that crossed: from the previous sample, of the last step's size
            let n = traj.len();
            let (t_a, x_a) = (traj.times[n - 2], traj.states[n - 2].clone());
            let h_step = s.last_step;
            let t_b = t_a + h_step;
            let (x_b, interpolated) = if solver == SolverKind::Bdf {
                replay_run(sys, &base, &x0, t_a, t_star)
            } else {
                replay_step(solver, sys, &base, t_a, &x_a, h_step, t_star)
            };
            assert!(
                g(&x_a) < 0.0 && g(&x_b) >= 0.0,
                "{solver}: the sign changed in this step"
            );
            assert!(
                t_a < t_star && t_star <= t_b,
                "{solver}: {t_a} < {t_star} <= {t_b}"
            );
            // the final state is the solver's interpolant there, and g vanishes on it
            for k in 0..x_a.len() {
                assert!(
                    (s.x_final[k] - interpolated[k]).abs() <= 1e-13 * (1.0 + interpolated[k].abs()),
                    "{solver}: x_final {:?} vs interpolant {interpolated:?}",
                    s.x_final
                );
            }
            let residual = g(&s.x_final);
            assert!(
                (0.0..1e-10).contains(&residual),
                "{solver}: g = {residual:e}"
            );
            let bound = time_bound(
                sys,
                exact.as_ref(),
                i,
                m4,
                (t_a, &x_a),
                (t_b, &x_b),
                residual,
                t_star,
                t_exact,
            );
            let err = (t_star - t_exact).abs();
            eprintln!(
                "{} {solver}: located {t_star:.12}, exact {t_exact:.12}, error {err:.3e}, bound {bound:.3e}",
                if is_projectile { "landing" } else { "oscillator" }
            );
            assert!(
                err <= bound,
                "{solver}: error {err:e} above the bound {bound:e}"
            );
        }
    }
}

#[test]
fn a_reported_event_does_not_stop_the_run() {
    let osc = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    // q = cos t passes zero at pi/2 (falling), 3 pi/2 (rising), 5 pi/2 (falling)
    let pi = std::f64::consts::PI;
    let expected = [
        (0.5 * pi, Crossing::Falling),
        (1.5 * pi, Crossing::Rising),
        (2.5 * pi, Crossing::Falling),
    ];
    for solver in ALL {
        // (radau5 works to 0.1 rtol^(2/3), Hairer's transformed tolerance: a tighter rtol)
        let base = if solver == SolverKind::Dopri5 {
            SolverOptions::new(0.0, 10.0).with_tolerances(1e-12, 1e-12)
        } else if solver == SolverKind::Radau5 {
            SolverOptions::new(0.0, 10.0).with_tolerances(1e-14, 1e-14)
        } else if solver == SolverKind::Bdf {
            // (bdf bounds the local error per step by the tolerance; its global error
            // over these 1.6 periods is some hundred times that)
            SolverOptions::new(0.0, 10.0).with_tolerances(1e-13, 1e-13)
        } else {
            SolverOptions::new(1e-3, 10.0)
        };
        let opts = base.with_reported_event("q = 0", Direction::Either, |_, x| x[0]);
        let (traj, s) = run(&osc, solver, &osc.initial_state(), &opts);
        assert_eq!(s.stop, StopReason::EndTime, "{solver}");
        assert_eq!((s.t_final, traj.last().unwrap().0), (10.0, 10.0));
        assert_eq!(s.events.len(), 3, "{solver}: {:?}", s.events);
        for (e, (t, crossing)) in s.events.iter().zip(expected) {
            assert_eq!(
                (e.name.as_str(), e.crossing),
                ("q = 0", crossing),
                "{solver}"
            );
            // first-order methods: the time error is that of the state (O(h) over a
            // few periods, bounded by 5 h here); RK4 and dopri5 are exact to 1e-9
            let tol = if solver.order() >= 4 { 1e-9 } else { 5e-3 };
            assert!((e.t - t).abs() < tol, "{solver}: {} vs {t}", e.t);
        }
    }
    // only the falling direction: every second crossing
    let opts =
        SolverOptions::new(1e-3, 10.0).with_reported_event("down", Direction::Falling, |_, x| x[0]);
    let (_, s) = run(&osc, SolverKind::Rk4, &osc.initial_state(), &opts);
    let times: Vec<f64> = s.events.iter().map(|e| e.t).collect();
    assert_eq!(times.len(), 2);
    assert!((times[1] - 2.5 * pi).abs() < 1e-9);
}

#[test]
fn an_event_that_holds_at_the_start_stops_there() {
    let proj = Projectile {
        g: 9.81,
        y0: 0.0,
        vx0: 1.0,
        vy0: 2.0,
    };
    for solver in ALL {
        // -y = 0 >= 0 at t0: a landing at the start
        let opts =
            SolverOptions::new(0.01, 1.0)
                .with_located_stop("landed", Direction::Rising, |_, x| -x[1]);
        let mut traj = Trajectory::new();
        let s = biomotion_runtime::simulate(
            &proj,
            solver,
            &proj.initial_state(),
            0.25,
            &opts,
            &mut traj,
        )
        .unwrap();
        assert_eq!(
            s.stop,
            StopReason::Event {
                name: "landed".into(),
                t: 0.25
            },
            "{solver}"
        );
        assert_eq!(
            (s.steps, traj.len(), s.t_final, s.rhs_evaluations),
            (0, 1, 0.25, 0)
        );
        // a reported event at the start is not a crossing, and the run goes on
        let opts = SolverOptions::new(0.01, 0.1).with_reported_event(
            "ground",
            Direction::Rising,
            |_, x| -x[1],
        );
        let (_, s) = run(&proj, solver, &proj.initial_state(), &opts);
        assert!(
            s.events.is_empty() && s.stop == StopReason::EndTime,
            "{solver}"
        );
    }
}

#[test]
fn of_two_events_in_one_step_the_earlier_wins() {
    // x' = -x from 1: every method's first step of 0.5 ends below 0.7 (Euler 0.5,
    // backward Euler 0.667, RK4 0.607), so x = 0.9 and x = 0.8 are both crossed in it
    let p = ExponentialDecay { k: 1.0, x0: 1.0 };
    for solver in [
        SolverKind::Euler,
        SolverKind::SemiImplicitEuler,
        SolverKind::Rk4,
        SolverKind::BackwardEuler,
    ] {
        let base = SolverOptions::new(0.5, 3.0);
        let late = base
            .clone()
            .with_located_stop("0.8", Direction::Falling, |_, x| x[0] - 0.8);
        let (_, s_late) = run(&p, solver, &p.initial_state(), &late);
        let early = base
            .clone()
            .with_located_stop("0.9", Direction::Falling, |_, x| x[0] - 0.9);
        let (_, s_early) = run(&p, solver, &p.initial_state(), &early);
        let (t_late, t_early) = (stopped_at(&s_late, "0.8"), stopped_at(&s_early, "0.9"));
        assert!(
            t_early < t_late && t_late < 0.5,
            "{solver}: both in the first step"
        );
        assert_eq!((s_late.steps, s_early.steps), (1, 1));
        // declared after the later one: the earlier still wins, at its own time
        let both = late
            .clone()
            .with_located_stop("0.9", Direction::Falling, |_, x| x[0] - 0.9);
        let (traj, s) = run(&p, solver, &p.initial_state(), &both);
        assert_eq!(stopped_at(&s, "0.9"), t_early, "{solver}");
        assert_eq!((s.steps, traj.len()), (1, 2));
        // a reported event before the terminal one in the same step is reported, one
        // after it is not
        let mixed = early
            .with_reported_event("0.95", Direction::Falling, |_, x| x[0] - 0.95)
            .with_reported_event("0.7", Direction::Falling, |_, x| x[0] - 0.7);
        let (_, s) = run(&p, solver, &p.initial_state(), &mixed);
        assert_eq!(stopped_at(&s, "0.9"), t_early);
        let names: Vec<&str> = s.events.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["0.95"], "{solver}");
        assert!(s.events[0].t < t_early);
    }
}

#[test]
fn the_sample_based_rule_still_stops_at_the_first_sample_where_it_holds() {
    let osc = HarmonicOscillator {
        omega: 1.0,
        q0: 1.0,
        u0: 0.0,
    };
    let h = 0.01;
    for solver in [
        SolverKind::Euler,
        SolverKind::SemiImplicitEuler,
        SolverKind::Rk4,
        SolverKind::BackwardEuler,
    ] {
        let opts = SolverOptions::new(h, 10.0).with_stop_event("q <= 0", |_, x| x[0] <= 0.0);
        let (traj, s) = run(&osc, solver, &osc.initial_state(), &opts);
        let t = stopped_at(&s, "q <= 0");
        // on the step grid, the first sample with q <= 0
        assert_eq!(t, s.steps as f64 * h, "{solver}");
        assert!(traj.states[traj.len() - 2][0] > 0.0 && s.x_final[0] <= 0.0);
        // the located crossing of the same condition is inside that last step
        let located =
            SolverOptions::new(h, 10.0)
                .with_located_stop("q <= 0", Direction::Falling, |_, x| x[0]);
        let (_, sl) = run(&osc, solver, &osc.initial_state(), &located);
        let tl = stopped_at(&sl, "q <= 0");
        assert!(t - h < tl && tl <= t, "{solver}: located {tl}, sample {t}");
        assert_eq!(sl.steps, s.steps);
        // the interpolant costs right-hand sides only in the step that crossed:
        // one (f at the end) when the method evaluated f at the start, else two
        let extra = if solver == SolverKind::BackwardEuler {
            2
        } else {
            1
        };
        assert_eq!(sl.rhs_evaluations, s.rhs_evaluations + extra, "{solver}");
    }
}

#[test]
fn an_event_that_never_crosses_costs_no_right_hand_side() {
    let osc = oscillator();
    for solver in ALL {
        let opts = SolverOptions::new(0.01, 2.0);
        let (_, plain) = run(&osc, solver, &osc.initial_state(), &opts);
        let watched = opts.with_located_stop("never", Direction::Rising, |_, x| x[0] - 10.0);
        let (_, s) = run(&osc, solver, &osc.initial_state(), &watched);
        assert_eq!(s.stop, StopReason::EndTime);
        assert_eq!(
            (s.steps, s.rhs_evaluations, s.samples),
            (plain.steps, plain.rhs_evaluations, plain.samples),
            "{solver}"
        );
    }
}

#[test]
fn samples_are_at_the_requested_output_times_for_every_solver() {
    let osc = oscillator();
    let (a, _) = osc.amplitude_phase();
    let (t_end, h) = (1.0, 0.01);
    // 0.03 is a multiple of the step (every third step's own state), 0.025 and
    // 0.004 are not (interpolated inside the steps)
    for dt in [0.03, 0.025, 0.004] {
        for solver in ALL {
            let base = if solver == SolverKind::Dopri5 {
                SolverOptions::new(0.0, t_end)
            } else {
                SolverOptions::new(h, t_end)
            };
            let (steps_traj, _) = run(&osc, solver, &osc.initial_state(), &base);
            let opts = base.clone().with_output_interval(dt);
            let (traj, s) = run(&osc, solver, &osc.initial_state(), &opts);
            let n_out = (t_end / dt * (1.0 + 1e-12)).floor() as usize;
            let mut want: Vec<f64> = (0..=n_out).map(|j| j as f64 * dt).collect();
            if (want[n_out] - t_end).abs() > 1e-9 * dt {
                want.push(t_end);
            }
            assert_eq!(traj.len(), want.len(), "{solver}, dt = {dt}");
            assert_eq!(s.samples, want.len());
            for (t, w) in traj.times.iter().zip(&want) {
                assert!((t - w).abs() <= 1e-12, "{solver}, dt = {dt}: {t} vs {w}");
            }
            if solver == SolverKind::Dopri5 {
                let err = common::max_error(&traj, |t| osc.exact(t));
                assert!(err < 1e-4, "dopri5: {err:e}");
                continue;
            }
            // every sample is within the Hermite bound of the module documentation
            // (per component; x'''' = w^4 x, amplitudes A and w A) of its step's ends
            for (t, x) in traj.times.iter().zip(&traj.states) {
                let k = steps_traj.times.partition_point(|&tk| tk < *t - 1e-12);
                let exact = osc.exact(*t);
                if (steps_traj.times[k] - t).abs() <= 1e-12 {
                    assert_eq!(
                        x, &steps_traj.states[k],
                        "{solver}: the step's own state at {t}"
                    );
                    continue;
                }
                let (ta, tb) = (steps_traj.times[k - 1], steps_traj.times[k]);
                let (xa, xb) = (&steps_traj.states[k - 1], &steps_traj.states[k]);
                let (ea, eb) = (osc.exact(ta), osc.exact(tb));
                let w2 = osc.omega * osc.omega;
                let e = |i: usize| (xa[i] - ea[i]).abs().max((xb[i] - eb[i]).abs());
                let d = |i: usize| (xa[i] - ea[i]).abs() + (xb[i] - eb[i]).abs();
                let hh = tb - ta;
                let bound_q = e(0) + 4.0 / 27.0 * hh * d(1) + hh.powi(4) * w2 * w2 * a / 384.0;
                let bound_u = e(1)
                    + 4.0 / 27.0 * hh * w2 * d(0)
                    + hh.powi(4) * w2 * w2 * osc.omega * a / 384.0;
                assert!(
                    (x[0] - exact[0]).abs() <= bound_q + 1e-15,
                    "{solver} q at {t}"
                );
                assert!(
                    (x[1] - exact[1]).abs() <= bound_u + 1e-15,
                    "{solver} u at {t}"
                );
            }
        }
    }
}

#[test]
fn statistics_count_the_implicit_work() {
    let osc = oscillator();
    let opts = SolverOptions::new(0.01, 1.0);
    let (_, be) = run(&osc, SolverKind::BackwardEuler, &osc.initial_state(), &opts);
    assert_eq!(be.steps, 100);
    // one factorisation of I - h J and one analytic Jacobian per Newton iteration
    assert!(be.newton_iterations >= be.steps);
    assert_eq!(be.factorizations, be.newton_iterations);
    assert_eq!(be.jacobian_evaluations, be.newton_iterations);
    assert_eq!(be.fd_jacobians, 0);
    for solver in [SolverKind::Euler, SolverKind::Rk4, SolverKind::Dopri5] {
        let (_, s) = run(&osc, solver, &osc.initial_state(), &opts);
        assert_eq!(
            (
                s.newton_iterations,
                s.factorizations,
                s.jacobian_evaluations,
                s.fd_jacobians
            ),
            (0, 0, 0, 0),
            "{solver}"
        );
        assert!(s.rhs_evaluations >= s.steps);
    }
}
