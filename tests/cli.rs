//! The `biomotion` command line, run as a user would (the built binary), plus the
//! library functions behind it.  Nothing here touches Symbolica: the models were
//! derived when the package was built.

use biomotion::hand::arm as hand;
use std::path::Path;

mod common;
use common::cli::*;

/// Decode a PNG; returns (width, height, RGB(A) pixels, bytes per pixel).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert!(
        bytes.len() > 10_000,
        "a real plot, not {} bytes",
        bytes.len()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG data decodes");
    buf.truncate(info.buffer_size());
    let bpp = info.color_type.samples();
    (info.width, info.height, buf, bpp)
}

/// Pixels close to an RGB colour.
fn count_color(pixels: &[u8], bpp: usize, rgb: [u8; 3]) -> usize {
    pixels
        .chunks(bpp)
        .filter(|p| (0..3).all(|i| (p[i] as i32 - rgb[i] as i32).abs() <= 30))
        .count()
}

#[test]
fn list_shows_every_model_with_its_settings() {
    let out = success(&run(&["list"]));
    let line = |name: &str| {
        out.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no line for `{name}` in\n{out}"))
            .to_string()
    };
    let arm: Vec<String> = line("arm").split_whitespace().map(String::from).collect();
    assert_eq!(&arm[1..5], ["2", "semi_implicit_euler", "0.002", "2"]);
    assert!(line("arm").contains("Two-segment arm"));
    let nlink20: Vec<String> = line("nlink20")
        .split_whitespace()
        .map(String::from)
        .collect();
    assert_eq!(nlink20[1], "20");
    for name in biomotion::models::NAMES {
        line(name);
    }
}

