//! Model 1, the cyclist (Listing 1): the printed run, drag at altitude, the step-size
//! study against the exact solution, and exercises 1-3.

use super::{
    fmt, model_with, run_model, state_series, write_csv, write_figure, ExperimentError,
    ExperimentOptions, Report,
};
use crate::plot::{Figure, FigurePanel};
use crate::runtime::{Model, SolverKind};

/// `v_ss = sqrt(m g sin(theta) / k)` (eq. 4) for the model's parameters, with a
/// constant propulsive force `f_pedal` added to the slope force.
pub fn steady_speed(model: &dyn Model, f_pedal: f64) -> Result<f64, ExperimentError> {
    let p = |n: &str| {
        model.param(n).map_err(|cause| ExperimentError::Model {
            model: model.name().into(),
            cause,
        })
    };
    Ok(((p("m")? * p("g")? * p("theta")?.sin() + f_pedal) / p("k")?).sqrt())
}

/// The exact speed `v(t) = v_ss tanh(g sin(theta) t / v_ss)` of eq. (3) from rest.
pub fn exact_speed(model: &dyn Model, t: f64) -> Result<f64, ExperimentError> {
    let vss = steady_speed(model, 0.0)?;
    let a = model.param("g").unwrap_or(f64::NAN) * model.param("theta").unwrap_or(f64::NAN).sin();
    Ok(vss * (a * t / vss).tanh())
}

/// Speeds `(t, v)` of a forward-Euler run with step `h` to 120 s (the listing).
pub fn euler_speeds(model: &dyn Model, h: f64) -> Result<Vec<(f64, f64)>, ExperimentError> {
    let o = run_model(
        model,
        SolverKind::Euler,
        h,
        120.0,
        &model.default_state(),
        &[],
    )?;
    state_series(model, &o.trajectory, "x_dot", 1.0)
}

/// Largest speed error of a forward-Euler run with step `h` against the exact
/// solution, absolute (m/s) and relative to the exact speed at that time
/// (t > 0), over the listing's 120 s.
pub fn max_error(model: &dyn Model, h: f64) -> Result<(f64, f64), ExperimentError> {
    let mut abs: f64 = 0.0;
    let mut rel: f64 = 0.0;
    for (t, v) in euler_speeds(model, h)? {
        let e = exact_speed(model, t)?;
        let d = if v.is_finite() {
            (v - e).abs()
        } else {
            f64::INFINITY
        };
        abs = abs.max(d);
        if t > 0.0 {
            rel = rel.max(d / e);
        }
    }
    Ok((abs, rel))
}

/// The first time after which the speed stays within `tol` (relative) of `v_ss`.
pub fn settling_time(series: &[(f64, f64)], vss: f64, tol: f64) -> Option<f64> {
    let mut t_in = None;
    for &(t, v) in series {
        if (v - vss).abs() <= tol * vss {
            t_in.get_or_insert(t);
        } else {
            t_in = None;
        }
    }
    t_in
}

pub fn printed(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("cyclist", &[])?;
    let coarse = euler_speeds(m.as_ref(), 20.0)?;
    let fine = euler_speeds(m.as_ref(), 0.01)?;
    let mut r = Report {
        title: "Cyclist, Listing 1: forward Euler, k = 0.15, theta = 10 deg (printed h = 20 s; the text's h = 0.01 s)".into(),
        header: vec!["t [s]".into(), "v, h = 20 s".into(), "v, h = 0.01 s".into(), "exact".into()],
        ..Default::default()
    };
    for &(t, v) in &coarse {
        let vf = fine
            .iter()
            .find(|p| (p.0 - t).abs() < 1e-6)
            .map(|p| p.1)
            .unwrap_or(f64::NAN);
        r.rows.push(vec![
            fmt(t, 0),
            fmt(v, 3),
            fmt(vf, 3),
            fmt(exact_speed(m.as_ref(), t)?, 3),
        ]);
    }
    let vss = steady_speed(m.as_ref(), 0.0)?;
    r.notes.push(format!(
        "steady state v_ss = sqrt(m g sin(theta) / k) = {vss:.3} m/s (the chapter: \"just over 29 m/s\")"
    ));
    let ex: Vec<(f64, f64)> = fine
        .iter()
        .map(|&(t, _)| (t, exact_speed(m.as_ref(), t).unwrap_or(f64::NAN)))
        .collect();
    r.files.push(write_figure(
        &o.out_dir,
        "cyclist-printed.png",
        &Figure {
            title: "Cyclist coasting downhill (Listing 1)".into(),
            x_label: "time [s]".into(),
            legend_title: "speed".into(),
            panels: vec![FigurePanel {
                y_label: "speed [m/s]".into(),
                series: vec![
                    ("Euler h = 20 s".into(), coarse.clone()),
                    ("Euler h = 0.01 s".into(), fine),
                    ("exact".into(), ex),
                ],
            }],
        },
    )?);
    Ok(r)
}

