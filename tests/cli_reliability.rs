//! The command line at its edges, as a new user meets them: diverging runs, steps that
//! do not divide the run, output size, parameter rules, solver options, input tables.
//! Each case failed (exit 0 with a wrong or huge result, or a crash) before its fix.

mod common;
use common::cli::*;

#[test]
fn a_diverging_run_fails_naming_time_and_state() {
    let dir = scratch("diverge");
    let csv = dir.join("d.csv");
    let e = failure(&run(&[
        "simulate",
        "nlink5",
        "--h",
        "0.5",
        "--solver",
        "euler",
        "--out",
        s(&csv),
    ]));
    assert!(
        e.contains("not finite") && e.contains("t = ") && e.contains("q1 ="),
        "{e}"
    );
    let (_, rows) = read_csv(&csv);
    assert!(rows.iter().all(|r| r.iter().all(|v| v.is_finite())));
}

#[test]
fn a_step_longer_than_the_run_ends_exactly_at_t_end() {
    let dir = scratch("long-step");
    let csv = dir.join("a.csv");
    let out = success(&run(&["simulate", "arm", "--h", "5", "--out", s(&csv)]));
    assert!(
        out.contains("in 1 step ") && out.contains("shortened"),
        "{out}"
    );
    let (_, rows) = read_csv(&csv);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1][0], 2.0, "the arm's t_end");
    // a step that does not divide the run: the last is shortened, never past t_end
    let csv = dir.join("c.csv");
    success(&run(&[
        "simulate",
        "cyclist",
        "--h",
        "200",
        "--out",
        s(&csv),
    ]));
    let (_, rows) = read_csv(&csv);
    assert_eq!(rows.last().unwrap()[0], 120.0);
    let csv = dir.join("n.csv");
    let out = success(&run(&[
        "simulate",
        "arm",
        "--h",
        "0.3",
        "--t-end",
        "1",
        "--out",
        s(&csv),
    ]));
    assert!(out.contains("in 4 steps"), "{out}");
    let (_, rows) = read_csv(&csv);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(t.len(), 5);
    assert!((t[3] - 0.9).abs() < 1e-12 && t[4] == 1.0, "{t:?}");
}

#[test]
fn output_intervals_and_the_size_limit() {
    let dir = scratch("output");
    let csv = dir.join("e.csv");
    // every 10th of 1000 steps: 101 rows at t = 0.02 k
    success(&run(&[
        "simulate",
        "arm",
        "--every",
        "10",
        "--out",
        s(&csv),
    ]));
    let (_, rows) = read_csv(&csv);
    assert_eq!(rows.len(), 101);
    assert!((rows[1][0] - 0.02).abs() < 1e-12);
    // dopri5 samples on a grid from its dense output
    let csv = dir.join("g.csv");
    success(&run(&[
        "simulate",
        "arm",
        "--solver",
        "dopri5",
        "--dt-out",
        "0.25",
        "--out",
        s(&csv),
    ]));
    let (_, rows) = read_csv(&csv);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(t, (0..=8).map(|k| 0.25 * k as f64).collect::<Vec<_>>());
    // 1e7 s of the arm at 2 ms steps is about 5e9 rows: refused before any file exists
    let big = dir.join("big.csv");
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--t-end",
        "1e7",
        "--out",
        s(&big),
    ]));
    assert!(
        e.contains("--max-output-mb") && e.contains("--every"),
        "{e}"
    );
    assert!(!big.exists());
    let e = failure(&run(&["simulate", "arm", "--every", "0", "--out", s(&big)]));
    assert!(e.contains("--every must be at least 1"), "{e}");
    // --dt-out that is not a multiple of a fixed step
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--dt-out",
        "0.003",
        "--out",
        s(&big),
    ]));
    assert!(e.contains("not a multiple"), "{e}");
}

#[test]
fn a_plot_needs_no_csv() {
    let dir = scratch("plot-only");
    let png = dir.join("p.png");
    success(&run(&["simulate", "arm", "--plot", s(&png)]));
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    let e = failure(&run(&["simulate", "arm"]));
    assert!(e.contains("--out") || e.contains("required"), "{e}");
}

