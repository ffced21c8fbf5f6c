//! A [`SampleSink`] that writes CSV: a header, then one row per sample.
//!
//! Every row is flushed to the underlying writer as soon as it is written, so if
//! the simulation fails (or the process dies) every sample computed so far is
//! already in the file.  Numbers use Rust's shortest round-trip formatting (`{:?}`): the
//! file reads back to exactly the simulated values.

use crate::error::{ModelError, SinkError};
use crate::integrate::SampleSink;
use crate::system::ModelSystem;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Computes extra per-sample columns (model outputs) into a slice.
pub type OutputFn<'a> = Box<dyn FnMut(f64, &[f64], &mut [f64]) -> Result<(), ModelError> + 'a>;

/// CSV writer: columns `t`, the state columns, then any output columns.
pub struct CsvSink<'a, W: Write> {
    writer: csv::Writer<W>,
    n_states: usize,
    outputs: Option<OutputFn<'a>>,
    out_buf: Vec<f64>,
    record: csv::ByteRecord,
    rows: usize,
}

impl<'a, W: Write> CsvSink<'a, W> {
    /// Header `t, state_columns...`; written (and flushed) immediately.
    pub fn new(writer: W, state_columns: &[String]) -> Result<Self, SinkError> {
        Self::build(writer, state_columns, &[], None)
    }

    /// Header `t, state_columns..., output_columns...`; `outputs(t, x, out)` fills
    /// `out` (length `output_columns.len()`) for every sample.
    pub fn with_outputs(
        writer: W,
        state_columns: &[String],
        output_columns: &[String],
        outputs: impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), ModelError> + 'a,
    ) -> Result<Self, SinkError> {
        Self::build(
            writer,
            state_columns,
            output_columns,
            Some(Box::new(outputs)),
        )
    }

    /// States and model outputs of a [`ModelSystem`] (with its bound inputs).
    pub fn for_model(writer: W, system: &'a ModelSystem<'a>) -> Result<Self, SinkError> {
        use crate::system::OdeSystem;
        Self::with_outputs(
            writer,
            &system.state_names(),
            &system.output_names(),
            move |t, x, out| system.outputs(t, x, out),
        )
    }

    fn build(
        writer: W,
        state_columns: &[String],
        output_columns: &[String],
        outputs: Option<OutputFn<'a>>,
    ) -> Result<Self, SinkError> {
        let mut writer = csv::WriterBuilder::new().from_writer(writer);
        let header = std::iter::once("t")
            .chain(state_columns.iter().map(String::as_str))
            .chain(output_columns.iter().map(String::as_str));
        writer.write_record(header)?;
        writer.flush()?;
        Ok(CsvSink {
            writer,
            n_states: state_columns.len(),
            outputs,
            out_buf: vec![0.0; output_columns.len()],
            record: csv::ByteRecord::new(),
            rows: 0,
        })
    }

    /// Data rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flush and return the underlying writer.
    pub fn into_inner(self) -> Result<W, SinkError> {
        self.writer
            .into_inner()
            .map_err(|e| SinkError::Io(std::io::Error::other(e.to_string())))
    }
}

impl<'a> CsvSink<'a, BufWriter<File>> {
    /// Create (truncate) the file at `path` and write the header.
    pub fn create(path: impl AsRef<Path>, state_columns: &[String]) -> Result<Self, SinkError> {
        Self::new(BufWriter::new(File::create(path)?), state_columns)
    }
}

impl<W: Write> SampleSink for CsvSink<'_, W> {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        if x.len() != self.n_states {
            return Err(SinkError::Other(format!(
                "sample has {} states, the CSV header has {} state columns",
                x.len(),
                self.n_states
            )));
        }
        if let Some(f) = self.outputs.as_mut() {
            f(t, x, &mut self.out_buf)?;
        }
        self.record.clear();
        let mut field = String::new();
        for v in std::iter::once(&t).chain(x).chain(&self.out_buf) {
            use std::fmt::Write as _;
            field.clear();
            // Debug is shortest round-trip and switches to exponents for tiny/huge values.
            write!(field, "{v:?}").expect("formatting into a String cannot fail");
            self.record.push_field(field.as_bytes());
        }
        self.writer.write_byte_record(&self.record)?;
        // Flush every row: a later failure must not lose what was computed.
        self.writer.flush()?;
        self.rows += 1;
        Ok(())
    }
}