pub fn drag_at_altitude(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let mut r = Report {
        title:
            "Cyclist: air drag at sea level (k = 0.15) and at 1000 m (k = 0.135), Euler h = 0.01 s"
                .into(),
        header: vec![
            "k [N s^2/m^2]".into(),
            "v_ss [m/s]".into(),
            "v(120 s)".into(),
            "within 1% after [s]".into(),
            "within 0.1% after [s]".into(),
        ],
        ..Default::default()
    };
    let mut series = Vec::new();
    let mut cols = Vec::new();
    for k in [0.15, 0.135] {
        let m = model_with("cyclist", &[("k", k)])?;
        let v = euler_speeds(m.as_ref(), 0.01)?;
        let vss = steady_speed(m.as_ref(), 0.0)?;
        let s1 = settling_time(&v, vss, 0.01).unwrap_or(f64::NAN);
        let s2 = settling_time(&v, vss, 0.001).unwrap_or(f64::NAN);
        r.rows.push(vec![
            fmt(k, 3),
            fmt(vss, 3),
            fmt(v.last().map(|p| p.1).unwrap_or(f64::NAN), 3),
            fmt(s1, 1),
            fmt(s2, 1),
        ]);
        if cols.is_empty() {
            cols.push(("t", v.iter().map(|p| p.0).collect::<Vec<_>>()));
        }
        cols.push((
            if k == 0.15 { "v_k0.15" } else { "v_k0.135" },
            v.iter().map(|p| p.1).collect(),
        ));
        series.push((format!("k = {k}"), v));
    }
    r.notes
        .push("10% less drag raises the steady speed by 1/sqrt(0.9) - 1 = 5.4%".into());
    r.files
        .push(write_csv(&o.out_dir, "cyclist-altitude-k.csv", &cols)?);
    r.files.push(write_figure(
        &o.out_dir,
        "cyclist-altitude-k.png",
        &Figure {
            title: "Cyclist: speed with k = 0.15 and k = 0.135 (1000 m)".into(),
            x_label: "time [s]".into(),
            legend_title: "drag".into(),
            panels: vec![FigurePanel {
                y_label: "speed [m/s]".into(),
                series,
            }],
        },
    )?);
    Ok(r)
}

pub fn step_size(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("cyclist", &[])?;
    let mut r = Report {
        title: "Cyclist step-size study (Fig. 4.9.3): forward Euler against v_ss tanh(g sin(theta) t / v_ss)".into(),
        header: vec!["h [s]".into(), "max |error| [m/s]".into(), "max relative error".into(), "v(120 s)".into()],
        ..Default::default()
    };
    let mut series = Vec::new();
    for h in [0.01, 2.0, 10.0, 20.0] {
        let (abs, rel) = max_error(m.as_ref(), h)?;
        let v = euler_speeds(m.as_ref(), h)?;
        r.rows.push(vec![
            fmt(h, 2),
            fmt(abs, 4),
            format!("{:.2}%", 100.0 * rel),
            fmt(v.last().map(|p| p.1).unwrap_or(f64::NAN), 3),
        ]);
        series.push((format!("h = {h} s"), v));
    }
    let lin = linear_time_constant(m.as_ref())?;
    r.notes.push(format!(
        "smallest time constant at v_ss: m / (2 k v_ss) = {lin:.2} s; forward Euler is unstable for h > 2 x {lin:.2} = {:.2} s (h = 20 s oscillates with growing amplitude: \"no longer converges\")",
        2.0 * lin
    ));
    let ex: Vec<(f64, f64)> = (0..=1200)
        .map(|i| {
            let t = i as f64 * 0.1;
            (t, exact_speed(m.as_ref(), t).unwrap_or(f64::NAN))
        })
        .collect();
    series.push(("exact".into(), ex));
    r.files.push(write_figure(
        &o.out_dir,
        "cyclist-step-size.png",
        &Figure {
            title: "Cyclist: forward Euler with h = 0.01, 2, 10, 20 s (Fig. 4.9.3)".into(),
            x_label: "time [s]".into(),
            legend_title: "step".into(),
            panels: vec![FigurePanel {
                y_label: "speed [m/s]".into(),
                series,
            }],
        },
    )?);
    Ok(r)
}