#[test]
fn simulate_arm_with_defaults_writes_csv_and_png() {
    let dir = scratch("simulate_defaults");
    let (csv, png) = (dir.join("arm.csv"), dir.join("arm.png"));
    let out = success(&run(&[
        "simulate",
        "arm",
        "--out",
        s(&csv),
        "--plot",
        s(&png),
    ]));
    assert!(out.contains("1001 rows"), "{out}");

    let (header, rows) = read_csv(&csv);
    let model = biomotion::models::by_name("arm").unwrap();
    let mut expected = vec!["t", "phi1", "phi2", "phi1_dot", "phi2_dot"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    expected.extend(model.output_names());
    assert_eq!(header, expected);
    assert!(header.iter().any(|h| h == "kinetic_energy"));
    let settings = model.default_settings();
    assert_eq!(
        rows.len(),
        (settings.t_end / settings.step).round() as usize + 1
    );
    assert_eq!(rows.len(), 1001);
    assert_eq!(rows[0][..5], [0.0, 1.0, 1.0, 0.0, 10.0]);
    let last = rows.last().unwrap();
    assert!((last[0] - 2.0).abs() < 1e-12);
    // The chapter: the arm turns about one revolution in two seconds.
    let turned = (last[1] - rows[0][1]).to_degrees();
    assert!((300.0..450.0).contains(&turned), "phi1 turned {turned} deg");

    let (w, h, pixels, bpp) = decode_png(&png);
    assert_eq!((w, h), (biomotion::plot::WIDTH, biomotion::plot::HEIGHT));
    // Both coordinate lines are drawn in their colours (blue phi1, red phi2).
    assert!(count_color(&pixels, bpp, [31, 119, 180]) > 500);
    assert!(count_color(&pixels, bpp, [214, 39, 40]) > 500);
}

#[test]
fn kinetic_energy_column_is_conserved_with_rk4() {
    let dir = scratch("energy");
    let csv = dir.join("arm.csv");
    success(&run(&[
        "simulate",
        "arm",
        "--solver",
        "rk4",
        "--h",
        "0.0005",
        "--out",
        s(&csv),
    ]));
    let (header, rows) = read_csv(&csv);
    let k = header.iter().position(|h| h == "kinetic_energy").unwrap();
    assert_eq!(rows.len(), 4001);
    // 1/2 (I2 + m2 cm2^2) phi2'^2 = 23 J at the start.
    assert!((rows[0][k] - 23.0).abs() < 1e-12, "{}", rows[0][k]);
    let drift = rows.iter().map(|r| (r[k] - 23.0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-6 * 23.0, "energy drift {drift}");
}

#[test]
fn unknown_parameter_is_named_with_the_valid_ones() {
    let dir = scratch("unknown_param");
    let csv = dir.join("x.csv");
    let err = failure(&run(&[
        "simulate",
        "arm",
        "--set",
        "mass_upper=3",
        "--out",
        s(&csv),
    ]));
    assert!(err.contains("`mass_upper`"), "{err}");
    assert!(err.contains("m1, m2, I1, I2, d1, d2, cm1, cm2"), "{err}");
    assert!(!csv.exists(), "no file is written for a setup error");

    let err = failure(&run(&["simulate", "arm", "--set", "m1", "--out", s(&csv)]));
    assert!(err.contains("NAME=VALUE"), "{err}");
    let err = failure(&run(&[
        "simulate",
        "arm",
        "--solver",
        "verlet",
        "--out",
        s(&csv),
    ]));
    assert!(err.contains("`verlet`") && err.contains("dopri5"), "{err}");
    let err = failure(&run(&[
        "simulate",
        "arm",
        "--input",
        "M_knee=1",
        "--out",
        s(&csv),
    ]));
    assert!(err.contains("M_shoulder, M_elbow"), "{err}");
    let err = failure(&run(&["simulate", "armm", "--out", s(&csv)]));
    assert!(err.contains("unknown model `armm`"), "{err}");
}

#[test]
fn set_and_init_and_input_change_the_run() {
    let dir = scratch("init");
    let csv = dir.join("x.csv");
    success(&run(&[
        "simulate",
        "arm",
        "--init",
        "phi1=0.25",
        "--init",
        "phi2_dot=-3",
        "--t-end",
        "0.1",
        "--out",
        s(&csv),
    ]));
    let (_, rows) = read_csv(&csv);
    assert_eq!(rows[0][..5], [0.0, 0.25, 1.0, 0.0, -3.0]);
    assert_eq!(rows.len(), 51);

    let err = failure(&run(&[
        "simulate",
        "arm",
        "--init",
        "phi3=1",
        "--out",
        s(&csv),
    ]));
    assert!(err.contains("phi1, phi2, phi1_dot, phi2_dot"), "{err}");

    // An elbow torque from rest accelerates the forearm (and not at all without it).
    let run_rest = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "arm",
            "--init",
            "phi2_dot=0",
            "--t-end",
            "0.01",
            "--out",
            s(&csv),
        ];
        args.extend_from_slice(extra);
        success(&run(&args));
        read_csv(&csv).1.last().unwrap()[4]
    };
    assert_eq!(run_rest(&[]), 0.0);
    let with_torque = run_rest(&["--input", "M_elbow=1.0"]);
    assert!(with_torque > 0.0, "{with_torque}");
    let heavier = run_rest(&["--input", "M_elbow=1.0", "--set", "m2=40"]);
    assert!(
        heavier > 0.0 && heavier < with_torque,
        "{heavier} vs {with_torque}"
    );
}

