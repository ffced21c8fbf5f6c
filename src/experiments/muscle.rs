//! Model 3, the muscle with imposed length (Listing 3): the shortening ramp of
//! Fig. 4.9.5 and, with the eccentric branch of exercise 6, a lengthening ramp.

use super::{
    fmt, model_with, output_series, run_default, state_series, write_csv, write_figure,
    ExperimentError, ExperimentOptions, Report,
};
use crate::plot::{Figure, FigurePanel};

/// Value of `series` at the sample nearest to `t`.
pub fn at(series: &[(f64, f64)], t: f64) -> f64 {
    series
        .iter()
        .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
        .map(|p| p.1)
        .unwrap_or(f64::NAN)
}

pub fn ramp(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("muscle_ramp", &[])?;
    let out = run_default(m.as_ref())?;
    let f = output_series(m.as_ref(), &out.trajectory, "F")?;
    let f0 = output_series(m.as_ref(), &out.trajectory, "F0")?;
    let lm = output_series(m.as_ref(), &out.trajectory, "L_m")?;
    let lce = state_series(m.as_ref(), &out.trajectory, "L_CE", 1.0)?;
    let ramp_min = f
        .iter()
        .filter(|p| p.0 > 1.0 && p.0 <= 2.0)
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    let r = Report {
        title: "Listing 3 (Fig. 4.9.5): vastus, A = 1, L_m = 0.31 m, shortening at 0.04 m/s from 1 s to 2 s, then 0.27 m (Euler, h = 1 ms)".into(),
        header: vec!["t [s]".into(), "F [N]".into(), "F0(L_CE) [N]".into(), "L_CE [m]".into(), "L_m [m]".into()],
        rows: [0.0, 0.1, 0.5, 1.0, 1.05, 1.2, 1.5, 2.0, 2.1, 2.5, 2.99]
            .iter()
            .map(|&t| vec![fmt(t, 2), fmt(at(&f, t), 1), fmt(at(&f0, t), 1), fmt(at(&lce, t), 5), fmt(at(&lm, t), 4)])
            .collect(),
        notes: vec![
            format!("ending: {}", out.ending()),
            format!("lowest force during the ramp: {ramp_min:.1} N (the sudden drop after 1 s: the SEE shortens, the CE cannot follow)"),
            "after 2 s the force recovers towards the isometric force of the final length (F = F0(L_CE) with V_CE -> 0)".into(),
        ],
        files: vec![
            write_csv(&o.out_dir, "muscle-ramp.csv", &[
                ("t", f.iter().map(|p| p.0).collect()),
                ("F", f.iter().map(|p| p.1).collect()),
                ("L_CE", lce.iter().map(|p| p.1).collect()),
                ("L_m", lm.iter().map(|p| p.1).collect()),
            ])?,
            write_figure(&o.out_dir, "muscle-ramp.png", &Figure {
                title: "Muscle force in an isokinetic shortening ramp (Listing 3, Fig. 4.9.5)".into(),
                x_label: "time [s]".into(),
                legend_title: "muscle".into(),
                panels: vec![
                    FigurePanel { y_label: "force [N]".into(), series: vec![("F".into(), f.clone()), ("F0(L_CE)".into(), f0)] },
                    FigurePanel { y_label: "length [m]".into(), series: vec![("L_m".into(), lm), ("L_CE".into(), lce)] },
                ],
            })?,
        ],
        ..Default::default()
    };
    Ok(r)
}

pub fn eccentric(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let m = model_with("muscle_eccentric", &[])?;
    let out = run_default(m.as_ref())?;
    let f = output_series(m.as_ref(), &out.trajectory, "F")?;
    let f0 = output_series(m.as_ref(), &out.trajectory, "F0")?;
    let v = output_series(m.as_ref(), &out.trajectory, "V_CE")?;
    let ratio: Vec<(f64, f64)> = f.iter().zip(&f0).map(|(a, b)| (a.0, a.1 / b.1)).collect();
    let peak = ratio
        .iter()
        .filter(|p| p.0 > 1.0 && p.0 <= 2.0)
        .map(|p| p.1)
        .fold(0.0, f64::max);
    // the listing's rule on the same protocol: abort at the first lengthening
    let abort_model = model_with("muscle_ramp", &[("v_ramp", -0.04)])?;
    let aborted = run_default(abort_model.as_ref())?;
    let rows: Vec<Vec<String>> = [0.5, 1.0, 1.05, 1.2, 1.5, 2.0, 2.2, 2.99]
        .iter()
        .map(|&t| {
            vec![
                fmt(t, 2),
                fmt(at(&f, t), 1),
                fmt(at(&f0, t), 1),
                fmt(at(&ratio, t), 3),
                fmt(at(&v, t), 4),
            ]
        })
        .collect();
    Ok(Report {
        title: "Exercise 6: eccentric branch (hyperbola to 1.5 F0, twice the concentric slope at 0), lengthening 0.04 m/s from 1 s to 2 s".into(),
        header: vec!["t [s]".into(), "F [N]".into(), "F0(L_CE) [N]".into(), "F / F0".into(), "V_CE [m/s]".into()],
        rows,
        notes: vec![
            format!("largest F / F0 while lengthening: {peak:.3} (bounded by 1.5)"),
            format!("with the listing's abort instead: {}", aborted.ending()),
        ],
        files: vec![write_figure(&o.out_dir, "muscle-eccentric.png", &Figure {
            title: "Muscle in an isokinetic lengthening ramp with the eccentric branch (exercise 6)".into(),
            x_label: "time [s]".into(),
            legend_title: "muscle".into(),
            panels: vec![
                FigurePanel { y_label: "force [N]".into(), series: vec![("F".into(), f), ("F0(L_CE)".into(), f0)] },
                FigurePanel { y_label: "CE velocity [m/s]".into(), series: vec![("V_CE".into(), v)] },
            ],
        })?],
        ..Default::default()
    })
}
