//! The command line given what a new user gets wrong (issue 35): outputs over inputs,
//! non-physical muscle states, ranges.  Each case exited 0 with lost data or a wrong
//! answer before its fix.

mod common;
use common::cli::*;

#[test]
fn an_output_over_an_input_or_another_output_is_refused() {
    let dir = scratch("same-paths");
    let table = dir.join("same.csv");
    let text = "t,M_elbow\n0,0\n2,1\n";
    std::fs::write(&table, text).unwrap();
    // the input table as the output, directly, through `..` and through a symlink
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&table, &link).unwrap();
    let dotted = dir.join("sub").join("..").join("same.csv");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    for out in [&table, &dotted, &link] {
        let e = failure(&run(&[
            "simulate",
            "arm",
            "--inputs",
            s(&table),
            "--out",
            s(out),
        ]));
        assert!(
            e.contains("--out") && e.contains("--inputs") && e.contains("input"),
            "{e}"
        );
        assert_eq!(
            std::fs::read_to_string(&table).unwrap(),
            text,
            "the table was touched"
        );
    }
    // the CSV and the plot under one name
    let x = dir.join("x.png");
    let e = failure(&run(&["simulate", "arm", "--out", s(&x), "--plot", s(&x)]));
    assert!(e.contains("same file"), "{e}");
    assert!(!x.exists(), "nothing is written");
    for cmd in [
        vec![
            "moment-arms",
            "knee_extension_path",
            "--out",
            s(&x),
            "--plot",
            s(&x),
        ],
        vec!["reactions", "arm", "--out", s(&x), "--plot", s(&x)],
    ] {
        let e = failure(&run(&cmd));
        assert!(e.contains("same file"), "{cmd:?}: {e}");
    }
    // plot's own input
    let csv = dir.join("run.csv");
    success(&run(&["simulate", "arm", "--out", s(&csv)]));
    let before = std::fs::read(&csv).unwrap();
    let e = failure(&run(&["plot", "arm", s(&csv), "--out", s(&csv)]));
    assert!(e.contains("input"), "{e}");
    assert_eq!(std::fs::read(&csv).unwrap(), before);
    // distinct names still work
    success(&run(&[
        "simulate",
        "arm",
        "--inputs",
        s(&table),
        "--out",
        s(&dir.join("out.csv")),
    ]));
}

#[test]
fn induced_accelerations_end_where_simulate_stops() {
    // knee_extension's `full_extension` stop ends the run at about 0.25 s; beyond it
    // the muscle is loaded eccentrically and the listing aborts
    for model in ["knee_extension_path", "knee_extension"] {
        let dir = scratch(&format!("induced-stop-{model}"));
        let (sim, ind) = (dir.join("s.csv"), dir.join("i.csv"));
        let summary = success(&run(&["simulate", model, "--out", s(&sim)]));
        success(&run(&["induced-accelerations", model, "--out", s(&ind)]));
        let (_, a) = read_csv(&sim);
        let (_, b) = read_csv(&ind);
        let (ta, tb) = (a.last().unwrap()[0], b.last().unwrap()[0]);
        assert!(
            (ta - tb).abs() < 1e-9,
            "{model}: simulate ends at {ta}, induced at {tb} ({summary})"
        );
        assert!(b.len() >= 5, "{model}: {} samples", b.len());
    }
}