#[test]
fn parameters_keep_the_declarations_rules() {
    let dir = scratch("params");
    let csv = dir.join("p.csv");
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--set",
        "m1=-0.5",
        "--out",
        s(&csv),
    ]));
    assert!(
        e.contains("mass of segment `upper_arm`") && e.contains("m1"),
        "{e}"
    );
    assert!(!csv.exists());
    let json = dir.join("s.json");
    std::fs::write(
        &json,
        r#"{"params": {"m1": -1}, "states": [{"q": [1, 1], "u": [0, 0]}]}"#,
    )
    .unwrap();
    let e = failure(&run(&["dynamics", "arm", "--input", s(&json)]));
    assert!(e.contains("must be positive"), "{e}");
    // an inertia of 0 is a point mass; a negative one is not
    success(&run(&[
        "simulate",
        "arm",
        "--set",
        "I1=0",
        "--out",
        s(&csv),
    ]));
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--set",
        "I1=-0.01",
        "--out",
        s(&csv),
    ]));
    assert!(e.contains("inertia of segment `upper_arm`"), "{e}");
}

#[test]
fn dynamics_refuses_a_state_it_cannot_evaluate() {
    let dir = scratch("dynamics");
    let json = dir.join("s.json");
    std::fs::write(&json, r#"{"states": [{"q": [1e308, 1], "u": [1e200, 0]}]}"#).unwrap();
    let o = run(&["dynamics", "arm", "--input", s(&json)]);
    let e = failure(&o);
    assert!(e.contains("not finite") && e.contains("phi1 ="), "{e}");
    assert!(!stdout(&o).contains("null"));
}

#[test]
fn solver_options_are_checked_before_any_file_is_created() {
    let dir = scratch("solver-options");
    let csv = dir.join("z.csv");
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--solver",
        "dopri5",
        "--atol",
        "0",
        "--rtol",
        "0",
        "--out",
        s(&csv),
    ]));
    assert!(e.contains("tolerances"), "{e}");
    assert!(!csv.exists(), "no empty CSV is left behind");
}

#[test]
fn chapter_muscle_models_run_with_every_solver() {
    // the listing's eccentric abort is decided at accepted states, not at trial
    // stages that overshoot the isometric force by round-off
    let dir = scratch("muscles");
    for (model, solver, h) in [
        ("muscle_ramp", "dopri5", None),
        ("knee_extension", "backward-euler", Some("0.01")),
        ("muscle_ramp", "rk4", None),
        ("knee_extension", "rk4", Some("0.001")),
        // the stiff ones cross the isometric equilibrium by their error (issue 35)
        ("muscle_ramp", "radau5", None),
        ("muscle_ramp", "bdf", None),
        ("knee_extension", "radau5", None),
        ("knee_extension", "bdf", None),
    ] {
        let csv = dir.join(format!("{model}-{solver}.csv"));
        let mut args = vec!["simulate", model, "--solver", solver, "--out", s(&csv)];
        if let Some(h) = h {
            args.extend(["--h", h]);
        }
        let out = success(&run(&args));
        assert!(!out.contains("eccentric"), "{model} {solver}: {out}");
    }
    // at a loose tolerance radau5's accepted states are eccentric by more than a solver's
    // error: the run ends naming the listing's rule, not a NaN output
    let csv = dir.join("loose.csv");
    let e = failure(&run(&[
        "simulate",
        "muscle_ramp",
        "--solver",
        "radau5",
        "--rtol",
        "1e-3",
        "--atol",
        "1e-3",
        "--out",
        s(&csv),
    ]));
    assert!(
        e.contains("exceeds the isometric force") && !e.contains("not finite"),
        "{e}"
    );
}

#[test]
fn command_line_values_are_checked() {
    // negative numbers in a list
    let out = success(&run(&["javelin", "--release", "-0.5,0,0.1"]));
    assert!(out.trim().parse::<f64>().is_ok(), "{out}");
    let e = failure(&run(&["bench", "--repeats", "0"]));
    assert!(e.contains("repeats"), "{e}");
    let e = failure(&run(&[
        "experiment",
        "cyclist-printed",
        "--method",
        "annealing",
    ]));
    assert!(e.contains("javelin-optimize"), "{e}");
}

