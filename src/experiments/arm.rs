//! Model 2, the two-segment arm (Listing 2): exercises 4 (constant joint torques)
//! and 5 (the arm in a vertical plane, a double pendulum).

use super::{
    fmt, model_with, run_default, state_series, write_figure, ExperimentError, ExperimentOptions,
    Report,
};
use crate::plot::{Figure, FigurePanel};
use crate::runtime::{Model, Trajectory};

/// Per-segment kinetic energies `(upper arm, forearm)` and angular momentum about
/// the shoulder at state `x`, from the generated point kinematics (centres of
/// mass) and the absolute angular velocities `phi1'`, `phi2'`.
pub fn segment_energies(model: &dyn Model, x: &[f64]) -> Result<(f64, f64, f64), ExperimentError> {
    let names = model.output_names();
    let mut out = vec![0.0; names.len()];
    let inputs = vec![0.0; model.input_names().len()];
    model
        .outputs(0.0, x, &inputs, &mut out)
        .map_err(|cause| ExperimentError::Model {
            model: model.name().into(),
            cause,
        })?;
    let get = |n: &str| {
        names
            .iter()
            .position(|o| o == n)
            .map(|i| out[i])
            .unwrap_or(f64::NAN)
    };
    let p = |n: &str| model.param(n).unwrap_or(f64::NAN);
    let mut ke = [0.0; 2];
    let mut h = 0.0;
    for (i, seg) in ["upper_arm", "forearm"].iter().enumerate() {
        let (m, inertia, w) = (
            p(&format!("m{}", i + 1)),
            p(&format!("I{}", i + 1)),
            x[2 + i],
        );
        let (px, py) = (get(&format!("{seg}_com_x")), get(&format!("{seg}_com_y")));
        let (vx, vy) = (get(&format!("{seg}_com_vx")), get(&format!("{seg}_com_vy")));
        ke[i] = 0.5 * m * (vx * vx + vy * vy) + 0.5 * inertia * w * w;
        h += inertia * w + m * (px * vy - py * vx);
    }
    Ok((ke[0], ke[1], h))
}

pub fn torques(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let (ms, me) = (2.0, 0.5);
    let m = model_with("arm", &[])?;
    let x = m.default_state();
    let mut f0 = vec![0.0; 2];
    let mut f1 = vec![0.0; 2];
    let err = |cause| ExperimentError::Model {
        model: "arm".into(),
        cause,
    };
    m.forcing(&x, &[0.0, 0.0], &mut f0).map_err(err)?;
    m.forcing(&x, &[ms, me], &mut f1).map_err(err)?;
    // a run with the torques: angular momentum about the shoulder grows at M_shoulder
    let s = m.default_settings();
    let sys_out = super::run_model(
        m.as_ref(),
        crate::runtime::SolverKind::Rk4,
        s.step,
        s.t_end,
        &x,
        &[ms, me],
    )?;
    let (_, _, h0) = segment_energies(m.as_ref(), &sys_out.trajectory.states[0])?;
    let (_, _, h1) = segment_energies(m.as_ref(), sys_out.x_final())?;
    let rate = (h1 - h0) / sys_out.t_final();
    let free = run_default(m.as_ref())?;
    let deg = 180.0 / std::f64::consts::PI;
    let r = Report {
        title: format!("Exercise 4: constant torques M_shoulder = {ms} N m, M_elbow = {me} N m on the arm (absolute angles)"),
        header: vec!["".into(), "Q1 [N m]".into(), "Q2 [N m]".into()],
        rows: vec![
            vec!["generated (f with torques - f without)".into(), fmt(f1[0] - f0[0], 6), fmt(f1[1] - f0[1], 6)],
            vec!["virtual work: Ms - Me, Me".into(), fmt(ms - me, 6), fmt(me, 6)],
        ],
        notes: vec![format!(
            "angular momentum about the shoulder grows at {rate:.6} N m over {:.1} s (RK4, h = {} s); the shoulder torque is {ms} N m",
            sys_out.t_final(), s.step
        )],
        files: vec![write_figure(&o.out_dir, "arm-torques.png", &Figure {
            title: "Arm with constant joint torques (exercise 4)".into(),
            x_label: "time [s]".into(),
            legend_title: "angles".into(),
            panels: vec![FigurePanel {
                y_label: "angle [deg]".into(),
                series: vec![
                    ("phi1, torques".into(), state_series(m.as_ref(), &sys_out.trajectory, "phi1", deg)?),
                    ("phi2, torques".into(), state_series(m.as_ref(), &sys_out.trajectory, "phi2", deg)?),
                    ("phi1, free".into(), state_series(m.as_ref(), &free.trajectory, "phi1", deg)?),
                    ("phi2, free".into(), state_series(m.as_ref(), &free.trajectory, "phi2", deg)?),
                ],
            }],
        })?],
    };
    Ok(r)
}