#[test]
fn dynamics_keeps_the_rules_of_a_runs_initial_state() {
    // a quaternion off unit length, as `simulate` refuses it
    for q in ["[2, 0, 0, 0]", "[1, 0.3, 0, 0]", "[0, 0, 0, 0]"] {
        let json = format!(r#"{{"states": [{{"q": {q}, "u": [0, 0, 0]}}]}}"#);
        let e = failure(&run_stdin(&["dynamics", "top", "--input", "-"], &json));
        assert!(
            e.contains("quaternion") && e.contains("length") && e.contains("states[0]"),
            "{q}: {e}"
        );
    }
    let ok = r#"{"states": [{"q": [1, 0, 0, 0], "u": [0, 0, 0]}]}"#;
    success(&run_stdin(&["dynamics", "top", "--input", "-"], ok));
    // a fiber length that is not positive
    for l in ["-0.1", "0"] {
        let json = format!(r#"{{"states": [{{"q": [0.5], "u": [0], "extra": [{l}]}}]}}"#);
        let e = failure(&run_stdin(
            &["dynamics", "knee_extension", "--input", "-"],
            &json,
        ));
        assert!(
            e.contains("`L_CE`") && e.contains("must be positive"),
            "{l}: {e}"
        );
    }
}

#[test]
fn a_non_physical_initial_muscle_state_is_refused_with_its_value() {
    for (model, init, needle) in [
        (
            "leg6dof9musc_pelvis_locked",
            "vas_int_r_L_CE=-0.1",
            "`vas_int_r_L_CE` = -0.1 must be positive",
        ),
        (
            "leg6dof9musc_pelvis_locked",
            "vas_int_r_A=1.5",
            "`vas_int_r_A` = 1.5 must be in [0, 1]",
        ),
        ("knee_extension", "L_CE=-1", "`L_CE` = -1 must be positive"),
    ] {
        let dir = scratch(&format!("init-{init}"));
        let e = failure(&run(&[
            "simulate",
            model,
            "--init",
            init,
            "--out",
            s(&dir.join("x.csv")),
        ]));
        assert!(e.contains(needle), "{model} {init}: {e}");
        assert!(!dir.join("x.csv").exists(), "nothing written");
    }
}

#[test]
fn dynamics_streams_compact_json_and_bounds_its_output() {
    let state = r#"{"q": [1.0, 1.0], "u": [0.0, 10.0]}"#;
    let json = format!(r#"{{"states": [{}]}}"#, vec![state; 200].join(", "));
    let out = success(&run_stdin(&["dynamics", "arm", "--input", "-"], &json));
    // compact: a line per state, and the whole still one JSON document
    assert_eq!(out.lines().count(), 202, "{}", &out[..300]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["results"].as_array().unwrap().len(), 200);
    let pretty = success(&run_stdin(
        &["dynamics", "arm", "--input", "-", "--pretty"],
        &json,
    ));
    let w: serde_json::Value = serde_json::from_str(&pretty).unwrap();
    assert_eq!(v, w);
    // refused before anything is written
    let o = run_stdin(
        &["dynamics", "arm", "--input", "-", "--max-output-mb", "0.01"],
        &json,
    );
    let e = failure(&o);
    assert!(
        e.contains("--max-output-mb") && e.contains("200 states"),
        "{e}"
    );
    assert!(stdout(&o).is_empty());
}

#[test]
fn messages_name_the_real_cause() {
    // LaTeX says what the text says where the equations are not expanded
    for model in ["chain3d_30", "nlink50"] {
        let tex = success(&run(&["equations", model, "--latex"]));
        let text = success(&run(&["equations", model]));
        assert!(
            text.contains("too many to expand symbolically"),
            "{model}: {text}"
        );
        assert!(
            tex.contains("too many to expand symbolically"),
            "{model}: {tex}"
        );
        assert!(
            !tex.contains("\\begin{aligned}\n\\end{aligned}"),
            "{model}: an empty block"
        );
    }
    // a model without joints has no reactions for that reason
    let dir = scratch("messages");
    let e = failure(&run(&[
        "reactions",
        "muscle_ramp",
        "--out",
        s(&dir.join("r.csv")),
    ]));
    assert!(e.contains("has no joints"), "{e}");
    // a non-unit quaternion is the initial state's fault, not a solver option's
    let e = failure(&run(&[
        "simulate",
        "top",
        "--init",
        "qw=2",
        "--out",
        s(&dir.join("t.csv")),
    ]));
    assert!(
        e.contains("initial state") && !e.contains("solver option"),
        "{e}"
    );
    // a diverged run says so, whatever the model then refuses
    let e = failure(&run(&[
        "simulate",
        "chain3d_30",
        "--init",
        "q1_dot=1e8",
        "--out",
        s(&dir.join("c.csv")),
    ]));
    assert!(e.contains("diverged") || e.contains("blew up"), "{e}");
    // an overflowing table cell
    let table = dir.join("big.csv");
    std::fs::write(&table, "t,M_elbow\n0,0\n1,1e400\n").unwrap();
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--inputs",
        s(&table),
        "--out",
        s(&dir.join("a.csv")),
    ]));
    assert!(e.contains("M_elbow") && e.contains("overflows"), "{e}");
    // a saturated step count is not printed as 1.8e19
    let e = failure(&run(&[
        "simulate",
        "arm",
        "--h",
        "1e-300",
        "--out",
        s(&dir.join("b.csv")),
    ]));
    assert!(
        e.contains("1e-300")
            && e.contains("2e300 steps")
            && !e.contains("1.8446744073709551615e19"),
        "{e}"
    );
}

#[test]
fn a_huge_sweep_is_refused_before_any_work() {
    let e = failure(&run(&[
        "moment-arms",
        "leg6dof9musc",
        "--coordinate",
        "knee_angle_r",
        "--steps",
        "100000000",
    ]));
    assert!(e.contains("--max-output-mb") && e.contains("MB"), "{e}");
    let out = success(&run(&[
        "moment-arms",
        "leg6dof9musc",
        "--coordinate",
        "knee_angle_r",
        "--steps",
        "3",
    ]));
    assert_eq!(out.lines().count(), 4);
}
