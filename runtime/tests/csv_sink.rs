//! The CSV sink: header, exact round trip of values, output columns, and rows
//! on disk before a failure.

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    simulate, CsvSink, Inputs, ModelSystem, OdeSystem, SampleSink, SolverKind, SolverOptions, Tee,
    Trajectory,
};
use std::io::Write;

fn parse(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|f| f.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn rows_read_back_to_exactly_the_simulated_values() {
    let p = HarmonicOscillator {
        omega: 1.7,
        q0: 0.3,
        u0: -1.1,
    };
    let mut csv = CsvSink::new(Vec::new(), &p.state_names()).unwrap();
    let mut traj = Trajectory::new();
    simulate(
        &p,
        SolverKind::Rk4,
        &p.initial_state(),
        0.0,
        &SolverOptions::new(0.01, 1.0),
        &mut Tee(&mut csv, &mut traj),
    )
    .unwrap();
    assert_eq!(csv.rows(), 101);
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    let (header, rows) = parse(&text);
    assert_eq!(header, vec!["t", "q", "q_dot"]);
    assert_eq!(rows.len(), traj.len());
    for ((row, t), x) in rows.iter().zip(&traj.times).zip(&traj.states) {
        assert_eq!(row[0], *t);
        assert_eq!(&row[1..], x.as_slice());
    }
}

#[test]
fn extreme_values_keep_their_exponent_and_round_trip() {
    let names = vec!["a".to_string(), "b".into(), "c".into()];
    let mut csv = CsvSink::new(Vec::new(), &names).unwrap();
    csv.sample(0.1, &[1e-300, -2.5e250, f64::INFINITY]).unwrap();
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    assert_eq!(text.lines().nth(1).unwrap(), "0.1,1e-300,-2.5e250,inf");
    let (_, rows) = parse(&text);
    assert_eq!(rows[0], vec![0.1, 1e-300, -2.5e250, f64::INFINITY]);
}

#[test]
fn model_outputs_are_appended_as_columns() {
    let model = SpringModel {
        mass: 2.0,
        stiffness: 8.0,
    };
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![0.0])).unwrap();
    let mut csv = CsvSink::for_model(Vec::new(), &sys).unwrap();
    simulate(
        &sys,
        SolverKind::SemiImplicitEuler,
        &[0.1, 0.0],
        0.0,
        &SolverOptions::new(0.01, 2.0),
        &mut csv,
    )
    .unwrap();
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    let (header, rows) = parse(&text);
    assert_eq!(header, vec!["t", "q", "q_dot", "spring_force", "energy"]);
    assert_eq!(rows.len(), 201);
    for r in &rows {
        assert_eq!(r[3], -8.0 * r[1]);
        let energy = 0.5 * 2.0 * r[2] * r[2] + 0.5 * 8.0 * r[1] * r[1];
        assert!((r[4] - energy).abs() < 1e-15);
        // Semi-implicit Euler keeps the energy near its initial value 0.04.
        assert!((r[4] / 0.04 - 1.0).abs() < 0.03, "energy {}", r[4]);
    }
}

#[test]
fn a_closure_can_compute_extra_columns() {
    let p = ExponentialDecay { k: 2.0, x0: 1.0 };
    let mut csv = CsvSink::with_outputs(
        Vec::new(),
        &p.state_names(),
        &["exact".into(), "error".into()],
        |t, x, out| {
            out[0] = p.exact(t)[0];
            out[1] = x[0] - out[0];
            Ok(())
        },
    )
    .unwrap();
    simulate(
        &p,
        SolverKind::Euler,
        &[1.0],
        0.0,
        &SolverOptions::new(0.1, 1.0),
        &mut csv,
    )
    .unwrap();
    let (header, rows) = parse(&String::from_utf8(csv.into_inner().unwrap()).unwrap());
    assert_eq!(header, vec!["t", "x", "exact", "error"]);
    let last = rows.last().unwrap();
    assert!((last[2] - (-2.0f64).exp()).abs() < 1e-15);
    assert!((last[3] - (0.8f64.powi(10) - (-2.0f64).exp())).abs() < 1e-15);
}

/// Counts flushes, to check that every row is pushed through.
struct FlushCounter {
    data: Vec<u8>,
    flushes: usize,
}

impl Write for FlushCounter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.data.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.flushes += 1;
        Ok(())
    }
}

#[test]
fn every_row_is_flushed_and_on_disk_before_a_failure() {
    let mut counter = CsvSink::new(
        FlushCounter {
            data: Vec::new(),
            flushes: 0,
        },
        &["x".into()],
    )
    .unwrap();
    for k in 0..5 {
        counter.sample(k as f64, &[1.0]).unwrap();
    }
    let w = counter.into_inner().unwrap();
    assert!(w.flushes >= 6, "header + 5 rows flushed, got {}", w.flushes);

    // A run that blows up: the file already holds every sample before the failure,
    // read while the sink is still open.
    let path =
        std::env::temp_dir().join(format!("biomotion-runtime-csv-{}.csv", std::process::id()));
    let p = BlowUp { x0: 1.0 };
    let mut csv = CsvSink::create(&path, &p.state_names()).unwrap();
    let err = simulate(
        &p,
        SolverKind::Euler,
        &[1.0],
        0.0,
        &SolverOptions::new(0.01, 2.0),
        &mut csv,
    )
    .unwrap_err();
    let step = err.step_error().unwrap().step;
    let text = std::fs::read_to_string(&path).unwrap();
    let (_, rows) = parse(&text);
    assert_eq!(rows.len(), step, "initial state + {} good steps", step - 1);
    assert!(text.ends_with('\n'), "the last row is complete");
    drop(csv);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn a_sample_of_the_wrong_width_is_an_error() {
    let mut csv = CsvSink::new(Vec::new(), &["x".into()]).unwrap();
    assert!(csv.sample(0.0, &[1.0, 2.0]).is_err());
}