#[test]
fn failing_run_keeps_rows_and_names_the_step() {
    let dir = scratch("failing");
    let (csv, png) = (dir.join("f.csv"), dir.join("f.png"));
    // Forward Euler with a huge step blows up the double pendulum.
    let err = failure(&run(&[
        "simulate",
        "nlink2",
        "--solver",
        "euler",
        "--h",
        "0.05",
        "--t-end",
        "1000",
        "--init",
        "q1=1",
        "--out",
        s(&csv),
        "--plot",
        s(&png),
    ]));
    // It stops at the first sample whose outputs overflow (the kinetic energy goes
    // first, while the state is still finite), naming the time and the state.
    assert!(
        err.contains("is not finite") && err.contains("q1 ="),
        "{err}"
    );
    let t_fail: f64 = err[err.find("is not finite").unwrap()..]
        .split("at t = ")
        .nth(1)
        .and_then(|r| r.split(';').next())
        .and_then(|n| n.trim().parse().ok())
        .expect("the time in the message");
    let (_, rows) = read_csv(&csv);
    // every sample before the failing one, at t = k h, and none with a non-finite value
    assert_eq!(rows.len(), (t_fail / 0.05).round() as usize, "{err}");
    assert!(rows.iter().all(|r| r.iter().all(|v| v.is_finite())));
    assert!(rows.last().unwrap()[0] < t_fail);
    decode_png(&png);
}

#[test]
fn dopri5_takes_tolerances_other_solvers_refuse_them() {
    let dir = scratch("dopri5");
    let (csv, svg) = (dir.join("d.csv"), dir.join("d.svg"));
    success(&run(&[
        "simulate",
        "arm",
        "--solver",
        "dopri5",
        "--atol",
        "1e-10",
        "--rtol",
        "1e-10",
        "--out",
        s(&csv),
        "--plot",
        s(&svg),
    ]));
    let (_, rows) = read_csv(&csv);
    assert_eq!(rows.last().unwrap()[0], 2.0);
    assert!(rows.len() > 10);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let err = failure(&run(&[
        "simulate",
        "arm",
        "--atol",
        "1e-9",
        "--out",
        s(&csv),
    ]));
    assert!(err.contains("dopri5"), "{err}");
    let err = failure(&run(&["simulate", "arm", "--h", "-1", "--out", s(&csv)]));
    assert!(err.contains("--h must be a positive number"), "{err}");
    let err = failure(&run(&[
        "simulate",
        "arm",
        "--out",
        s(&csv),
        "--plot",
        "x.jpg",
    ]));
    assert!(err.contains(".png or .svg"), "{err}");
}

/// Pseudo-random numbers for test states (splitmix64).
fn uniform(state: &mut u64, lo: f64, hi: f64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.max(f64::MIN_POSITIVE)
}

#[test]
fn dynamics_json_round_trip_matches_the_hand_derivation() {
    let dir = scratch("dynamics");
    let mut seed = 42u64;
    let params = hand::ArmParams {
        m2: 5.0,
        cm1: 0.12,
        ..hand::ArmParams::default()
    };
    let mut states = Vec::new();
    let mut expected = Vec::new();
    let mut torques_at = Vec::new();
    for k in 0..8 {
        let q = [uniform(&mut seed, -3.0, 3.0), uniform(&mut seed, -3.0, 3.0)];
        let u = [
            uniform(&mut seed, -10.0, 10.0),
            uniform(&mut seed, -10.0, 10.0),
        ];
        let torques = [uniform(&mut seed, -5.0, 5.0), uniform(&mut seed, -5.0, 5.0)];
        // Every other state leaves "inputs" out: zeros.
        let (state, t) = if k % 2 == 0 {
            (
                serde_json::json!({"q": q, "u": u, "inputs": torques}),
                torques,
            )
        } else {
            (serde_json::json!({"q": q, "u": u}), [0.0, 0.0])
        };
        states.push(state);
        torques_at.push(t);
        expected.push((
            hand::accelerations(&params, q, u, t),
            hand::mass_matrix_and_forcing(&params, q, u, t),
        ));
    }
    let request = serde_json::json!({"params": {"m2": 5.0, "cm1": 0.12}, "states": states});
    let file = dir.join("in.json");
    std::fs::write(&file, request.to_string()).unwrap();

    let out = success(&run(&["dynamics", "arm", "--input", s(&file)]));
    let v: serde_json::Value = serde_json::from_str(&out).expect("stdout is JSON");
    assert_eq!(v["model"], "arm");
    assert_eq!(v["coordinates"], serde_json::json!(["phi1", "phi2"]));
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), expected.len());
    for ((r, (acc, (mass, forcing))), t) in results.iter().zip(&expected).zip(&torques_at) {
        // each hinge carries exactly its torque about its axis (the planar moment)
        let reactions = r["joint_reactions"].as_array().unwrap();
        assert_eq!(reactions.len(), 2);
        for (k, j) in reactions.iter().enumerate() {
            let mz = j["moment"]["child"][0].as_f64().unwrap();
            assert!((mz - t[k]).abs() < 1e-9, "{}: {mz} vs {}", j["joint"], t[k]);
            assert_eq!(j["force"]["ground"].as_array().unwrap().len(), 2);
        }
        let got: Vec<f64> = serde_json::from_value(r["accelerations"].clone()).unwrap();
        let scale = acc[0].abs().max(acc[1].abs());
        for i in 0..2 {
            assert!(rel(got[i], acc[i], scale) < 1e-12, "{got:?} vs {acc:?}");
        }
        let m: Vec<Vec<f64>> = serde_json::from_value(r["mass_matrix"].clone()).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                assert!(rel(m[i][j], mass[i][j], mass[0][0]) < 1e-12);
            }
        }
        let f: Vec<f64> = serde_json::from_value(r["forcing"].clone()).unwrap();
        let fscale = forcing[0].abs().max(forcing[1].abs());
        for i in 0..2 {
            assert!(
                rel(f[i], forcing[i], fscale) < 1e-12,
                "{f:?} vs {forcing:?}"
            );
        }
        assert!(r["kinetic_energy"].as_f64().unwrap() > 0.0);
        assert_eq!(r["potential_energy"].as_f64(), Some(0.0));
    }

    // The same through stdin.
    let out2 = success(&run_stdin(
        &["dynamics", "arm", "--input", "-"],
        &request.to_string(),
    ));
    assert_eq!(out2, out);
}

