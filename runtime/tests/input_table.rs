//! Input tables: readers (CSV, OpenSim `.sto`/`.mot`), validation errors with
//! their locations, linear and natural-cubic interpolation, binding to a model's
//! inputs, and models driven by a table through `ModelSystem`.

mod common;

use biomotion_runtime::input_table::Location;
use biomotion_runtime::test_problems::SpringModel;
use biomotion_runtime::{
    simulate, BindOptions, InputTable, InputTableError, Inputs, Interpolation, MissingInputs,
    Model, ModelError, ModelSystem, OdeSystem, SolverKind, SolverOptions, StepFailure, Trajectory,
};
use common::{max_error, run};
use nalgebra::DMatrix;

fn strings(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

fn table(times: &[f64], columns: &[(&str, Vec<f64>)]) -> InputTable {
    InputTable::new(
        times.to_vec(),
        columns
            .iter()
            .map(|(n, v)| (n.to_string(), v.clone()))
            .collect(),
    )
    .expect("valid table")
}

fn line(file: &str, line: usize) -> Location {
    Location::Line {
        file: file.into(),
        line,
    }
}

/// Non-uniform knots and a wiggly column (not a polynomial).
fn wiggly() -> (Vec<f64>, Vec<f64>) {
    let t = vec![0.0, 0.3, 0.45, 1.0, 1.2, 1.9, 2.5, 3.0];
    let y = t
        .iter()
        .map(|&t: &f64| (2.3 * t).sin() + 0.4 * t * t)
        .collect();
    (t, y)
}

// ---------------------------------------------------------------- interpolation

#[test]
fn linear_interpolation_is_exact_on_linear_data_and_at_the_knots() {
    let (t, y) = wiggly();
    let lin: Vec<f64> = t.iter().map(|t| 3.0 - 2.0 * t).collect();
    let tab = table(&t, &[("lin", lin), ("y", y.clone())]);
    for kind in [Interpolation::Linear, Interpolation::Cubic] {
        let f = tab.interpolant(kind);
        for k in 0..=3000 {
            let s = 3.0 * k as f64 / 3000.0;
            let v = f.value(0, s).unwrap();
            assert!(
                (v - (3.0 - 2.0 * s)).abs() < 1e-14,
                "{kind}: {v} at {s} on a line"
            );
        }
        // At the knots both interpolants return the data exactly.
        for (i, &ti) in t.iter().enumerate() {
            assert_eq!(f.value(1, ti).unwrap(), y[i], "{kind} at knot {ti}");
        }
    }
    // Linear: the midpoint of an interval is the mean of its ends.
    let f = tab.interpolant(Interpolation::Linear);
    let mid = f.value(1, 0.5 * (t[3] + t[4])).unwrap();
    assert!((mid - 0.5 * (y[3] + y[4])).abs() < 1e-15, "{mid}");
    // eval writes every column at once, the same values as value().
    let mut out = [0.0; 2];
    f.eval(1.7, &mut out).unwrap();
    assert_eq!(out, [f.value(0, 1.7).unwrap(), f.value(1, 1.7).unwrap()]);
}

/// One-sided derivatives from the left (`sign = -1`) or right (`sign = 1`) of `x`,
/// by 4-point formulas that are exact for cubics (so exact for a spline piece up to
/// rounding): (first, second).
fn one_sided(f: impl Fn(f64) -> f64, x: f64, d: f64, sign: f64) -> (f64, f64) {
    let p: Vec<f64> = (0..4).map(|k| f(x + sign * k as f64 * d)).collect();
    let first = sign * (-11.0 * p[0] + 18.0 * p[1] - 9.0 * p[2] + 2.0 * p[3]) / (6.0 * d);
    let second = (2.0 * p[0] - 5.0 * p[1] + 4.0 * p[2] - p[3]) / (d * d);
    (first, second)
}

#[test]
fn cubic_spline_is_c2_at_interior_knots_with_natural_ends() {
    let (t, y) = wiggly();
    let tab = table(&t, &[("y", y)]);
    let cubic = tab.interpolant(Interpolation::Cubic);
    let linear = tab.interpolant(Interpolation::Linear);
    let d = 1e-3; // well inside the shortest interval (0.15)
    let mut worst_linear_kink = 0.0f64;
    for &k in &t[1..t.len() - 1] {
        let s = |x: f64| cubic.value(0, x).unwrap();
        let (l1, l2) = one_sided(s, k, d, -1.0);
        let (r1, r2) = one_sided(s, k, d, 1.0);
        assert!((l1 - r1).abs() < 1e-8, "slope jumps at {k}: {l1} vs {r1}");
        assert!(
            (l2 - r2).abs() < 1e-5,
            "curvature jumps at {k}: {l2} vs {r2}"
        );
        // The check is sharp enough to see the kinks of the linear interpolant.
        let p = |x: f64| linear.value(0, x).unwrap();
        let (pl, _) = one_sided(p, k, d, -1.0);
        let (pr, _) = one_sided(p, k, d, 1.0);
        worst_linear_kink = worst_linear_kink.max((pl - pr).abs());
    }
    assert!(worst_linear_kink > 0.1, "linear kink {worst_linear_kink}");
    // Natural end conditions: zero curvature at both ends.
    let s = |x: f64| cubic.value(0, x).unwrap();
    let (_, c0) = one_sided(s, t[0], d, 1.0);
    let (_, c1) = one_sided(s, t[t.len() - 1], d, -1.0);
    assert!(
        c0.abs() < 1e-5 && c1.abs() < 1e-5,
        "end curvature {c0}, {c1}"
    );
}

/// Largest error against sin on [1, 2] of an interpolant of sin on [0, 3] with `n`
/// intervals.
fn sin_error(kind: Interpolation, n: usize) -> f64 {
    let t: Vec<f64> = (0..=n).map(|i| 3.0 * i as f64 / n as f64).collect();
    let y = t.iter().map(|t| t.sin()).collect();
    let f = table(&t, &[("sin", y)]).interpolant(kind);
    (0..=2000)
        .map(|k| 1.0 + k as f64 / 2000.0)
        .map(|s| (f.value(0, s).unwrap() - s.sin()).abs())
        .fold(0.0, f64::max)
}

#[test]
fn cubic_spline_converges_at_fourth_order_away_from_the_ends() {
    // sin'' = -sin(3) != 0 at the right end, so the natural end condition is wrong
    // there: the interior still converges at O(h^4).
    let e: Vec<f64> = [24, 48, 96]
        .iter()
        .map(|&n| sin_error(Interpolation::Cubic, n))
        .collect();
    for w in e.windows(2) {
        let p = (w[0] / w[1]).log2();
        assert!((3.7..4.3).contains(&p), "observed order {p} from {e:?}");
    }
    let l: Vec<f64> = [24, 48]
        .iter()
        .map(|&n| sin_error(Interpolation::Linear, n))
        .collect();
    let p = (l[0] / l[1]).log2();
    assert!((1.9..2.1).contains(&p), "linear order {p} from {l:?}");
    assert!(e[0] < l[0] / 50.0, "cubic {e:?} vs linear {l:?}");
}

#[test]
fn evaluation_outside_the_range_is_an_error_naming_time_and_range() {
    let tab = table(&[0.0, 1.0, 2.0], &[("u", vec![1.0, 2.0, 4.0])]);
    for kind in [Interpolation::Linear, Interpolation::Cubic] {
        let f = tab.interpolant(kind);
        assert_eq!(f.range(), (0.0, 2.0));
        assert_eq!(f.value(0, 2.0).unwrap(), 4.0);
        assert_eq!(f.value(0, 0.0).unwrap(), 1.0);
        // A few ulps past the end (rounding in t + h) is the end value.
        let just_after = f64::from_bits(2.0f64.to_bits() + 2);
        assert_eq!(f.value(0, just_after).unwrap(), 4.0);
        assert_eq!(f.value(0, -1e-300).unwrap(), 1.0);
        for t in [2.0 + 1e-9, -0.5, f64::NAN, f64::INFINITY] {
            let e = f.value(0, t).unwrap_err();
            assert!(
                matches!(e, InputTableError::OutOfRange { first, last, .. } if first == 0.0 && last == 2.0),
                "{e:?}"
            );
            let msg = e.to_string();
            assert!(
                msg.contains(&format!("time {t}")) && msg.contains("[0, 2]"),
                "{msg}"
            );
        }
    }
}

#[test]
fn the_cached_interval_does_not_change_results() {
    let (t, y) = wiggly();
    let tab = table(&t, &[("y", y.clone())]);
    for kind in [Interpolation::Linear, Interpolation::Cubic] {
        let f = tab.interpolant(kind);
        // A pseudo-random order of times, including the knots themselves.
        let mut times: Vec<f64> = (0..200).map(|k| ((k * 37) % 200) as f64 * 0.015).collect();
        times.extend(&t);
        times.extend(t.iter().rev());
        for &s in &times {
            let fresh = tab.interpolant(kind).value(0, s).unwrap();
            assert_eq!(f.value(0, s).unwrap(), fresh, "{kind} at {s}");
            if kind == Interpolation::Linear {
                // Against a linear search, independently of the interval lookup.
                let i = (0..t.len() - 1).rfind(|&i| t[i] <= s).unwrap();
                let w = (s - t[i]) / (t[i + 1] - t[i]);
                let want = (1.0 - w) * y[i] + w * y[i + 1];
                assert!((fresh - want).abs() < 1e-14, "{fresh} vs {want} at {s}");
            }
        }
    }
}

// ---------------------------------------------------------------- validation

#[test]
fn tables_in_memory_reject_bad_times_and_values_naming_the_row() {
    let new = |t: Vec<f64>, v: Vec<f64>| InputTable::new(t, vec![("u".into(), v)]);
    let e = new(vec![0.0, 1.0, 1.0], vec![0.0; 3]).unwrap_err();
    assert!(
        matches!(e, InputTableError::NotIncreasing { at: Location::Row(2), time, previous } if time == 1.0 && previous == 1.0),
        "{e:?}"
    );
    assert!(e.to_string().contains("row 2"), "{e}");
    let e = new(vec![0.0, 2.0, 1.5], vec![0.0; 3]).unwrap_err();
    assert!(
        matches!(e, InputTableError::NotIncreasing { at: Location::Row(2), time, .. } if time == 1.5),
        "{e:?}"
    );
    let e = new(vec![0.0, f64::NAN], vec![0.0; 2]).unwrap_err();
    assert!(
        matches!(&e, InputTableError::NonFinite { at: Location::Row(1), column, .. } if column == "time"),
        "{e:?}"
    );
    let e = new(vec![0.0, 1.0], vec![0.0, f64::INFINITY]).unwrap_err();
    assert!(
        matches!(&e, InputTableError::NonFinite { at: Location::Row(1), column, value } if column == "u" && value.is_infinite()),
        "{e:?}"
    );
    let e = new(vec![0.0], vec![1.0]).unwrap_err();
    assert!(
        matches!(e, InputTableError::TooFewRows { rows: 1, .. }),
        "{e:?}"
    );
    let e = new(vec![0.0, 1.0], vec![1.0]).unwrap_err();
    assert!(
        matches!(
            e,
            InputTableError::ColumnLength {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let e = InputTable::new(
        vec![0.0, 1.0],
        vec![("u".into(), vec![0.0; 2]), ("u".into(), vec![0.0; 2])],
    )
    .unwrap_err();
    assert!(
        matches!(&e, InputTableError::DuplicateColumn { name, .. } if name == "u"),
        "{e:?}"
    );
}

// ---------------------------------------------------------------- CSV

#[test]
fn csv_finds_the_time_column_by_name_in_any_case_and_position() {
    let text = "# measured\nforce, Time ,other\n1.5, 0, 7\n2.5, 0.5, 8\n4.5, 1.0, 9\n";
    let tab = InputTable::from_csv_str(text, "run.csv").unwrap();
    assert_eq!(tab.times(), &[0.0, 0.5, 1.0]);
    assert_eq!(tab.column_names(), &strings(&["force", "other"]));
    assert_eq!(tab.column("force").unwrap(), vec![1.5, 2.5, 4.5]);
    assert_eq!(tab.column("other").unwrap(), vec![7.0, 8.0, 9.0]);
    assert_eq!(tab.in_degrees(), None);
    assert_eq!(tab.source(), "run.csv");
    let tab = InputTable::from_csv_str("T,u\n0,1\n1,3\n", "t.csv").unwrap();
    assert_eq!(tab.times(), &[0.0, 1.0]);
    let f = tab.interpolant(Interpolation::Linear);
    assert_eq!(f.value(0, 0.25).unwrap(), 1.5);
}

#[test]
fn csv_errors_name_the_file_the_line_and_the_column() {
    let read = |text: &str| InputTable::from_csv_str(text, "in.csv").unwrap_err();
    let e = read("t,force\n0,1\n0.1,abc\n");
    assert!(
        matches!(&e, InputTableError::BadNumber { at, column, text } if *at == line("in.csv", 3) && column == "force" && text == "abc"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "`in.csv` line 3: column `force`: `abc` is not a number"
    );
    let e = read("t,force\n0,1\n0.2,2\n0.1,3\n");
    assert!(
        matches!(&e, InputTableError::NotIncreasing { at, time, previous } if *at == line("in.csv", 4) && *time == 0.1 && *previous == 0.2),
        "{e:?}"
    );
    let e = read("t,force\n0,1\n0.1,NaN\n");
    assert!(
        matches!(&e, InputTableError::NonFinite { at, column, .. } if *at == line("in.csv", 3) && column == "force"),
        "{e:?}"
    );
    let e = read("t,force\n0,1\n0.1\n");
    assert!(
        matches!(&e, InputTableError::FieldCount { at, expected: 2, got: 1 } if *at == line("in.csv", 3)),
        "{e:?}"
    );
    let e = read("seconds,force\n0,1\n1,2\n");
    assert!(
        matches!(&e, InputTableError::NoTimeColumn { at, .. } if *at == line("in.csv", 1)),
        "{e:?}"
    );
    let e = read("t,time,force\n0,0,1\n1,1,2\n");
    assert!(
        matches!(&e, InputTableError::Malformed { at, message } if *at == line("in.csv", 1) && message.contains("two time columns")),
        "{e:?}"
    );
    let e = read("t,force\n0,1\n");
    assert!(
        matches!(e, InputTableError::TooFewRows { rows: 1, .. }),
        "{e:?}"
    );
}

// ---------------------------------------------------------------- OpenSim storage

const STO: &str = "torques\nversion=1\nnRows=3\nnColumns=3\ninDegrees=no\nendheader\n\
time\tknee_torque\thip_torque\n\
0.0\t1.0\t-2.0\n\
0.5\t1.5\t-1.0\n\
1.0\t3.0\t0.0\n";

#[test]
fn reads_an_opensim_sto_file() {
    let tab = InputTable::from_storage_str(STO, "torques.sto").unwrap();
    assert_eq!(tab.times(), &[0.0, 0.5, 1.0]);
    assert_eq!(tab.column_names(), &strings(&["knee_torque", "hip_torque"]));
    assert_eq!(tab.column("knee_torque").unwrap(), vec![1.0, 1.5, 3.0]);
    assert_eq!(tab.column("hip_torque").unwrap(), vec![-2.0, -1.0, 0.0]);
    assert_eq!(tab.in_degrees(), Some(false));

    // The same from a file, chosen by extension; errors then name the path.
    let dir = std::env::temp_dir().join(format!("biomotion-input-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("torques.sto");
    std::fs::write(&path, STO).unwrap();
    assert_eq!(InputTable::from_path(&path).unwrap().times(), tab.times());
    let bad = dir.join("bad.mot");
    std::fs::write(&bad, STO.replace("1.5\t-1.0", "1.5\t-1,0")).unwrap();
    let e = InputTable::from_path(&bad).unwrap_err();
    let want = format!(
        "`{}` line 9: column `hip_torque`: `-1,0` is not a number",
        bad.display()
    );
    assert_eq!(e.to_string(), want);
    let e = InputTable::from_path(dir.join("missing.csv")).unwrap_err();
    assert!(matches!(e, InputTableError::Io { .. }), "{e:?}");
    let e = InputTable::from_path(dir.join("torques.xlsx")).unwrap_err();
    assert!(matches!(e, InputTableError::UnknownFormat { .. }), "{e:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn reads_older_mot_headers_and_reports_degrees_without_converting() {
    // nRows/nColumns before endheader, no version; OpenSim 4 description lines and
    // blank lines in the header; space-separated labels and data.
    let mot = "Coordinates\nnRows=2\nnColumns=3\ninDegrees=yes\n\n\
Units are S.I. units (second, meters, Newtons, ...)\n\
If the header above contains a line with 'inDegrees', this indicates whether rotational values are in degrees (yes) or radians (no).\n\n\
endheader\n\ntime   knee_angle  pelvis_tx\n0   90   0.5\n1  180   0.7\n";
    let mut tab = InputTable::from_storage_str(mot, "walk.mot").unwrap();
    assert_eq!(tab.in_degrees(), Some(true));
    assert_eq!(
        tab.column("knee_angle").unwrap(),
        vec![90.0, 180.0],
        "not converted"
    );
    tab.degrees_to_radians(&["knee_angle"]).unwrap();
    let rad = tab.column("knee_angle").unwrap();
    assert_eq!(rad, vec![std::f64::consts::FRAC_PI_2, std::f64::consts::PI]);
    tab.degrees_to_radians(&["knee_angle"]).unwrap();
    assert_eq!(tab.column("knee_angle").unwrap(), rad, "converted once");
    assert_eq!(tab.column("pelvis_tx").unwrap(), vec![0.5, 0.7]);
    let e = tab.degrees_to_radians(&["hip_angle"]).unwrap_err();
    assert!(
        matches!(&e, InputTableError::NoSuchColumn { name, .. } if name == "hip_angle"),
        "{e:?}"
    );

    // SIMM's `datarows`/`datacolumns`, and a header without counts.
    let simm = "name walk\ndatacolumns 2\ndatarows 2\nendheader\ntime x\n0 1\n1 2\n";
    assert_eq!(
        InputTable::from_storage_str(simm, "walk.mot")
            .unwrap()
            .column("x")
            .unwrap(),
        vec![1.0, 2.0]
    );
    let bare = "endheader\ntime x\n0 1\n1 2\n";
    let tab = InputTable::from_storage_str(bare, "bare.sto").unwrap();
    assert_eq!((tab.n_rows(), tab.in_degrees()), (2, None));
}

#[test]
fn storage_errors_name_the_file_the_line_and_what_is_wrong() {
    let read = |text: &str| InputTable::from_storage_str(text, "t.sto").unwrap_err();
    // Missing endheader: points at the line that looks like the labels.
    let e = read("torques\nversion=1\nnRows=2\ntime\tu\n0\t1\n1\t2\n");
    assert!(
        matches!(&e, InputTableError::MissingEndheader { at, lines: 6, labels: Some(_) } if *at == line("t.sto", 4)),
        "{e:?}"
    );
    assert!(e.to_string().contains("endheader"), "{e}");
    let e = read("torques\nversion=1\n");
    assert!(
        matches!(&e, InputTableError::MissingEndheader { at, labels: None, .. } if *at == line("t.sto", 2)),
        "{e:?}"
    );
    // nRows / nColumns against the data, at the header line.
    let e = read(&STO.replace("nRows=3", "nRows=4"));
    assert!(
        matches!(&e, InputTableError::CountMismatch { at, key, declared: 4, found: 3, .. } if *at == line("t.sto", 3) && key == "nRows"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "`t.sto` line 3: the header says nRows=4 but the file has 3 data rows"
    );
    let e = read(&STO.replace("nColumns=3", "nColumns=2"));
    assert!(
        matches!(&e, InputTableError::CountMismatch { at, declared: 2, found: 3, .. } if *at == line("t.sto", 4)),
        "{e:?}"
    );
    // Data rows.
    let e = read(&STO.replace("0.5\t1.5", "0.5\t1.5x"));
    assert!(
        matches!(&e, InputTableError::BadNumber { at, column, .. } if *at == line("t.sto", 9) && column == "knee_torque"),
        "{e:?}"
    );
    let e = read(&STO.replace("1.0\t3.0\t0.0", "1.0\t3.0"));
    assert!(
        matches!(&e, InputTableError::FieldCount { at, expected: 3, got: 2 } if *at == line("t.sto", 10)),
        "{e:?}"
    );
    let e = read(&STO.replace("1.0\t3.0", "0.5\t3.0"));
    assert!(
        matches!(&e, InputTableError::NotIncreasing { at, time, previous } if *at == line("t.sto", 10) && *time == 0.5 && *previous == 0.5),
        "{e:?}"
    );
    let e = read(&STO.replace("-1.0", "inf"));
    assert!(
        matches!(&e, InputTableError::NonFinite { at, column, .. } if *at == line("t.sto", 9) && column == "hip_torque"),
        "{e:?}"
    );
    // Header values and labels.
    let e = read(&STO.replace("time\t", "frame\t"));
    assert!(
        matches!(&e, InputTableError::NoTimeColumn { at, found, .. } if *at == line("t.sto", 7) && found == "frame"),
        "{e:?}"
    );
    let e = read(&STO.replace("inDegrees=no", "inDegrees=maybe"));
    assert!(
        matches!(&e, InputTableError::Malformed { at, message } if *at == line("t.sto", 5) && message.contains("inDegrees")),
        "{e:?}"
    );
    let e = read(&STO.replace("nRows=3", "nRows=three"));
    assert!(
        matches!(&e, InputTableError::Malformed { at, .. } if *at == line("t.sto", 3)),
        "{e:?}"
    );
    let e = read(&STO.replace("version=1", "DataType=Vec3"));
    assert!(
        matches!(&e, InputTableError::Malformed { at, message } if *at == line("t.sto", 2) && message.contains("DataType")),
        "{e:?}"
    );
    let e = read(&STO.replace("hip_torque", "knee_torque"));
    assert!(
        matches!(&e, InputTableError::DuplicateColumn { at, name } if *at == line("t.sto", 7) && name == "knee_torque"),
        "{e:?}"
    );
    let e = read("x\nendheader\n\n");
    assert!(
        matches!(&e, InputTableError::Malformed { at, .. } if *at == line("t.sto", 2)),
        "{e:?}"
    );
}

// ---------------------------------------------------------------- binding

#[test]
fn binding_maps_columns_to_inputs_by_name_and_reports_missing_inputs() {
    let tab = InputTable::from_storage_str(STO, "torques.sto").unwrap();
    let inputs = strings(&["hip_torque", "ankle_torque", "knee_torque"]);
    let bound = tab.bind(&inputs, BindOptions::default()).unwrap();
    assert_eq!(bound.missing_inputs(), &strings(&["ankle_torque"]));
    assert_eq!(bound.interpolation(), Interpolation::Linear);
    let mut u = [f64::NAN; 3];
    bound.write(0.25, &mut u).unwrap();
    assert_eq!(u, [-1.5, 0.0, 1.25]);
    bound.write(1.0, &mut u).unwrap();
    assert_eq!(u, [0.0, 0.0, 3.0]);
    let e = bound.write(1.5, &mut u).unwrap_err();
    assert!(matches!(e, InputTableError::OutOfRange { .. }), "{e:?}");
    let e = bound.write(0.5, &mut [0.0; 2]).unwrap_err();
    assert!(
        matches!(
            e,
            InputTableError::SliceLength {
                expected: 3,
                got: 2
            }
        ),
        "{e:?}"
    );

    let strict = BindOptions::new(Interpolation::Cubic).missing(MissingInputs::Error);
    let e = tab.bind(&inputs, strict).unwrap_err();
    assert!(
        matches!(&e, InputTableError::MissingInputs { missing, .. } if *missing == strings(&["ankle_torque"])),
        "{e:?}"
    );
    let all = tab
        .bind(&strings(&["knee_torque", "hip_torque"]), strict)
        .unwrap();
    assert!(all.missing_inputs().is_empty());
    assert_eq!(all.interpolation(), Interpolation::Cubic);
}

#[test]
fn a_column_that_names_no_input_is_an_error_listing_the_inputs() {
    let tab =
        InputTable::from_storage_str(&STO.replace("knee_torque", "kne_torque"), "t.sto").unwrap();
    let inputs = strings(&["knee_torque", "hip_torque"]);
    let e = tab.bind(&inputs, BindOptions::default()).unwrap_err();
    assert!(
        matches!(&e, InputTableError::UnknownColumns { columns, suggestions, inputs: listed, .. }
            if *columns == strings(&["kne_torque"])
            && *suggestions == vec![Some("knee_torque".to_string())]
            && *listed == inputs),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "t.sto: column `kne_torque` (did you mean `knee_torque`?) is not an input of the model; \
         the model's inputs are: `knee_torque`, `hip_torque`"
    );
    let e = tab
        .bind(&strings(&["elbow"]), BindOptions::default())
        .unwrap_err();
    assert!(
        matches!(&e, InputTableError::UnknownColumns { columns, suggestions, .. }
            if columns.len() == 2 && suggestions.iter().all(Option::is_none)),
        "{e:?}"
    );
    assert!(e.to_string().contains("`elbow`"), "{e}");
}

// ---------------------------------------------------------------- driving a model

fn force_table(times: &[f64], force: impl Fn(f64) -> f64) -> InputTable {
    table(
        times,
        &[("force", times.iter().map(|&t| force(t)).collect())],
    )
}

fn bound(tab: &InputTable, model: &dyn Model, kind: Interpolation) -> Inputs<'static> {
    Inputs::table(
        tab.bind(&model.input_names(), BindOptions::new(kind))
            .unwrap(),
    )
}

#[test]
fn a_linear_table_drives_a_model_exactly_and_keeps_its_analytic_jacobian() {
    // Free mass (no spring): m q'' = a + b t, so q = (a t^2/2 + b t^3/6) / m, a
    // cubic that RK4 and dopri5 integrate exactly.  Knots off the step grid.
    let model = SpringModel {
        mass: 2.0,
        stiffness: 0.0,
    };
    let (a, b) = (1.5, -0.8);
    let tab = force_table(&[0.0, 0.37, 1.1, 2.0], |t| a + b * t);
    let exact = |t: f64| {
        vec![
            (a * t * t / 2.0 + b * t * t * t / 6.0) / model.mass,
            (a * t + b * t * t / 2.0) / model.mass,
        ]
    };
    for kind in [Interpolation::Linear, Interpolation::Cubic] {
        let sys = ModelSystem::new(&model, bound(&tab, &model, kind)).unwrap();
        let mut jac = DMatrix::zeros(2, 2);
        assert!(
            sys.jacobian(0.5, &[0.0, 0.0], &mut jac).unwrap(),
            "analytic"
        );
        // t_end is the table's last time.
        let (traj, _) = run(
            &sys,
            SolverKind::Rk4,
            &[0.0, 0.0],
            &SolverOptions::new(0.01, 2.0),
        );
        assert_eq!(*traj.times.last().unwrap(), 2.0);
        let err = max_error(&traj, exact);
        assert!(err < 1e-13, "{kind} rk4 error {err}");
        let opts = SolverOptions::new(0.05, 2.0).with_tolerances(1e-10, 1e-10);
        let (traj, _) = run(&sys, SolverKind::Dopri5, &[0.0, 0.0], &opts);
        let err = max_error(&traj, exact);
        assert!(err < 1e-12, "{kind} dopri5 error {err}");
    }
}

#[test]
fn a_piecewise_linear_table_with_steps_on_its_knots_integrates_exactly() {
    // Knots every 0.25 s, steps of 0.05 s: on each step the force is linear, so
    // RK4 is exact for q'' = F / m.  The exact solution integrates the interpolant.
    let model = SpringModel {
        mass: 0.5,
        stiffness: 0.0,
    };
    let knots: Vec<f64> = (0..=8).map(|i| 0.25 * i as f64).collect();
    let force = [0.0, 2.0, -1.0, 3.0, 3.0, 0.5, -2.0, 1.0, 0.0];
    let tab = table(&knots, &[("force", force.to_vec())]);
    let sys = ModelSystem::new(&model, bound(&tab, &model, Interpolation::Linear)).unwrap();
    let exact = |t: f64| {
        // Integrate segment by segment: F = f0 + s (tau), tau in [0, h].
        let (mut q, mut v) = (0.0, 0.0);
        for i in 0..8 {
            let t0 = knots[i];
            if t <= t0 {
                break;
            }
            let h = (t - t0).min(0.25);
            let s = (force[i + 1] - force[i]) / 0.25;
            let f0 = force[i];
            q += v * h + (f0 * h * h / 2.0 + s * h * h * h / 6.0) / model.mass;
            v += (f0 * h + s * h * h / 2.0) / model.mass;
        }
        vec![q, v]
    };
    let (traj, _) = run(
        &sys,
        SolverKind::Rk4,
        &[0.0, 0.0],
        &SolverOptions::new(0.05, 2.0),
    );
    let err = max_error(&traj, exact);
    assert!(err < 1e-13, "error {err}");
    // A step size that straddles the knots is not exact: the exactness above is
    // a property of the steps on the knots, not of the check.
    let (traj, _) = run(
        &sys,
        SolverKind::Rk4,
        &[0.0, 0.0],
        &SolverOptions::new(0.1, 2.0),
    );
    let err = max_error(&traj, exact);
    assert!(err > 1e-6, "error {err}");
}

#[test]
fn a_table_ramp_matches_the_spring_ramp_response() {
    let model = SpringModel::default();
    let tab = force_table(&[0.0, 5.0], |t| t);
    let sys = ModelSystem::new(&model, bound(&tab, &model, Interpolation::Cubic)).unwrap();
    let opts = SolverOptions::new(0.01, 5.0);
    let (traj, _) = run(&sys, SolverKind::Rk4, &model.default_state(), &opts);
    let err = max_error(&traj, |t| model.exact_ramp_response(t));
    assert!(err < 1e-8, "ramp response error {err}");
    // Identical to the same input given as a closure of time.
    let closure = ModelSystem::new(&model, Inputs::time(|t, u| u[0] = t)).unwrap();
    let (reference, _) = run(&closure, SolverKind::Rk4, &model.default_state(), &opts);
    let diff = traj
        .states
        .iter()
        .zip(&reference.states)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(diff < 1e-14, "table vs closure {diff}");
}

#[test]
fn running_past_the_end_of_the_table_fails_naming_the_time_and_range() {
    let model = SpringModel::default();
    let tab = force_table(&[0.0, 1.0, 2.0], |t| t);
    let sys = ModelSystem::new(&model, bound(&tab, &model, Interpolation::Linear)).unwrap();
    // rhs itself: a ModelError carrying the table's message.
    let e = sys.rhs(2.5, &[0.0, 0.0], &mut [0.0; 2]).unwrap_err();
    assert!(
        matches!(&e, ModelError::InputTable(m) if m.contains("time 2.5 is outside the table's range [0, 2]")),
        "{e:?}"
    );
    let mut traj = Trajectory::new();
    let e = simulate(
        &sys,
        SolverKind::Rk4,
        &[0.0, 0.0],
        0.0,
        &SolverOptions::new(0.01, 3.0),
        &mut traj,
    )
    .unwrap_err();
    let step = e.step_error().expect("a step failed");
    // The step from 1.99 ends on the table's last time (within its few-ulp
    // tolerance); the next one needs t = 2.005.
    assert!((step.t - 2.0).abs() < 1e-12, "failed from t = {}", step.t);
    assert!(
        matches!(&step.cause, StepFailure::Model(ModelError::InputTable(m)) if m.contains("outside the table's range [0, 2]")),
        "{e}"
    );
    // Samples up to the table's end were delivered.
    assert!((traj.times.last().unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn model_system_rejects_a_table_bound_to_other_inputs() {
    let model = SpringModel::default();
    let tab = force_table(&[0.0, 1.0], |t| t);
    let two = tab
        .bind(&strings(&["force", "extra"]), BindOptions::default())
        .unwrap();
    let e = ModelSystem::new(&model, Inputs::table(two)).err().unwrap();
    assert_eq!(
        e,
        ModelError::InputLength {
            model: "spring",
            expected: 1,
            got: 2
        }
    );
    let other = table(&[0.0, 1.0], &[("push", vec![0.0, 1.0])])
        .bind(&strings(&["push"]), BindOptions::default())
        .unwrap();
    let e = ModelSystem::new(&model, Inputs::table(other))
        .err()
        .unwrap();
    assert!(
        matches!(&e, ModelError::Other(m) if m.contains("push") && m.contains("force")),
        "{e:?}"
    );
}
