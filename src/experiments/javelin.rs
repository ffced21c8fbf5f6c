//! Model 5, the javelin: one throw from release parameters `(theta0, theta0',
//! alpha0)`, the vacuum check against the projectile formula, and the optimal
//! release by Nelder-Mead simplex (the chapter's `fmins`) or simulated annealing.

use super::{
    fmt, model_with, run_model, state_series, write_figure, ExperimentError, ExperimentOptions,
    Report,
};
use crate::plot::{Figure, FigurePanel};
use crate::runtime::optimize::{
    nelder_mead, simulated_annealing, AnnealingOptions, InitialSimplex, NelderMeadOptions,
    OptimResult,
};
use crate::runtime::{Model, SolverKind, Trajectory};

/// Release speed (m/s) and height (m) of the chapter's javelin function.
pub const RELEASE_SPEED: f64 = 30.0;
pub const RELEASE_HEIGHT: f64 = 1.5;
/// The chapter's first throw and the simplex start.
pub const CHAPTER_RELEASE: [f64; 3] = [0.5, 0.0, 0.1];

/// How the landing point is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Landing {
    /// the listing's rule: x of the first step with y <= 0 (piecewise continuous in
    /// the release parameters)
    #[default]
    FirstStepBelowGround,
    /// linear interpolation to y = 0 between the last two steps
    Interpolated,
}

/// One throw.
#[derive(Debug, Clone)]
pub struct Throw {
    /// horizontal distance (m)
    pub distance: f64,
    /// flight time (s)
    pub flight_time: f64,
    pub trajectory: Trajectory,
}

/// The state `[x, y, theta, x', y', theta']` at release.
pub fn release_state(release: [f64; 3]) -> [f64; 6] {
    let [theta0, theta0_dot, alpha0] = release;
    let gamma0 = theta0 - alpha0;
    [
        0.0,
        RELEASE_HEIGHT,
        theta0,
        RELEASE_SPEED * gamma0.cos(),
        RELEASE_SPEED * gamma0.sin(),
        theta0_dot,
    ]
}

/// Throw `model` (the `javelin` model, possibly with changed parameters) with step `h`.
pub fn throw_with(
    model: &dyn Model,
    release: [f64; 3],
    h: f64,
    landing: Landing,
) -> Result<Throw, ExperimentError> {
    if release.iter().any(|v| !v.is_finite()) {
        return Err(ExperimentError::Option(format!(
            "release parameters must be finite, got {release:?}"
        )));
    }
    let out = run_model(
        model,
        SolverKind::SemiImplicitEuler,
        h,
        60.0,
        &release_state(release),
        &[],
    )?;
    if let Err(e) = &out.result {
        return Err(ExperimentError::Run(format!(
            "the throw {release:?} failed: {e}"
        )));
    }
    let tr = out.trajectory;
    let n = tr.len();
    let (t1, x1) = (tr.times[n - 1], &tr.states[n - 1]);
    if x1[1] > 0.0 {
        return Err(ExperimentError::Run(format!(
            "the javelin {release:?} did not land within 60 s"
        )));
    }
    let (distance, flight_time) = match landing {
        Landing::FirstStepBelowGround => (x1[0], t1),
        Landing::Interpolated if n >= 2 => {
            let (t0, x0) = (tr.times[n - 2], &tr.states[n - 2]);
            let s = x0[1] / (x0[1] - x1[1]);
            (x0[0] + s * (x1[0] - x0[0]), t0 + s * (t1 - t0))
        }
        Landing::Interpolated => (x1[0], t1),
    };
    Ok(Throw {
        distance,
        flight_time,
        trajectory: tr,
    })
}

/// Throw the declared `javelin` with the listing's step (0.01 s).
pub fn throw_distance(release: [f64; 3], landing: Landing) -> Result<Throw, ExperimentError> {
    let m = model_with("javelin", &[])?;
    let h = m.default_settings().step;
    throw_with(m.as_ref(), release, h, landing)
}

pub fn throw(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("javelin", &[])?;
    let t = throw_with(
        m.as_ref(),
        CHAPTER_RELEASE,
        0.01,
        Landing::FirstStepBelowGround,
    )?;
    let ti = throw_with(m.as_ref(), CHAPTER_RELEASE, 0.01, Landing::Interpolated)?;
    let path: Vec<(f64, f64)> = t.trajectory.states.iter().map(|x| (x[0], x[1])).collect();
    let deg = 180.0 / std::f64::consts::PI;
    Ok(Report {
        title: "javelin([0.5 0 0.1]): theta0 = 0.5 rad, theta0' = 0, alpha0 = 0.1 rad, 30 m/s from 1.5 m (semi-implicit Euler, h = 0.01 s)".into(),
        header: vec!["landing rule".into(), "distance [m]".into(), "flight time [s]".into()],
        rows: vec![
            vec!["first step with y <= 0 (listing)".into(), fmt(t.distance, 3), fmt(t.flight_time, 2)],
            vec!["interpolated to y = 0".into(), fmt(ti.distance, 3), fmt(ti.flight_time, 3)],
        ],
        files: vec![
            write_figure(&o.out_dir, "javelin-throw.png", &Figure {
                title: "Javelin flight from release [0.5 0 0.1]".into(),
                x_label: "horizontal distance x [m]".into(),
                legend_title: "flight".into(),
                panels: vec![FigurePanel { y_label: "height y [m]".into(), series: vec![("centre of mass".into(), path)] }],
            })?,
            write_figure(&o.out_dir, "javelin-throw-angles.png", &Figure {
                title: "Javelin orientation during the throw".into(),
                x_label: "time [s]".into(),
                legend_title: "angle".into(),
                panels: vec![FigurePanel { y_label: "angle [deg]".into(), series: vec![("theta".into(), state_series(m.as_ref(), &t.trajectory, "theta", deg)?)] }],
            })?,
        ],
        ..Default::default()
    })
}