/// `m / (2 k v_ss)`: the time constant of eq. (3) linearised at the steady state.
pub fn linear_time_constant(model: &dyn Model) -> Result<f64, ExperimentError> {
    let vss = steady_speed(model, 0.0)?;
    Ok(model.param("m").unwrap_or(f64::NAN) / (2.0 * model.param("k").unwrap_or(f64::NAN) * vss))
}

/// Exercise 1: the largest `h` whose forward-Euler run stays within `tol`
/// (relative) of the exact speed at every step over 120 s.  Scans h in steps of
/// 0.05 s for the first failure, then bisects between the last pass and it.
pub fn largest_accurate_step(model: &dyn Model, tol: f64) -> Result<f64, ExperimentError> {
    let ok = |h: f64| -> Result<bool, ExperimentError> { Ok(max_error(model, h)?.1 <= tol) };
    let mut lo = 0.01;
    if !ok(lo)? {
        return Err(ExperimentError::Run(format!(
            "even h = {lo} s exceeds {tol}"
        )));
    }
    let mut hi = lo;
    while hi < 60.0 {
        let next = hi + 0.05;
        if !ok(next)? {
            hi = next;
            break;
        }
        lo = next;
        hi = next;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if ok(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

pub fn max_step(_o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("cyclist", &[])?;
    let h = largest_accurate_step(m.as_ref(), 0.05)?;
    let (abs, rel) = max_error(m.as_ref(), h)?;
    let (_, rel_above) = max_error(m.as_ref(), h * 1.01)?;
    Ok(Report {
        title:
            "Exercise 1: the largest forward-Euler step with at most 5% speed error at every time"
                .into(),
        header: vec![
            "h [s]".into(),
            "max relative error".into(),
            "max |error| [m/s]".into(),
            "error at 1.01 h".into(),
        ],
        rows: vec![vec![
            fmt(h, 4),
            format!("{:.3}%", 100.0 * rel),
            fmt(abs, 4),
            format!("{:.3}%", 100.0 * rel_above),
        ]],
        notes: vec![
            "relative to the exact speed at the same time, every step of the 120 s run".into(),
        ],
        ..Default::default()
    })
}

/// Steady speed at constant power: the positive root of `k v^3 - m g sin(theta) v - P = 0`
/// (above the cap speed `P / F_cap`), by Newton from the coasting speed.
pub fn steady_speed_power(model: &dyn Model) -> Result<f64, ExperimentError> {
    let p = |n: &str| model.param(n).unwrap_or(f64::NAN);
    let (k, w, pw) = (p("k"), p("m") * p("g") * p("theta").sin(), p("P"));
    let mut v = (w / k).sqrt() + 1.0;
    for _ in 0..100 {
        let f = k * v * v * v - w * v - pw;
        let d = 3.0 * k * v * v - w;
        v -= f / d;
    }
    Ok(v)
}

pub fn pedalling(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let mut r = Report {
        title: "Exercise 2: pedalling downhill (RK4, h = 0.01 s)".into(),
        header: vec![
            "case".into(),
            "v(120 s) [m/s]".into(),
            "v_ss analytic".into(),
            "within 1% after [s]".into(),
        ],
        ..Default::default()
    };
    let mut series = Vec::new();
    let coast = model_with("cyclist", &[])?;
    for f in [0.0, 50.0] {
        let out = run_model(
            coast.as_ref(),
            SolverKind::Rk4,
            0.01,
            120.0,
            &coast.default_state(),
            &[f],
        )?;
        let v = state_series(coast.as_ref(), &out.trajectory, "x_dot", 1.0)?;
        let vss = steady_speed(coast.as_ref(), f)?;
        r.rows.push(vec![
            format!("constant force {f} N"),
            fmt(v.last().unwrap().1, 3),
            fmt(vss, 3),
            fmt(settling_time(&v, vss, 0.01).unwrap_or(f64::NAN), 1),
        ]);
        series.push((format!("force {f} N"), v));
    }
    let pm = model_with("cyclist_power", &[])?;
    let out = run_model(
        pm.as_ref(),
        SolverKind::Rk4,
        0.01,
        120.0,
        &pm.default_state(),
        &[],
    )?;
    let v = state_series(pm.as_ref(), &out.trajectory, "x_dot", 1.0)?;
    let vss = steady_speed_power(pm.as_ref())?;
    r.rows.push(vec![
        format!(
            "power {} W, cap {} N",
            pm.param("P").unwrap_or(f64::NAN),
            pm.param("F_cap").unwrap_or(f64::NAN)
        ),
        fmt(v.last().unwrap().1, 3),
        fmt(vss, 3),
        fmt(settling_time(&v, vss, 0.01).unwrap_or(f64::NAN), 1),
    ]);
    series.push(("power 200 W".into(), v));
    r.notes.push("constant force: v_ss = sqrt((m g sin(theta) + F) / k); constant power: k v^3 = m g sin(theta) v + P; the cap F_cap applies below v = P / F_cap".into());
    r.files.push(write_figure(
        &o.out_dir,
        "cyclist-pedalling.png",
        &Figure {
            title: "Cyclist pedalling (exercise 2)".into(),
            x_label: "time [s]".into(),
            legend_title: "propulsion".into(),
            panels: vec![FigurePanel {
                y_label: "speed [m/s]".into(),
                series,
            }],
        },
    )?);
    Ok(r)
}

pub fn altitude(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let sea = model_with("cyclist", &[])?;
    let alt = model_with("cyclist_altitude", &[])?;
    let a = run_model(
        alt.as_ref(),
        SolverKind::Rk4,
        0.01,
        120.0,
        &alt.default_state(),
        &[],
    )?;
    let b = run_model(
        sea.as_ref(),
        SolverKind::Rk4,
        0.01,
        120.0,
        &sea.default_state(),
        &[],
    )?;
    let va = state_series(alt.as_ref(), &a.trajectory, "x_dot", 1.0)?;
    let vb = state_series(sea.as_ref(), &b.trajectory, "x_dot", 1.0)?;
    let xa = state_series(alt.as_ref(), &a.trajectory, "x", 1.0)?;
    let p = |n: &str| alt.param(n).unwrap_or(f64::NAN);
    let z_end = p("z0") - xa.last().unwrap().1 * p("theta").sin();
    // the local steady speed at the final altitude, for comparison
    let k_end = p("k0") * (-z_end / p("H")).exp();
    let v_local = (p("m") * p("g") * p("theta").sin() / k_end).sqrt();
    let r = Report {
        title: "Exercise 3: drag k = k0 exp(-z / H) along the slope, from z0 = 1000 m (RK4, h = 0.01 s)".into(),
        header: vec!["case".into(), "v(120 s) [m/s]".into(), "x(120 s) [m]".into(), "altitude at 120 s [m]".into()],
        rows: vec![
            vec!["sea-level drag".into(), fmt(vb.last().unwrap().1, 3), fmt(b.x_final()[0], 1), "-".into()],
            vec!["altitude-dependent".into(), fmt(va.last().unwrap().1, 3), fmt(xa.last().unwrap().1, 1), fmt(z_end, 1)],
        ],
        notes: vec![format!("local steady speed at the final altitude: {v_local:.3} m/s (the speed follows it as the air thickens)")],
        files: vec![write_figure(&o.out_dir, "cyclist-altitude.png", &Figure {
            title: "Cyclist with altitude-dependent drag (exercise 3)".into(),
            x_label: "time [s]".into(),
            legend_title: "drag".into(),
            panels: vec![FigurePanel { y_label: "speed [m/s]".into(), series: vec![("sea level".into(), vb), ("k0 exp(-z/H)".into(), va)] }],
        })?],
    };
    Ok(r)
}
