//! Contact elements (`contact(..)` loads) against answers that do not share their code:
//! a mass dropped onto a linear spring-damper contact (the contact's duration and the
//! coefficient of restitution in closed form), a block resting on four Hunt-Crossley
//! spheres (its weight carried exactly, the centre of pressure under its centre of
//! mass), the contact Jacobian against differences, and the drop landing with the stiff
//! solver against dopri5 and backward Euler.

#![deny(warnings)]
#![allow(dead_code)]

mod common;

use biomotion::linkage;
use biomotion::models::drop_landing;
use biomotion::runtime::events::Direction;
use biomotion::runtime::{
    simulate, Inputs, LastSample, Model, ModelSystem, OdeSystem, SolverKind, SolverOptions,
    StopReason, Trajectory,
};

#[path = "models/contact_drop.rs"]
mod contact_drop;

#[path = "models/contact_box.rs"]
mod contact_box;

#[path = "models/contact_drop_spatial.rs"]
mod contact_drop_spatial;
#[path = "models/contact_grid.rs"]
mod contact_grid;

/// The drop in closed form: free fall from `h` to `t0 = sqrt(2 h / g)` at `v0 = g t0`,
/// then `m d'' = m g - k d - c d'` from `d = 0`, `d' = v0` (penetration `d = -y`), a
/// damped oscillator about `m g / k`, until the force `k d + c d'` is zero again.
/// Returns the contact's duration and the upward speed then.
fn drop_exact(h: f64, g: f64, m: f64, k: f64, c: f64) -> (f64, f64, f64) {
    let t0 = (2.0 * h / g).sqrt();
    let v0 = g * t0;
    let wn = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let wd = wn * (1.0 - z * z).sqrt();
    let a = -m * g / k;
    let b = (v0 + z * wn * a) / wd;
    let d = |t: f64| -a + (-z * wn * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
    let dd = |t: f64| {
        let e = (-z * wn * t).exp();
        e * (-z * wn * (a * (wd * t).cos() + b * (wd * t).sin())
            + wd * (-a * (wd * t).sin() + b * (wd * t).cos()))
    };
    let force = |t: f64| k * d(t) + c * dd(t);
    // the first zero of the force after it has risen: bracket on a fine grid, bisect
    let (mut lo, mut hi) = (1e-6, 1e-6);
    while force(hi) > 0.0 {
        lo = hi;
        hi += 1e-4;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if force(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t = 0.5 * (lo + hi);
    (t0, t, -dd(t))
}

/// The dropped mass's run with the stiff solver and dopri5: the touch located on the
/// way down and the release where the contact's force returns to zero, against
/// [`drop_exact`]; `height` is the mass's height above the plane along the slider (the
/// state's first entry plus `offset`), its rate the second entry.
fn drop_against_the_closed_form(model: &dyn Model, offset: f64, g: f64, m: f64, k: f64, c: f64) {
    let (t0, duration, v_out) = drop_exact(0.1, g, m, k, c);
    let v0 = g * t0;
    let sys = ModelSystem::new(model, Inputs::Constant(vec![])).unwrap();
    for solver in [SolverKind::Radau5, SolverKind::Dopri5] {
        // the force while in contact is -(k h + c h'): its zero on the way up ends the
        // contact; switched off above the plane, so only the release crosses upwards
        let opts = SolverOptions::new(1e-4, 0.5)
            .with_tolerances(1e-12, 1e-12)
            .with_reported_event("touch", Direction::Falling, move |_, x| x[0] + offset)
            .with_located_stop("release", Direction::Rising, move |_, x| {
                let h = x[0] + offset;
                if h < 0.0 {
                    k * h + c * x[1]
                } else {
                    -1.0
                }
            });
        let mut last = LastSample::default();
        let s = simulate(&sys, solver, &model.default_state(), 0.0, &opts, &mut last).unwrap();
        let touch = s
            .events
            .iter()
            .find(|e| e.name == "touch")
            .expect("touched");
        let StopReason::Event { t: t_release, .. } = s.stop else {
            panic!("{solver}: no release")
        };
        let e_touch = (touch.t - t0).abs();
        let e_duration = (t_release - touch.t - duration).abs();
        let restitution = s.x_final[1] / v0;
        let e_restitution = (restitution - v_out / v0).abs();
        eprintln!(
            "{} {solver}: touch {:.12} s ({e_touch:.1e}), contact {:.12} s ({e_duration:.1e}), \
             restitution {restitution:.10} ({e_restitution:.1e}), {} RHS",
            model.name(),
            touch.t,
            t_release - touch.t,
            s.rhs_evaluations
        );
        assert!(e_touch < 1e-9, "{solver}: touch at {} vs {t0}", touch.t);
        assert!(
            e_duration < 1e-8,
            "{solver}: contact {} vs {duration}",
            t_release - touch.t
        );
        assert!(
            e_restitution < 1e-8,
            "{solver}: restitution {restitution} vs {}",
            v_out / v0
        );
    }
}

#[test]
fn a_dropped_mass_leaves_a_linear_contact_when_and_as_fast_as_the_closed_form_says() {
    let model = contact_drop::Model::default();
    let p = &model.params;
    drop_against_the_closed_form(&model, 0.0, p.g, p.m, p.k, p.c);
}

#[test]
fn the_same_on_a_tilted_plane_in_a_spatial_model() {
    let model = contact_drop_spatial::Model::default();
    let p = &model.params;
    drop_against_the_closed_form(&model, 0.08, p.g, p.m, p.k, p.c);
}

#[test]
fn a_block_at_rest_on_four_contacts_carries_its_weight_under_its_centre_of_mass() {
    let model = contact_box::Model::default();
    let p = &model.params;
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![])).unwrap();
    // settle with the stiff solver, then polish the rest state by Newton's method on
    // the accelerations (y and the angle; at rest friction exerts nothing, so x is free)
    let opts = SolverOptions::new(1e-4, 2.0).with_tolerances(1e-10, 1e-10);
    let mut traj = Trajectory::new();
    simulate(
        &sys,
        SolverKind::Radau5,
        &model.default_state(),
        0.0,
        &opts,
        &mut traj,
    )
    .unwrap();
    let mut x = traj.states.last().unwrap().clone();
    assert!(x[3..6].iter().all(|v| v.abs() < 1e-3), "not settled: {x:?}");
    x[3..6].fill(0.0);
    let n = x.len();
    let mut jac = nalgebra::DMatrix::zeros(n, n);
    let mut dx = vec![0.0; n];
    for _ in 0..20 {
        sys.rhs(0.0, &x, &mut dx).unwrap();
        if dx[4].abs() < 1e-13 && dx[5].abs() < 1e-13 {
            break;
        }
        assert!(sys.jacobian(0.0, &x, &mut jac).unwrap());
        // d(y'', theta'')/d(y, theta)
        let a = nalgebra::Matrix2::new(jac[(4, 1)], jac[(4, 2)], jac[(5, 1)], jac[(5, 2)]);
        let step = a
            .lu()
            .solve(&nalgebra::Vector2::new(-dx[4], -dx[5]))
            .unwrap();
        x[1] += step[0];
        x[2] += step[1];
    }
    sys.rhs(0.0, &x, &mut dx).unwrap();
    assert!(
        dx[3..6].iter().all(|v| v.abs() < 1e-12),
        "not at rest: {dx:?}"
    );
    let names = model.output_names();
    let mut out = vec![0.0; names.len()];
    model.outputs(0.0, &x, &[], &mut out).unwrap();
    let at = |n: &str| out[names.iter().position(|m| m == n).unwrap()];
    let weight = p.m * p.g;
    eprintln!(
        "block at rest: grf ({:e}, {}) N against weight {weight} N; cop x {} vs com {}",
        at("grf_x"),
        at("grf_y"),
        at("cop_x"),
        x[0]
    );
    assert!(
        (at("grf_y") - weight).abs() < 1e-9,
        "{} vs {weight}",
        at("grf_y")
    );
    assert!(at("grf_x").abs() < 1e-9);
    assert!(
        (at("cop_x") - x[0]).abs() < 1e-9,
        "{} vs {}",
        at("cop_x"),
        x[0]
    );
    // each contact's force is its normal force along the plane's normal (no friction at rest)
    let fn_sum: f64 = ["a", "b", "c", "d"]
        .iter()
        .map(|c| at(&format!("corner_{c}_Fn")))
        .sum();
    assert!((fn_sum - weight).abs() < 1e-9);
}

#[test]
fn contact_jacobians_equal_differences() {
    let models: Vec<(&str, Box<dyn Model>)> = vec![
        ("contact_box", Box::new(contact_box::Model::default())),
        ("drop_landing", {
            // excited below full activation: at A = 1 the activation clamp is a kink,
            // which differences straddle (the muscles' Jacobian test covers A < 1)
            let mut m = drop_landing::Model::default();
            m.params.u_exc = 0.8;
            Box::new(m)
        }),
    ];
    for (name, m) in models {
        let sys = ModelSystem::new(
            m.as_ref(),
            Inputs::Constant(vec![0.0; m.input_names().len()]),
        )
        .unwrap();
        let t_end = m.default_settings().t_end;
        let opts = SolverOptions::new(1e-4, t_end)
            .with_tolerances(1e-9, 1e-9)
            .with_output_interval(t_end / 40.0);
        let mut traj = Trajectory::new();
        simulate(
            &sys,
            SolverKind::Radau5,
            &m.default_state(),
            0.0,
            &opts,
            &mut traj,
        )
        .unwrap();
        let mut worst = 0.0f64;
        for (t, x) in traj.times.iter().zip(&traj.states).skip(1) {
            let err = common::jacobian::jacobian_error(&sys, *t, x).expect("a generated Jacobian");
            assert!(err < 1e-6, "{name}: Jacobian off by {err:e} at t = {t}");
            worst = worst.max(err);
        }
        eprintln!(
            "{name}: {} states, worst scaled Jacobian difference {worst:e}",
            traj.len() - 1
        );
    }
}

/// The drop landing to 0.4 s by radau5 and dopri5 at the same tolerance, against a
/// tight reference: with the shipped friction (Falisse et al.'s transition velocity of
/// 0.2 m/s) radau5 is the more accurate with fewer evaluations; with Simbody's default of
/// 0.01 m/s (the stiffer regularisation) dopri5 is stability-limited and needs more than
/// ten times radau5's evaluations (docs/performance.md has both sweeps).
#[test]
fn the_stiff_solver_lands_the_leg_with_fewer_evaluations_than_dopri5() {
    for (v_transition, ratio) in [(0.2, 1), (0.01, 10)] {
        let mut m = drop_landing::Model::default();
        m.params.v_transition = v_transition;
        let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
        let x0 = m.default_state();
        let run = |solver, opts: &SolverOptions| {
            let mut last = LastSample::default();
            let s = simulate(&sys, solver, &x0, 0.0, opts, &mut last).unwrap();
            (last.x, s.rhs_evaluations)
        };
        let reference = run(
            SolverKind::Radau5,
            &SolverOptions::new(1e-6, 0.4).with_tolerances(1e-12, 1e-12),
        )
        .0;
        // y, hip and knee angles
        let error = |x: &[f64]| {
            x.iter()
                .zip(&reference)
                .take(3)
                .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
        };
        let tol = SolverOptions::new(1e-4, 0.4).with_tolerances(1e-6, 1e-6);
        let (xr, nr) = run(SolverKind::Radau5, &tol);
        let (xd, nd) = run(SolverKind::Dopri5, &tol);
        eprintln!(
            "drop landing, transition velocity {v_transition} m/s, tolerance 1e-6: radau5 {nr} RHS, \
             error {:.1e}; dopri5 {nd} RHS, error {:.1e}",
            error(&xr),
            error(&xd)
        );
        assert!(
            error(&xr) <= error(&xd) && error(&xd) < 1e-5,
            "{v_transition}"
        );
        assert!(
            nd > ratio * nr,
            "{v_transition}: dopri5 {nd} against radau5 {nr}"
        );
    }
}

/// The drop landing to 0.4 s with the shipped friction (0.2 m/s): for each dopri5 run at
/// tolerance 1e-3, 1e-4 and 1e-5, the cheapest bdf run of the same sweep that is at least as
/// accurate.  Measured: 12.2x, 10.5x and 10.1x fewer evaluations (docs/performance.md);
/// asserted with a margin for rounding changes of the generated code, 8x.
#[test]
fn bdf_lands_the_leg_with_ten_times_fewer_evaluations_than_dopri5_at_moderate_accuracy() {
    let m = drop_landing::Model::default();
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let x0 = m.default_state();
    let run = |solver, tol: f64| {
        let opts = SolverOptions::new(1e-4, 0.4).with_tolerances(tol, tol);
        let mut last = LastSample::default();
        let s = simulate(&sys, solver, &x0, 0.0, &opts, &mut last).unwrap();
        (last.x, s.rhs_evaluations)
    };
    let reference = {
        let opts = SolverOptions::new(1e-6, 0.4).with_tolerances(1e-12, 1e-12);
        let mut last = LastSample::default();
        simulate(&sys, SolverKind::Radau5, &x0, 0.0, &opts, &mut last).unwrap();
        last.x
    };
    let error = |x: &[f64]| {
        x.iter()
            .zip(&reference)
            .take(3)
            .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
    };
    let bdf: Vec<(f64, usize)> = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7]
        .iter()
        .map(|&tol| {
            let (x, n) = run(SolverKind::Bdf, tol);
            (error(&x), n)
        })
        .collect();
    for tol in [1e-3, 1e-4, 1e-5] {
        let (x, nd) = run(SolverKind::Dopri5, tol);
        let ed = error(&x);
        let nb = bdf
            .iter()
            .filter(|(e, _)| *e <= ed)
            .map(|(_, n)| *n)
            .min()
            .expect("a bdf run at least as accurate");
        let ratio = nd as f64 / nb as f64;
        eprintln!("dopri5 at {tol:e}: error {ed:.1e}, {nd} RHS; bdf as accurate: {nb} RHS ({ratio:.1}x fewer)");
        assert!(ratio > 8.0, "dopri5 {nd} against bdf {nb} at error {ed:e}");
    }
}

