//! Issue 12's drop landing (`models/drop_landing.rs`): the stiff solvers (radau5, bdf) against dopri5
//! and backward Euler. Work (right-hand-side evaluations) against accuracy (the largest
//! error of the hip height, hip and knee angles at 0.4 s, against radau5 at tolerance
//! 1e-12), with the shipped friction transition velocity (0.2 m/s, Falisse et al.
//! 2019) and Simbody's default (0.01 m/s).

use super::{model_with, write_figure, ExperimentError, ExperimentOptions, Report};
use crate::plot::{Figure, FigurePanel};
use crate::runtime::{simulate, Inputs, LastSample, ModelSystem, SolverKind, SolverOptions};

const T_END: f64 = 0.4;

pub fn solvers(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let mut r = Report {
        title: "Drop landing to 0.4 s: work against accuracy for radau5, bdf, dopri5 and backward Euler"
            .into(),
        header: vec![
            "v_transition [m/s]".into(),
            "solver".into(),
            "tolerance / step".into(),
            "RHS".into(),
            "Jacobians".into(),
            "error".into(),
        ],
        ..Default::default()
    };
    let mut panels = Vec::new();
    for v_t in [0.2, 0.01] {
        let m = model_with("drop_landing", &[("v_transition", v_t)])?;
        let sys = ModelSystem::new(m.as_ref(), Inputs::Constant(vec![]))
            .map_err(|e| ExperimentError::Run(e.to_string()))?;
        let x0 = m.default_state();
        let run = |solver, opts: &SolverOptions| {
            let mut last = LastSample::default();
            simulate(&sys, solver, &x0, 0.0, opts, &mut last).map(|s| (last.x, s))
        };
        let (reference, _) = run(
            SolverKind::Radau5,
            &SolverOptions::new(1e-6, T_END).with_tolerances(1e-12, 1e-12),
        )
        .map_err(|e| ExperimentError::Run(e.to_string()))?;
        let error = |x: &[f64]| {
            x.iter()
                .zip(&reference)
                .take(3)
                .fold(0.0f64, |e, (a, b)| e.max((a - b).abs()))
        };
        let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        let mut runs: Vec<(SolverKind, String, SolverOptions)> = Vec::new();
        for solver in [SolverKind::Radau5, SolverKind::Bdf, SolverKind::Dopri5] {
            for tol in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8] {
                let opts = SolverOptions::new(1e-4, T_END).with_tolerances(tol, tol);
                runs.push((solver, format!("{tol:e}"), opts));
            }
        }
        for h in [1e-3, 5e-4, 2e-4, 1e-4] {
            runs.push((
                SolverKind::BackwardEuler,
                format!("h = {h:e}"),
                SolverOptions::new(h, T_END),
            ));
        }
        for (solver, setting, opts) in runs {
            let (rhs, jac, err) = match run(solver, &opts) {
                Ok((x, s)) => {
                    let e = error(&x);
                    let points = match series.iter_mut().find(|(n, _)| *n == solver.name()) {
                        Some(s) => s,
                        None => {
                            series.push((solver.name().to_string(), Vec::new()));
                            series.last_mut().expect("just pushed")
                        }
                    };
                    points
                        .1
                        .push(((s.rhs_evaluations as f64).log10(), e.max(1e-16).log10()));
                    (
                        s.rhs_evaluations.to_string(),
                        s.jacobian_evaluations.to_string(),
                        format!("{e:.1e}"),
                    )
                }
                Err(e) => (
                    "-".into(),
                    "-".into(),
                    format!("failed: {}", short(&e.to_string())),
                ),
            };
            r.rows.push(vec![
                format!("{v_t}"),
                solver.name().into(),
                setting,
                rhs,
                jac,
                err,
            ]);
        }
        panels.push(FigurePanel {
            y_label: format!("log10 error (v_t {v_t} m/s)"),
            series,
        });
    }
    std::fs::create_dir_all(&o.out_dir).map_err(|e| ExperimentError::Run(e.to_string()))?;
    r.files.push(write_figure(
        &o.out_dir,
        "drop-landing-solvers.png",
        &Figure {
            title: "Drop landing: error at 0.4 s against right-hand-side evaluations".into(),
            x_label: "log10 right-hand-side evaluations".into(),
            legend_title: "solver".into(),
            panels,
        },
    )?);
    r.notes.push(
        "The stiffness is the friction's regularisation: dopri5 is held to steps of about 0.5 ms \
         (0.2 m/s) or 0.04 ms (0.01 m/s) whatever its tolerance; radau5's and bdf's steps follow the \
         accuracy asked. Backward Euler's full Newton from the previous state does not converge \
         at touchdown with the stiffer friction."
            .into(),
    );
    Ok(r)
}

/// The first line of an error, cut to a table cell.
fn short(s: &str) -> String {
    let line = s.lines().next().unwrap_or("");
    line.chars().take(60).collect()
}
