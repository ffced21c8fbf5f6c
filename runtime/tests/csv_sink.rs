//! The CSV sink: header, exact round trip of values, output columns, and rows
//! on disk before a failure.

use biomotion_runtime::test_problems::*;
use biomotion_runtime::{
    simulate, CsvSink, Inputs, ModelSystem, OdeSystem, Rollback, SampleSink, SimulationError,
    SinkError, SolverKind, SolverOptions, Tee, Trajectory, Truncate,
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
fn every_row_is_on_disk_when_a_run_fails() {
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
    // rows go out in blocks: the header, then the five rows at the end at the latest
    assert!(w.flushes >= 2, "header and rows flushed, got {}", w.flushes);
    assert_eq!(String::from_utf8(w.data).unwrap().lines().count(), 6);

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

// ---- non-finite outputs ----

#[test]
fn a_diverged_run_stops_at_the_first_non_finite_output_after_the_rows_before_it() {
    // Forward Euler with w h = 20 multiplies the amplitude by about 20 per step:
    // q_dot passes 1e154 (kinetic energy overflows) while the state is finite.
    let model = SpringModel {
        mass: 2.0,
        stiffness: 8.0,
    };
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![0.0])).unwrap();
    let mut csv = CsvSink::for_model(Vec::new(), &sys).unwrap();
    let mut traj = Trajectory::new();
    let err = simulate(
        &sys,
        SolverKind::Euler,
        &[0.1, 0.0],
        0.0,
        &SolverOptions::new(10.0, 1e5),
        // The trajectory first, so that it also holds the refused sample.
        &mut Tee(&mut traj, &mut csv),
    )
    .expect_err("the energy overflows");
    let SimulationError::Sink {
        t,
        source:
            SinkError::NonFiniteOutput {
                column,
                value,
                t: t_out,
                state,
            },
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(
        (column.as_str(), *value, *t_out),
        ("energy", f64::INFINITY, *t)
    );
    assert_eq!(state.names, vec!["q", "q_dot"]);
    assert!(state.values.iter().all(|v| v.is_finite()), "{err}");
    // Its energy really overflows, and the rows before it are the samples before it.
    let [q, u] = [state.values[0], state.values[1]];
    assert!((0.5 * 2.0 * u * u + 0.5 * 8.0 * q * q).is_infinite());
    let rows = csv.rows();
    assert_eq!(rows + 1, traj.len(), "every sample before the refused one");
    assert_eq!(traj.last().unwrap(), (*t, state.values.as_slice()));
    let msg = err.to_string();
    for needle in [
        "`energy`".to_string(),
        format!("t = {t}"),
        format!("q = {q:?}"),
        format!("q_dot = {u:?}"),
    ] {
        assert!(msg.contains(&needle), "`{msg}` lacks `{needle}`");
    }
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    let (_, parsed) = parse(&text);
    assert_eq!(parsed.len(), rows);
    for (row, x) in parsed.iter().zip(&traj.states) {
        assert_eq!(&row[1..3], x.as_slice());
        assert_eq!(row[4], 0.5 * 2.0 * x[1] * x[1] + 0.5 * 8.0 * x[0] * x[0]);
    }
}

#[test]
fn a_non_finite_closure_output_is_refused_with_its_column() {
    let names = vec!["x".to_string(), "y".to_string()];
    let mut csv = CsvSink::with_outputs(
        Vec::new(),
        &names,
        &["ratio".into(), "log_x".into()],
        |_t, x, out| {
            out[0] = x[0] / x[1];
            out[1] = x[0].ln();
            Ok(())
        },
    )
    .unwrap();
    csv.sample(0.0, &[1.0, 2.0]).unwrap();
    let err = csv.sample(0.5, &[-1.0, 4.0]).unwrap_err();
    let SinkError::NonFiniteOutput {
        column,
        value,
        t,
        state,
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!((column.as_str(), value.is_nan(), *t), ("log_x", true, 0.5));
    assert_eq!(state.values, vec![-1.0, 4.0]);
    assert!(err.to_string().contains("x = -1.0, y = 4.0"), "{err}");
    let err = csv.sample(1.0, &[1.0, 0.0]).unwrap_err();
    assert!(
        matches!(&err, SinkError::NonFiniteOutput { column, .. } if column == "ratio"),
        "{err}"
    );
    assert_eq!(csv.rows(), 1);
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    assert_eq!(text, "t,x,y,ratio,log_x\n0.0,1.0,2.0,0.5,0.0\n");
}

// ---- whole rows or none ----

/// Accepts `budget` bytes in total, then fails like a full disk.
struct FullDisk {
    data: Vec<u8>,
    budget: usize,
}

impl Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.budget);
        if n == 0 && !buf.is_empty() {
            return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
        }
        self.data.extend_from_slice(&buf[..n]);
        self.budget -= n;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Truncate for FullDisk {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.data.truncate(len as usize);
        Ok(())
    }
}