/// The drop landing's declared events (`events { heel_strike, toe_strike }`) are
/// reported where the contacts' penetrations cross zero, and the run goes on.
#[test]
fn declared_events_report_the_contacts_onsets() {
    let m = drop_landing::Model::default();
    let sys = ModelSystem::new(&m, Inputs::Constant(vec![])).unwrap();
    let mut opts = SolverOptions::new(1e-4, 0.4).with_tolerances(1e-10, 1e-10);
    opts.events = biomotion::simulation::reported_events(&m);
    let mut traj = Trajectory::new();
    let s = simulate(
        &sys,
        SolverKind::Radau5,
        &m.default_state(),
        0.0,
        &opts,
        &mut traj,
    )
    .unwrap();
    assert_eq!(s.stop, StopReason::EndTime);
    let names = m.output_names();
    let mut out = vec![0.0; names.len()];
    for contact in ["heel", "toe"] {
        let e = s
            .events
            .iter()
            .find(|e| e.name == format!("{contact}_strike"))
            .unwrap_or_else(|| panic!("no {contact} strike in {:?}", s.events));
        assert_eq!(e.crossing, biomotion::runtime::events::Crossing::Rising);
        // the state there, from a run that stops at the same located crossing
        let mut stop = SolverOptions::new(1e-4, 0.4).with_tolerances(1e-10, 1e-10);
        let i = m.event_names().iter().position(|n| *n == e.name).unwrap();
        let mm = m.clone();
        stop = stop.with_located_stop("strike", Direction::Rising, move |_, x| {
            let mut v = vec![0.0; mm.event_names().len()];
            mm.event_values(x, &mut v).unwrap();
            v[i]
        });
        let mut last = LastSample::default();
        let s2 = simulate(
            &sys,
            SolverKind::Radau5,
            &m.default_state(),
            0.0,
            &stop,
            &mut last,
        )
        .unwrap();
        m.outputs(s2.t_final, &s2.x_final, &[], &mut out).unwrap();
        let depth = out[names
            .iter()
            .position(|n| *n == format!("{contact}_depth"))
            .unwrap()];
        eprintln!(
            "{contact} strike at {:.9} s (reported {:.9} s), penetration there {depth:e} m",
            s2.t_final, e.t
        );
        assert!(
            depth.abs() < 1e-9,
            "{contact}: penetration {depth} at its strike"
        );
        assert!((s2.t_final - e.t).abs() < 1e-9);
    }
}