fn energy_series(
    model: &dyn Model,
    t: &Trajectory,
) -> Result<[Vec<(f64, f64)>; 4], ExperimentError> {
    let mut out: [Vec<(f64, f64)>; 4] = Default::default();
    for (&ti, x) in t.times.iter().zip(&t.states) {
        let (k1, k2, h) = segment_energies(model, x)?;
        let e = k1
            + k2
            + model
                .potential_energy(x)
                .map_err(|cause| ExperimentError::Model {
                    model: model.name().into(),
                    cause,
                })?;
        out[0].push((ti, k1));
        out[1].push((ti, k2));
        out[2].push((ti, e));
        out[3].push((ti, h));
    }
    Ok(out)
}

pub fn vertical(o: &ExperimentOptions) -> Result<Report, ExperimentError> {
    let mut r = Report {
        title: "Exercise 5: the arm in a horizontal plane (Listing 2) and in a vertical plane with gravity (semi-implicit Euler, h = 2 ms)".into(),
        header: vec!["case".into(), "KE1 range [J]".into(), "KE2 range [J]".into(), "energy drift".into(), "H drift [N m s]".into(), "turns in 2 s".into()],
        ..Default::default()
    };
    let mut panels = vec![
        FigurePanel {
            y_label: "kinetic energy [J]".into(),
            series: vec![],
        },
        FigurePanel {
            y_label: "total energy [J]".into(),
            series: vec![],
        },
    ];
    // the listing's scheme and step, then the converged answer (RK4 at h / 4)
    for (name, converged) in [
        ("arm", false),
        ("arm_vertical", false),
        ("arm", true),
        ("arm_vertical", true),
    ] {
        let m = model_with(name, &[])?;
        let out = if converged {
            let s = m.default_settings();
            super::run_model(
                m.as_ref(),
                crate::runtime::SolverKind::Rk4,
                s.step / 4.0,
                s.t_end,
                &m.default_state(),
                &[],
            )?
        } else {
            run_default(m.as_ref())?
        };
        let name = if converged {
            format!("{name} (RK4, h = 0.5 ms)")
        } else {
            name.to_string()
        };
        let name = name.as_str();
        let [k1, k2, e, h] = energy_series(m.as_ref(), &out.trajectory)?;
        let range = |s: &[(f64, f64)]| {
            let lo = s.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let hi = s.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            format!("{lo:.1} .. {hi:.1}")
        };
        let drift = |s: &[(f64, f64)]| s.iter().map(|p| (p.1 - s[0].1).abs()).fold(0.0, f64::max);
        let turns = (out.x_final()[0] - out.trajectory.states[0][0]) / (2.0 * std::f64::consts::PI);
        r.rows.push(vec![
            name.into(),
            range(&k1),
            range(&k2),
            format!("{:.2e} J", drift(&e)),
            format!("{:.3}", drift(&h)),
            fmt(turns, 2),
        ]);
        if converged {
            continue;
        }
        panels[0].series.push((format!("{name}: upper arm"), k1));
        panels[0].series.push((format!("{name}: forearm"), k2));
        panels[1].series.push((format!("{name}: KE + PE"), e));
    }
    r.notes.push("horizontal: no external moment about the shoulder, so angular momentum H is conserved and the segments trade it in a ~0.3 s cycle; vertical: gravity's moment changes H, and energy moves between kinetic and potential as well as between the segments".into());
    r.files.push(write_figure(
        &o.out_dir,
        "arm-vertical.png",
        &Figure {
            title: "Arm: horizontal (Listing 2) and vertical (double pendulum)".into(),
            x_label: "time [s]".into(),
            legend_title: "energy".into(),
            panels,
        },
    )?);
    Ok(r)
}