/// The samples every whole-rows test writes, and their CSV text.
fn samples() -> Vec<(f64, [f64; 2])> {
    (0..6)
        .map(|k| {
            let t = 0.1 * k as f64;
            (t, [t.sin() * 1e-7, -t.exp()])
        })
        .collect()
}

fn reference_text(names: &[String]) -> String {
    let mut csv = CsvSink::new(Vec::new(), names).unwrap();
    for (t, x) in samples() {
        csv.sample(t, &x).unwrap();
    }
    String::from_utf8(csv.into_inner().unwrap()).unwrap()
}

#[test]
fn a_full_disk_leaves_the_header_and_whole_rows_only() {
    let names = vec!["q".to_string(), "u".to_string()];
    let full = reference_text(&names);
    let line_ends: Vec<usize> = full.match_indices('\n').map(|(i, _)| i + 1).collect();
    // Every budget from nothing to one byte short of the whole file.
    for budget in 0..full.len() {
        let disk = FullDisk {
            data: Vec::new(),
            budget,
        };
        // Whole lines that fit in the budget: the header is line 0.
        let fit = line_ends.iter().filter(|&&e| e <= budget).count();
        let mut csv = match CsvSink::new_whole_rows(disk, &names) {
            Ok(csv) => csv,
            Err(err) => {
                assert_eq!(fit, 0, "budget {budget}: {err}");
                let SinkError::Write { row, rollback, .. } = &err else {
                    panic!("{err}")
                };
                assert_eq!(*row, 0);
                assert!(
                    matches!(rollback, Rollback::Done { rows: 0, bytes: 0 }),
                    "{err}"
                );
                continue;
            }
        };
        let mut failure = None;
        for (k, (t, x)) in samples().into_iter().enumerate() {
            // a flush after each row: the failure is that row's
            if let Err(err) = csv.sample(t, &x).and_then(|()| csv.flush()) {
                failure = Some((k, err));
                break;
            }
        }
        let (k, err) = failure.expect("the budget is short of the whole file");
        assert_eq!(k + 1, fit, "budget {budget}: row {} failed", k + 1);
        let SinkError::Write {
            row,
            source,
            rollback: Rollback::Done { rows, bytes },
        } = &err
        else {
            panic!("budget {budget}: {err}")
        };
        assert_eq!((*row, *rows), (k + 1, k), "budget {budget}");
        assert_eq!(source.raw_os_error(), Some(28));
        let kept = &full[..line_ends[k]];
        assert_eq!(*bytes, kept.len() as u64);
        assert_eq!(csv.complete_bytes(), kept.len() as u64);
        assert_eq!(csv.rows(), k);
        let msg = err.to_string();
        assert!(msg.contains(&format!("CSV row {}", k + 1)), "{msg}");
        assert!(msg.contains(&format!("{k} complete rows")), "{msg}");
        let disk = csv.into_inner().unwrap();
        assert_eq!(
            String::from_utf8(disk.data).unwrap(),
            kept,
            "budget {budget}"
        );
    }
}

/// A real file that fails like a full disk once `budget` bytes went through; the
/// budget is shared so a test can free space again.
struct LimitedFile {
    file: std::fs::File,
    budget: std::rc::Rc<std::cell::Cell<usize>>,
}