/// Sixteen contact spheres with friction under a block on a free joint
/// (`tests/models/contact_grid.rs`), dropped tilted and sliding: at every sample of a
/// radau5 run the summed contact force (`grf_*`) is the block's mass times its centre
/// of mass's acceleration less its weight (Newton's second law: the acceleration from
/// the state derivative, the forces from the outputs), the generated Jacobian equals
/// differences, and the block comes to rest carrying its weight.
#[test]
fn sixteen_contacts_under_a_free_block_obey_newton_and_the_jacobian() {
    let model = contact_grid::Model::default();
    let p = &model.params;
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![])).unwrap();
    let opts = SolverOptions::new(1e-4, 1.0)
        .with_tolerances(1e-8, 1e-8)
        .with_output_interval(0.02);
    let mut traj = Trajectory::new();
    let summary = simulate(
        &sys,
        SolverKind::Radau5,
        &model.default_state(),
        0.0,
        &opts,
        &mut traj,
    )
    .unwrap();
    let names = model.output_names();
    let at = |out: &[f64], n: &str| out[names.iter().position(|m| m == n).unwrap()];
    let (mut worst_newton, mut worst_jac, mut touching) = (0.0f64, 0.0f64, 0);
    for (t, x) in traj.times.iter().zip(&traj.states) {
        let mut dx = vec![0.0; x.len()];
        sys.rhs(*t, x, &mut dx).unwrap();
        let mut out = vec![0.0; names.len()];
        model.outputs(*t, x, &[], &mut out).unwrap();
        // the free joint's first speeds are the origin's (the centre of mass's) velocity
        // in ground components: their rates are its acceleration (nq = 7)
        let a = [dx[7], dx[8], dx[9]];
        let grf = [at(&out, "grf_x"), at(&out, "grf_y"), at(&out, "grf_z")];
        let expect = [p.m * a[0], p.m * (a[1] + p.g), p.m * a[2]];
        let scale = p.m * p.g;
        for i in 0..3 {
            worst_newton = worst_newton.max((grf[i] - expect[i]).abs() / scale);
        }
        if grf[1] > 0.05 * p.m * p.g {
            touching += 1;
        } else if *t == 0.0 {
            // Simbody's smooth onset pushes a little before contact (0.3 % of the weight
            // at the start, 2 cm above the ground): far less than the weight
            assert!(grf[1] < 0.01 * p.m * p.g, "touching at the start: {grf:?}");
        }
        if *t > 0.0 {
            let err = common::jacobian::jacobian_error(&sys, *t, x).expect("a generated Jacobian");
            worst_jac = worst_jac.max(err);
        }
    }
    eprintln!(
        "contact_grid: {} samples ({touching} touching), Newton within {worst_newton:e} of the weight, Jacobian within {worst_jac:e}; {} steps, {} RHS, {} Jacobians",
        traj.len(),
        summary.steps,
        summary.rhs_evaluations,
        summary.jacobian_evaluations
    );
    assert!(
        touching > 20 && touching < traj.len(),
        "the block lands: {touching} of {} samples touching",
        traj.len()
    );
    assert!(
        worst_newton < 1e-10,
        "Newton's law off by {worst_newton:e} of the weight"
    );
    assert!(worst_jac < 1e-6, "Jacobian off by {worst_jac:e}");
    // at rest at the end: the contacts carry the weight
    let x = traj.states.last().unwrap();
    let mut out = vec![0.0; names.len()];
    model.outputs(1.0, x, &[], &mut out).unwrap();
    let sum_fn: f64 = (0..4)
        .flat_map(|i| (0..4).map(move |j| format!("c{i}{j}_Fn")))
        .map(|n| at(&out, &n))
        .sum();
    assert!(
        (sum_fn - p.m * p.g).abs() < 1e-3 * p.m * p.g,
        "at rest the normal forces {sum_fn} carry the weight {}",
        p.m * p.g
    );
}