#[test]
fn inputs_over_time_from_a_table() {
    let dir = scratch("table");
    // the arm driven by an elbow torque ramp from a CSV table, linear and cubic,
    // equals the same run with the torque given point by point at the knots
    let table = dir.join("torques.csv");
    std::fs::write(&table, "time,M_elbow\n0,0\n1,2\n2,2\n").unwrap();
    for interp in ["linear", "cubic"] {
        let csv = dir.join(format!("{interp}.csv"));
        success(&run(&[
            "simulate",
            "arm",
            "--inputs",
            s(&table),
            "--interpolation",
            interp,
            "--out",
            s(&csv),
        ]));
        let (_, rows) = read_csv(&csv);
        assert_eq!(rows.last().unwrap()[0], 2.0);
    }
    let (_, lin) = read_csv(&dir.join("linear.csv"));
    let (_, cub) = read_csv(&dir.join("cubic.csv"));
    assert_ne!(
        lin.last(),
        cub.last(),
        "the interpolation changes the torque between knots"
    );
    // a zero table equals no input at all
    let zero = dir.join("zero.sto");
    std::fs::write(
        &zero,
        "arm torques\nversion=1\nnRows=2\nnColumns=3\ninDegrees=no\nendheader\ntime\tM_shoulder\tM_elbow\n0\t0\t0\n2\t0\t0\n",
    )
    .unwrap();
    let (a, b) = (dir.join("zero.csv"), dir.join("none.csv"));
    success(&run(&[
        "simulate",
        "arm",
        "--inputs",
        s(&zero),
        "--out",
        s(&a),
    ]));
    success(&run(&["simulate", "arm", "--out", s(&b)]));
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    // a table shorter than the run, and an unknown column, are errors before running
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--inputs",
        s(&table),
        "--t-end",
        "3",
        "--out",
        s(&a),
    ]));
    assert!(e.contains("covers t = 0 to 2"), "{e}");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t,M_elbo\n0,0\n2,1\n").unwrap();
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--inputs",
        s(&bad),
        "--out",
        s(&a),
    ]));
    assert!(e.contains("M_elbo") && e.contains("M_elbow"), "{e}");
}

#[test]
fn a_reader_that_closes_the_pipe_early_gets_no_panic() {
    use std::io::{BufRead, BufReader};
    use std::process::{Command, Stdio};
    // `biomotion equations gait3d | head -1`: far more output than a pipe buffer holds
    let mut child = Command::new(common::cli::BIN)
        .args(["equations", "gait3d"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.contains("gait3d"), "{first}");
    // the reader is gone; the writer must end without a panic
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_ne!(out.status.code(), Some(101), "{err}");
}

#[test]
fn dynamics_takes_nq_coordinates_and_nv_speeds_of_a_ball_joint() {
    let dir = scratch("dynamics-ball");
    let json = dir.join("s.json");
    // the top tilted 0.3 rad about x, spinning about its axis
    let (c, s_) = (0.15f64.cos(), 0.15f64.sin());
    std::fs::write(
        &json,
        format!(r#"{{"states": [{{"q": [{c}, {s_}, 0, 0], "u": [0, 0, 60]}}]}}"#),
    )
    .unwrap();
    let out = success(&run(&["dynamics", "top", "--input", s(&json)]));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["coordinates"].as_array().unwrap().len(), 4);
    assert_eq!(v["speeds"], serde_json::json!(["wx", "wy", "wz"]));
    let r = &v["results"][0];
    let m = r["mass_matrix"].as_array().unwrap();
    assert_eq!(m.len(), 3);
    // about the tip: Ixx + m d^2 = 0.004 + 0.01; about the axis Izz = 0.006
    assert!((m[0][0].as_f64().unwrap() - 0.014).abs() < 1e-12, "{m:?}");
    assert!((m[2][2].as_f64().unwrap() - 0.006).abs() < 1e-12, "{m:?}");
    assert_eq!(r["accelerations"].as_array().unwrap().len(), 3);
    // four speeds, as if the quaternion's rates were speeds: an error naming the speeds
    std::fs::write(
        &json,
        r#"{"states": [{"q": [1, 0, 0, 0], "u": [0, 0, 0, 0]}]}"#,
    )
    .unwrap();
    let e = failure(&run(&["dynamics", "top", "--input", s(&json)]));
    assert!(
        e.contains("u") && e.contains("3") && e.contains("wx, wy, wz"),
        "{e}"
    );
}