/// The projectile's range from the release without air: `v cos(g0) t`, with
/// `t = (v sin(g0) + sqrt(v^2 sin(g0)^2 + 2 g y0)) / g`.
pub fn vacuum_range(release: [f64; 3], g: f64) -> f64 {
    let gamma0 = release[0] - release[2];
    let (vx, vy) = (RELEASE_SPEED * gamma0.cos(), RELEASE_SPEED * gamma0.sin());
    vx * (vy + (vy * vy + 2.0 * g * RELEASE_HEIGHT).sqrt()) / g
}

pub fn vacuum(_o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("javelin", &[("c_L", 0.0), ("c_D", 0.0), ("c_M", 0.0)])?;
    let exact = vacuum_range(CHAPTER_RELEASE, m.param("g").unwrap_or(9.81));
    let mut r = Report {
        title: format!("Javelin without air, release [0.5 0 0.1]: projectile range {exact:.4} m"),
        header: vec![
            "h [s]".into(),
            "listing rule [m]".into(),
            "error".into(),
            "interpolated [m]".into(),
            "error".into(),
        ],
        ..Default::default()
    };
    for h in [0.01, 0.005, 0.0025, 0.00125] {
        let a = throw_with(
            m.as_ref(),
            CHAPTER_RELEASE,
            h,
            Landing::FirstStepBelowGround,
        )?;
        let b = throw_with(m.as_ref(), CHAPTER_RELEASE, h, Landing::Interpolated)?;
        r.rows.push(vec![
            fmt(h, 5),
            fmt(a.distance, 4),
            format!("{:.2e}", a.distance - exact),
            fmt(b.distance, 4),
            format!("{:.2e}", b.distance - exact),
        ]);
    }
    r.notes
        .push("semi-implicit Euler is first order: the interpolated error halves with h".into());
    Ok(r)
}

/// `-distance` (the listing's objective for minimisation); throws that fail are
/// infeasible (+inf).
pub fn objective(landing: Landing) -> impl Fn(&[f64]) -> f64 + Sync {
    let model = model_with("javelin", &[]).ok();
    move |p: &[f64]| match (&model, p) {
        (Some(m), [a, b, c]) => throw_with(m.as_ref(), [*a, *b, *c], 0.01, landing)
            .map(|t| -t.distance)
            .unwrap_or(f64::INFINITY),
        _ => f64::INFINITY,
    }
}

/// Nelder-Mead from `start` with Matlab's initial simplex (the chapter's `fmins`).
pub fn optimize_simplex(start: [f64; 3], landing: Landing) -> Result<OptimResult, ExperimentError> {
    let f = objective(landing);
    let opts = NelderMeadOptions {
        initial_simplex: InitialSimplex::Matlab,
        max_iterations: 2000,
        f_tolerance: 1e-6,
    };
    nelder_mead(&f, &start, &opts).map_err(|e| ExperimentError::Run(e.to_string()))
}

/// Simulated annealing over a box of plausible releases, seeded, then a simplex
/// polish from its best point.
pub fn optimize_annealing(
    seed: u64,
    landing: Landing,
) -> Result<(OptimResult, OptimResult), ExperimentError> {
    let f = objective(landing);
    let opts = AnnealingOptions {
        seed,
        initial_temperature: 5.0,
        max_iterations: 3000,
        step: vec![0.15, 0.5, 0.1],
        bounds: Some(vec![(0.0, 1.4), (-2.0, 2.0), (-0.6, 0.6)]),
        ..AnnealingOptions::default()
    };
    let sa = simulated_annealing(&f, &CHAPTER_RELEASE, &opts)
        .map_err(|e| ExperimentError::Run(e.to_string()))?;
    let polish = optimize_simplex([sa.x[0], sa.x[1], sa.x[2]], landing)?;
    Ok((sa, polish))
}

fn release_row(label: &str, r: &OptimResult) -> Vec<String> {
    let deg = 180.0 / std::f64::consts::PI;
    vec![
        label.into(),
        fmt(r.x[0] * deg, 2),
        fmt(r.x[1] * deg, 2),
        fmt(r.x[2] * deg, 2),
        fmt(-r.f, 3),
        r.evaluations.to_string(),
    ]
}

pub fn optimize(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let mut r = Report {
        title: "Javelin: optimal release (chapter: theta0 = 33.4 deg, theta0' = 0.16 deg/s, alpha0 = -3.7 deg)".into(),
        header: vec!["method".into(), "theta0 [deg]".into(), "theta0' [deg/s]".into(), "alpha0 [deg]".into(), "distance [m]".into(), "evaluations".into()],
        ..Default::default()
    };
    let start = throw_distance(CHAPTER_RELEASE, Landing::FirstStepBelowGround)?;
    r.notes
        .push(format!("start [0.5 0 0.1]: {:.3} m", start.distance));
    match o.method.as_str() {
        "simplex" => {
            let res = optimize_simplex(CHAPTER_RELEASE, Landing::FirstStepBelowGround)?;
            r.notes.push(format!("termination: {}", res.termination));
            r.rows.push(release_row("simplex from [0.5 0 0.1]", &res));
        }
        "annealing" => {
            let (sa, polish) = optimize_annealing(o.seed, Landing::FirstStepBelowGround)?;
            r.rows
                .push(release_row(&format!("annealing, seed {}", o.seed), &sa));
            r.rows.push(release_row("then simplex", &polish));
        }
        other => {
            return Err(ExperimentError::Option(format!(
                "unknown method `{other}`; use `simplex` or `annealing`"
            )))
        }
    }
    Ok(r)
}