impl Write for LimitedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.budget.get());
        if n == 0 && !buf.is_empty() {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        let n = self.file.write(&buf[..n])?;
        self.budget.set(self.budget.get() - n);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

impl Truncate for LimitedFile {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.file.truncate_to(len)
    }
}

#[test]
fn a_file_is_cut_back_to_whole_rows_and_later_rows_follow_them() {
    let names = vec!["q".to_string(), "u".to_string()];
    let full = reference_text(&names);
    let line_ends: Vec<usize> = full.match_indices('\n').map(|(i, _)| i + 1).collect();
    let path = std::env::temp_dir().join(format!(
        "biomotion-runtime-whole-rows-{}.csv",
        std::process::id()
    ));
    // Room for the header, two rows and half of the third.
    let budget = std::rc::Rc::new(std::cell::Cell::new((line_ends[2] + line_ends[3]) / 2));
    let file = LimitedFile {
        file: std::fs::File::create(&path).unwrap(),
        budget: budget.clone(),
    };
    let mut csv = CsvSink::new_whole_rows(file, &names).unwrap();
    let all = samples();
    // a flush after each row: the failure is that row's
    csv.sample(all[0].0, &all[0].1)
        .and_then(|()| csv.flush())
        .unwrap();
    csv.sample(all[1].0, &all[1].1)
        .and_then(|()| csv.flush())
        .unwrap();
    let err = csv
        .sample(all[2].0, &all[2].1)
        .and_then(|()| csv.flush())
        .unwrap_err();
    assert!(
        matches!(
            err,
            SinkError::Write {
                row: 3,
                rollback: Rollback::Done { rows: 2, .. },
                ..
            }
        ),
        "{err}"
    );
    // On disk, with the sink still open: the header and two whole rows.
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        full[..line_ends[2]]
    );
    // Space again: the next rows go right after the last whole row.
    budget.set(usize::MAX);
    for (t, x) in &all[2..] {
        csv.sample(*t, x).unwrap();
    }
    csv.flush().unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), full);
    drop(csv);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn file_sinks_write_the_same_bytes_as_in_memory_ones() {
    let model = SpringModel::default();
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![1.0])).unwrap();
    let opts = SolverOptions::new(0.01, 1.0);
    let mut memory = CsvSink::for_model(Vec::new(), &sys).unwrap();
    simulate(&sys, SolverKind::Rk4, &[0.0, 0.0], 0.0, &opts, &mut memory).unwrap();
    let memory = memory.into_inner().unwrap();
    let path = std::env::temp_dir().join(format!(
        "biomotion-runtime-model-file-{}.csv",
        std::process::id()
    ));
    let mut file = CsvSink::for_model_file(&path, &sys).unwrap();
    simulate(&sys, SolverKind::Rk4, &[0.0, 0.0], 0.0, &opts, &mut file).unwrap();
    assert_eq!(file.complete_bytes(), memory.len() as u64);
    drop(file);
    assert_eq!(std::fs::read(&path).unwrap(), memory);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn model_system_outputs_refuse_non_finite_values() {
    let model = SpringModel::default();
    let sys = ModelSystem::new(&model, Inputs::Constant(vec![0.0])).unwrap();
    let mut out = [0.0; 2];
    sys.outputs(0.5, &[1e140, 1e150], &mut out).unwrap();
    assert!(out.iter().all(|v| v.is_finite()));
    // q_dot^2 = 1e320 overflows: the energy is infinite, the spring force is not.
    let err = sys.outputs(0.75, &[1e140, 1e160], &mut out).unwrap_err();
    let biomotion_runtime::ModelError::NonFiniteOutput {
        output,
        value,
        t,
        state,
    } = &err
    else {
        panic!("{err}")
    };
    assert_eq!(
        (output.as_str(), *value, *t),
        ("energy", f64::INFINITY, 0.75)
    );
    assert_eq!(state.values, vec![1e140, 1e160]);
    assert!(
        err.to_string().contains("q = 1e140, q_dot = 1e160"),
        "{err}"
    );
}