#[test]
fn dynamics_rejects_bad_input_clearly() {
    let bad = |json: &str| failure(&run_stdin(&["dynamics", "arm", "--input", "-"], json));
    let err = bad("{\"states\": [");
    assert!(err.contains("invalid JSON"), "{err}");
    let err = bad(r#"{"states": [{"q": [1, 2, 3], "u": [0, 0]}]}"#);
    assert!(
        err.contains("states[0].q has 3 entries") && err.contains("needs 2"),
        "{err}"
    );
    let err = bad(r#"{"states": [{"q": [1, 2], "u": [0, 0]}, {"q": [1, 2], "u": [0]}]}"#);
    assert!(err.contains("states[1].u has 1 entries"), "{err}");
    let err = bad(r#"{"states": [{"q": [1, 2], "u": [0, 0], "inputs": [1]}]}"#);
    assert!(err.contains("M_shoulder, M_elbow"), "{err}");
    let err = bad(r#"{"params": {"m3": 1}, "states": [{"q": [1, 2], "u": [0, 0]}]}"#);
    assert!(err.contains("`m3`") && err.contains("m1, m2"), "{err}");
    let err = bad(r#"{"states": [{"q": [1, 2], "v": [0, 0]}]}"#);
    assert!(err.contains("unknown field `v`"), "{err}");
    let err = bad(r#"{"states": []}"#);
    assert!(err.contains("at least one state"), "{err}");
    let err = failure(&run(&[
        "dynamics",
        "arm",
        "--input",
        "/nonexistent/in.json",
    ]));
    assert!(err.contains("/nonexistent/in.json"), "{err}");
}

#[test]
fn equations_compare_hand_prints_both_and_a_tiny_difference() {
    let out = success(&run(&["equations", "arm", "--compare-hand"]));
    assert!(out.contains("=== Generated equations"), "{out}");
    assert!(out.contains("=== Hand derivation"), "{out}");
    assert!(out.contains(hand::TEXT.trim_end()));
    let model = biomotion::models::by_name("arm").unwrap();
    assert!(out.contains(model.equations_text().trim_end()));
    let max: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("max relative difference: "))
        .expect("max difference line")
        .trim()
        .parse()
        .unwrap();
    assert!(max < 1e-12, "{max}");

    let err = failure(&run(&["equations", "nlink2", "--compare-hand"]));
    assert!(err.contains("only `arm` has a hand derivation"), "{err}");
    let plain = success(&run(&["equations", "nlink2"]));
    assert!(
        plain.contains("nlink2") && plain.contains("M[1,1]"),
        "{plain}"
    );
    let latex = success(&run(&["equations", "arm", "--latex"]));
    assert!(latex.contains("\\begin{aligned}"), "{latex}");
    // a multi-letter name is set upright once (it was wrapped twice)
    let latex = success(&run(&["equations", "cart_pole", "--latex"]));
    assert!(latex.contains("\\mathrm{mc}"), "{latex}");
    assert!(!latex.contains("\\mathrm{\\mathrm"), "{latex}");
}

#[test]
fn plot_command_redraws_a_csv() {
    let dir = scratch("plot");
    let (csv, png) = (dir.join("n.csv"), dir.join("n.png"));
    success(&run(&[
        "simulate",
        "nlink3",
        "--init",
        "q1=1",
        "--t-end",
        "1",
        "--out",
        s(&csv),
    ]));
    let out = success(&run(&["plot", "nlink3", s(&csv), "--out", s(&png)]));
    assert!(out.contains("1001 samples"), "{out}");
    decode_png(&png);
    let err = failure(&run(&["plot", "arm", s(&csv), "--out", s(&png)]));
    assert!(err.contains("no column `phi1`"), "{err}");
}

#[test]
fn library_plot_draws_a_trajectory() {
    // A trajectory plotted directly through the library, as tests and scripts can.
    let dir = scratch("library_plot");
    let model = biomotion::models::by_name("arm").unwrap();
    let times: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
    let states: Vec<Vec<f64>> = times.iter().map(|t| vec![*t, -*t, 1.0, -1.0]).collect();
    let png = dir.join("lib.png");
    biomotion::plot::plot_coordinates(model.as_ref(), &times, &states, &png).unwrap();
    let (w, _, pixels, bpp) = decode_png(&png);
    assert_eq!(w, biomotion::plot::WIDTH);
    assert!(count_color(&pixels, bpp, [214, 39, 40]) > 200);
    let wrong = vec![vec![0.0; 3]];
    assert!(biomotion::plot::plot_coordinates(model.as_ref(), &[0.0], &wrong, &png).is_err());
    assert!(biomotion::plot::plot_coordinates(model.as_ref(), &[], &[], &png).is_err());
}

#[test]
fn library_setup_checks_names() {
    use biomotion::setup::*;
    assert_eq!(
        parse_assignment(" m1 = 2.5").unwrap(),
        ("m1".to_string(), 2.5)
    );
    assert!(matches!(
        parse_assignment("=1"),
        Err(SetupError::NotAnAssignment(_))
    ));
    assert!(matches!(
        parse_assignment("m1=abc"),
        Err(SetupError::NotANumber { .. })
    ));
    assert!(matches!(
        parse_assignment("m1=inf"),
        Err(SetupError::NotFinite { .. })
    ));
    let mut arm = model_by_name("arm").unwrap();
    apply_params(arm.as_mut(), [("m2", 5.0)]).unwrap();
    assert_eq!(arm.param("m2").unwrap(), 5.0);
    let x = initial_state(arm.as_ref(), [("phi2_dot", -3.0)]).unwrap();
    assert_eq!(x, vec![1.0, 1.0, 0.0, -3.0]);
    let u = constant_inputs(arm.as_ref(), [("M_elbow", 2.0)]).unwrap();
    assert_eq!(u, vec![0.0, 2.0]);
    assert!(model_by_name("leg").is_err());
}

#[test]
fn library_hand_check_agrees_for_any_parameters() {
    use biomotion::hand_check::compare_arm;
    use biomotion::models::arm::Params;
    let c = compare_arm(&Params::default(), 20, 7);
    assert_eq!(c.states.len(), 20);
    assert!(c.max_relative_difference() < 1e-12, "{c:?}");
    // Distinct values for every parameter: a wrong mapping to the hand
    // derivation's parameters would show.
    let p = Params {
        m1: 2.0,
        m2: 5.0,
        I1: 0.03,
        I2: 0.02,
        d1: 0.4,
        d2: 0.35,
        cm1: 0.2,
        cm2: 0.1,
    };
    let c = compare_arm(&p, 20, 8);
    assert!(c.max_relative_difference() < 1e-12, "{c:?}");
    // Different seeds give different states.
    assert_ne!(c.states[0].q, compare_arm(&p, 1, 9).states[0].q);
}

#[test]
fn library_plot_samples_keep_first_and_last() {
    use biomotion::plot::PlotSamples;
    use biomotion::runtime::SampleSink;
    let keep = |stride: usize, n: usize| {
        let mut s = PlotSamples::every(stride);
        for k in 0..n {
            s.sample(k as f64, &[k as f64]).unwrap();
        }
        s.finish().times
    };
    assert_eq!(keep(3, 10), vec![0.0, 3.0, 6.0, 9.0]);
    assert_eq!(keep(4, 10), vec![0.0, 4.0, 8.0, 9.0]);
    assert_eq!(keep(1, 3), vec![0.0, 1.0, 2.0]);
    let t = PlotSamples::for_expected(100_001, 5000);
    let mut t = t;
    for k in 0..100_001 {
        t.sample(k as f64, &[0.0]).unwrap();
    }
    let kept = t.finish();
    assert!(kept.len() <= 5001 && kept.len() > 4000, "{}", kept.len());
    assert_eq!(kept.times.last(), Some(&100_000.0));
}

#[test]
fn javelin_command_prints_the_distance_of_the_throw() {
    let out = run(&["javelin", "--release", "0.5,0,0.1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d: f64 = String::from_utf8_lossy(&out.stdout).trim().parse().unwrap();
    let lib = biomotion::experiments::javelin::throw_distance(
        [0.5, 0.0, 0.1],
        biomotion::experiments::javelin::Landing::FirstStepBelowGround,
    )
    .unwrap()
    .distance;
    assert!((d - lib).abs() < 1e-4 && d > 50.0, "{d} vs {lib}");
    let out = run(&["javelin", "--release", "0.5,0"]);
    assert!(!out.status.success());
}

#[test]
fn experiment_command_prints_a_table_and_writes_the_figure() {
    let dir = scratch("experiment");
    let out = run(&[
        "experiment",
        "cyclist-step-size",
        "--out-dir",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("h [s]") && text.contains("20.00"), "{text}");
    let png = std::fs::read(dir.join("cyclist-step-size.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    let listing = run(&["experiment"]);
    assert!(String::from_utf8_lossy(&listing.stdout).contains("knee-moment-arm-sweep"));
    let bad = run(&["experiment", "cyclist-stepsize"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("cyclist-step-size"));
}

#[test]
fn every_chapter_model_simulates_with_its_listing_defaults() {
    let dir = scratch("chapter-models");
    for (model, first_columns) in [
        ("cyclist", "t,x,x_dot"),
        ("arm_vertical", "t,phi1,phi2,phi1_dot,phi2_dot"),
        ("muscle_ramp", "t,L_CE"),
        ("knee_extension", "t,phi,phi_dot,L_CE"),
        ("javelin", "t,x,y,theta"),
    ] {
        let csv = dir.join(format!("{model}.csv"));
        let png = dir.join(format!("{model}.png"));
        let out = run(&[
            "simulate",
            model,
            "--out",
            csv.to_str().unwrap(),
            "--plot",
            png.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{model}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        assert!(
            text.starts_with(first_columns),
            "{model}: {}",
            text.lines().next().unwrap()
        );
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    }
    // muscle models also have the force column
    let text = std::fs::read_to_string(dir.join("muscle_ramp.csv")).unwrap();
    assert!(text.lines().next().unwrap().split(',').any(|c| c == "F"));
}

/// `biomotion moment-arms`: the knee extension's constant moment arm `R_f` over the
/// range and its length falling by `R_f` per radian, as CSV and a plot; a muscle or
/// coordinate the model does not have is named with the ones it has.
#[test]
fn moment_arms_sweeps_a_coordinate() {
    let dir = scratch("moment_arms");
    let png = dir.join("arms.png");
    let out = success(&run(&[
        "moment-arms",
        "knee_extension",
        "--from",
        "1.0",
        "--to",
        "3.0",
        "--steps",
        "5",
        "--plot",
        png.to_str().unwrap(),
    ]));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "phi,vastus_L_m,vastus_moment_arm_phi");
    assert_eq!(lines.len(), 6);
    let rows: Vec<Vec<f64>> = lines[1..]
        .iter()
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    for (k, r) in rows.iter().enumerate() {
        assert!((r[0] - (1.0 + 0.5 * k as f64)).abs() < 1e-12);
        // L = L_90 - (phi - pi/2) R_f
        assert!((r[1] - (0.31 - (r[0] - std::f64::consts::FRAC_PI_2) * 0.033)).abs() < 1e-12);
        assert!((r[2] - 0.033).abs() < 1e-12);
    }
    let (w, h, _, _) = decode_png(&png);
    assert!(w > 600 && h > 400);
    let err = failure(&run(&[
        "moment-arms",
        "knee_extension",
        "--muscle",
        "soleus",
    ]));
    assert!(
        err.contains("no muscle `soleus`; its muscles are: vastus"),
        "{err}"
    );
    let err = failure(&run(&[
        "moment-arms",
        "knee_extension",
        "--coordinate",
        "psi",
    ]));
    assert!(
        err.contains("no coordinate `psi`; its coordinates are: phi"),
        "{err}"
    );
    let err = failure(&run(&["moment-arms", "arm"]));
    assert!(err.contains("model `arm` has no muscles"), "{err}");
}

/// `induced-accelerations`: along a run of the arm with constant joint torques, each
/// sample's parts (gravity, the two torques, the velocity products) sum to the total,
/// the shoulder torque's part at rest is `M^-1 [T, 0]`, and a plot is drawn.
#[test]
fn induced_accelerations_along_a_run() {
    let dir = scratch("induced");
    let png = dir.join("induced.png");
    let out = success(&run(&[
        "induced-accelerations",
        "arm",
        "--input",
        "M_shoulder=2.0",
        "--t-end",
        "0.4",
        "--dt-out",
        "0.1",
        "--plot",
        png.to_str().unwrap(),
    ]));
    let lines: Vec<&str> = out.lines().collect();
    let head: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(head[0], "time");
    assert_eq!(head[1], "phi1_dot_rate_from_gravity");
    assert_eq!(head.len(), 1 + 2 * 5);
    assert_eq!(lines.len(), 6, "samples at 0, 0.1, .., 0.4");
    for l in &lines[1..] {
        let r: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
        for k in 0..2 {
            let parts: f64 = r[1 + 5 * k..5 + 5 * k].iter().sum();
            assert!((parts - r[5 + 5 * k]).abs() < 1e-9 * (1.0 + r[5 + 5 * k].abs()));
        }
    }
    let m = biomotion::models::by_name("arm").unwrap();
    let mut mm = nalgebra::DMatrix::zeros(2, 2);
    m.mass_matrix(&m.default_state(), &mut mm).unwrap();
    let a = mm
        .lu()
        .solve(&nalgebra::DVector::from_vec(vec![2.0, 0.0]))
        .unwrap();
    let r: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    let shoulder = head
        .iter()
        .position(|h| *h == "phi1_dot_rate_from_shoulder_torque")
        .unwrap();
    assert!(
        (r[shoulder] - a[0]).abs() < 1e-12,
        "{} vs {}",
        r[shoulder],
        a[0]
    );
    let (w, h, _, _) = decode_png(&png);
    assert!(w > 600 && h > 400);
}

/// `reactions`: along the arm's run with a constant shoulder torque, each sample's
/// shoulder reaction (child components) carries that torque about the hinge, the file
/// has a row per sample with the state and every joint's force, moment and point, and
/// a model without reactions or an unknown frame is an error.
#[test]
fn reactions_along_a_run() {
    let dir = scratch("reactions");
    let (csv, png) = (dir.join("arm.csv"), dir.join("arm.png"));
    success(&run(&[
        "reactions",
        "arm",
        "--input",
        "M_shoulder=2.0",
        "--t-end",
        "0.4",
        "--dt-out",
        "0.1",
        "--frame",
        "child",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]));
    let (head, rows) = read_csv(&csv);
    assert_eq!(rows.len(), 5, "samples at 0, 0.1, .., 0.4");
    let m = biomotion::models::by_name("arm").unwrap();
    let joints = m
        .joint_reactions(0.0, &m.default_state(), &[0.0; 2])
        .unwrap()
        .unwrap();
    assert_eq!(head.len(), 1 + m.n_states() + joints.len() * (2 + 1 + 2));
    let first = joints[0].joint.clone();
    let mz = head
        .iter()
        .position(|h| *h == format!("{first}_Mz"))
        .unwrap();
    for r in &rows {
        // the elbow torque is zero, so the shoulder's hinge carries exactly 2 N m
        assert!((r[mz] - 2.0).abs() < 1e-9, "{}", r[mz]);
    }
    let (w, h, _, _) = decode_png(&png);
    assert!(w > 600 && h > 400);
    // on the parent: the same hinge, the torque reversed
    let on_parent = dir.join("parent.csv");
    success(&run(&[
        "reactions",
        "arm",
        "--input",
        "M_shoulder=2.0",
        "--t-end",
        "0.2",
        "--on",
        "parent",
        "--out",
        on_parent.to_str().unwrap(),
    ]));
    let (head, rows) = read_csv(&on_parent);
    let mz = head
        .iter()
        .position(|h| *h == format!("{first}_Mz"))
        .unwrap();
    assert!(rows.iter().all(|r| (r[mz] + 2.0).abs() < 1e-9));
    let big = dir.join("big.csv");
    let err = failure(&run(&[
        "reactions",
        "nlink50",
        "--out",
        big.to_str().unwrap(),
    ]));
    assert!(err.contains("has no joint reactions"), "{err}");
    let err = failure(&run(&[
        "reactions",
        "arm",
        "--frame",
        "elbow",
        "--out",
        big.to_str().unwrap(),
    ]));
    assert!(err.contains("unknown frame `elbow`"), "{err}");
}

/// `simulate --equilibrate` starts the knee extension's vastus at its isometric length:
/// its contractile element does not move at first, where the declared start does.
#[test]
fn simulate_equilibrates_muscles_on_request() {
    let dir = scratch("equilibrate");
    let csv = |flag: Option<&str>| {
        let out = dir.join(format!("knee{}.csv", flag.is_some()));
        let mut args = vec![
            "simulate",
            "knee_extension",
            "--t-end",
            "0.002",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(flag);
        success(&run(&args));
        let text = std::fs::read_to_string(&out).unwrap();
        let head: Vec<String> = text
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(String::from)
            .collect();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        let k = head
            .iter()
            .position(|h| h == "L_CE")
            .expect("an L_CE column");
        (rows[0][k], rows[1][k])
    };
    let (declared0, declared1) = csv(None);
    let (eq0, eq1) = csv(Some("--equilibrate"));
    assert!((eq1 - eq0).abs() < 1e-9, "{eq0} -> {eq1}");
    assert!(
        (declared1 - declared0).abs() > 1e-7,
        "{declared0} -> {declared1}"
    );
}
