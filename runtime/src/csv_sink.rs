//! A [`SampleSink`] that writes CSV: a header, then one row per sample.
//!
//! Rows are formatted into a buffer of whole rows that goes to the writer in one
//! `write_all` and a flush when it reaches 64 KiB or 10 ms after the last write,
//! and whenever the run ends ([`SampleSink::flush`], which [`crate::simulate`] calls
//! on success and failure alike) or the sink is dropped (a panic unwinding): so if
//! the simulation fails every sample computed so far is in the file, and a killed
//! process loses at most the last 10 ms.  (A write and a flush per row cost more than
//! the step of a small model.)  Numbers are the shortest text that reads back as the
//! same double (ryu; exponents for tiny and huge values): the file reads back to
//! exactly the simulated values.
//!
//! Whole rows or none: a sink over a writer that can be cut back ([`Truncate`]:
//! [`File`], `Vec<u8>`), made with [`CsvSink::create`], [`CsvSink::for_model_file`]
//! or the `*_whole_rows` constructors, remembers where the last complete row
//! ends and, when a write fails (a full disk), truncates the output there, so
//! the file never ends in a partial row.  Give these sinks an unbuffered
//! destination (a plain [`File`]): a `BufWriter` would keep the failed bytes in
//! its buffer and write them later.
//!
//! A model's CSV holds its states, its outputs, then each muscle's work so far
//! ([`crate::work`]).
//!
//! Output columns must be finite: a NaN or infinite output (a diverged run whose
//! state is still finite) is a [`SinkError::NonFiniteOutput`] naming the column,
//! the time and the state, and the row is not written.

use crate::error::{ModelError, NamedState, Rollback, SinkError};
use crate::integrate::SampleSink;
use crate::system::ModelSystem;
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::Path;

/// Computes extra per-sample columns (model outputs) into a slice.
pub type OutputFn<'a> = Box<dyn FnMut(f64, &[f64], &mut [f64]) -> Result<(), ModelError> + 'a>;

/// A destination that can be cut back to a given length, so that a failed row
/// write leaves only complete rows.
pub trait Truncate {
    /// Make the destination exactly `len` bytes long (the first `len` bytes
    /// written), with the next write going right after them.
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()>;
}

impl Truncate for File {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        self.set_len(len)?;
        self.seek(SeekFrom::Start(len))?;
        Ok(())
    }
}

impl Truncate for Vec<u8> {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        let len = usize::try_from(len).map_err(std::io::Error::other)?;
        self.truncate(len);
        Ok(())
    }
}

impl<T: Truncate + ?Sized> Truncate for &mut T {
    fn truncate_to(&mut self, len: u64) -> std::io::Result<()> {
        (**self).truncate_to(len)
    }
}

/// How a sink cuts its writer back after a failed write.
type TruncateFn<W> = fn(&mut W, u64) -> std::io::Result<()>;

/// CSV writer: columns `t`, the state columns, then any output columns.
pub struct CsvSink<'a, W: Write> {
    /// `None` only once [`CsvSink::into_inner`] has taken it.
    writer: Option<W>,
    state_columns: Vec<String>,
    output_columns: Vec<String>,
    outputs: Option<OutputFn<'a>>,
    out_buf: Vec<f64>,
    /// The row being written.
    line: Vec<u8>,
    /// Rows handed to the sink.
    rows: usize,
    /// Whole rows not yet written, and how many.
    pending: Vec<u8>,
    pending_rows: usize,
    last_write: std::time::Instant,
    /// Bytes of the header and the complete rows written so far.
    complete_bytes: u64,
    truncate: Option<TruncateFn<W>>,
}

impl<'a, W: Write> CsvSink<'a, W> {
    /// Header `t, state_columns...`; written (and flushed) immediately.
    pub fn new(writer: W, state_columns: &[String]) -> Result<Self, SinkError> {
        Self::build(writer, state_columns, &[], None, None)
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
            None,
        )
    }

    /// States and model outputs of a [`ModelSystem`] (with its bound inputs).
    pub fn for_model(writer: W, system: &'a ModelSystem<'a>) -> Result<Self, SinkError> {
        Self::build_for_model(writer, system, None)
    }

    fn build_for_model(
        writer: W,
        system: &'a ModelSystem<'a>,
        truncate: Option<TruncateFn<W>>,
    ) -> Result<Self, SinkError> {
        use crate::system::OdeSystem;
        // the model's outputs, then each muscle's work so far
        let outputs = system.output_names();
        let mut work = crate::work::Work::new(&system.muscle_names(), &outputs);
        let n = outputs.len();
        let columns: Vec<String> = outputs.iter().chain(work.names()).cloned().collect();
        Self::build(
            writer,
            &system.state_names(),
            &columns,
            Some(Box::new(move |t, x, out| {
                system.outputs(t, x, &mut out[..n])?;
                let (model, work_out) = out.split_at_mut(n);
                work.next(t, model, work_out);
                Ok(())
            })),
            truncate,
        )
    }

    fn build(
        writer: W,
        state_columns: &[String],
        output_columns: &[String],
        outputs: Option<OutputFn<'a>>,
        truncate: Option<TruncateFn<W>>,
    ) -> Result<Self, SinkError> {
        // The csv crate formats the header, quoting names where needed.
        let mut header = csv::WriterBuilder::new().from_writer(Vec::new());
        header.write_record(
            std::iter::once("t")
                .chain(state_columns.iter().map(String::as_str))
                .chain(output_columns.iter().map(String::as_str)),
        )?;
        let line = header
            .into_inner()
            .map_err(|e| SinkError::Other(format!("formatting the CSV header: {e}")))?;
        let mut sink = CsvSink {
            writer: Some(writer),
            state_columns: state_columns.to_vec(),
            output_columns: output_columns.to_vec(),
            outputs,
            out_buf: vec![0.0; output_columns.len()],
            line,
            rows: 0,
            pending: Vec::with_capacity(BLOCK_BYTES),
            pending_rows: 0,
            last_write: std::time::Instant::now(),
            complete_bytes: 0,
            truncate,
        };
        sink.write_header()?;
        Ok(sink)
    }

    /// Data rows written so far (some may still be in the block buffer).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Bytes of the header and the complete rows written so far (what the output
    /// is cut back to when a write fails).
    pub fn complete_bytes(&self) -> u64 {
        self.complete_bytes
    }

    /// Write what is held back, flush, and return the underlying writer.
    pub fn into_inner(mut self) -> Result<W, SinkError> {
        self.write_pending()?;
        let mut w = self.writer.take().expect("the writer is taken only here");
        w.flush()?;
        Ok(w)
    }

    /// Write the header (`self.line`) with one `write_all` and flush it; on failure
    /// cut the output back to empty.
    fn write_header(&mut self) -> Result<(), SinkError> {
        let line = std::mem::take(&mut self.line);
        let result = self.write_block(&line, 0, 0);
        self.line = line;
        result
    }

    /// Write the whole rows held back, if any.
    fn write_pending(&mut self) -> Result<(), SinkError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let block = std::mem::take(&mut self.pending);
        let (first, rows) = (self.rows - self.pending_rows + 1, self.pending_rows);
        self.pending_rows = 0;
        let result = self.write_block(&block, first, rows);
        if result.is_err() {
            // the failed block's rows are not in the output
            self.rows -= rows;
        }
        self.pending = block;
        self.pending.clear();
        self.last_write = std::time::Instant::now();
        result
    }

    /// `block` (`rows` whole rows from row `first`; the header is row 0) with one
    /// `write_all` and a flush; on failure cut the output back to the last complete
    /// row before it.
    fn write_block(&mut self, block: &[u8], first: usize, rows: usize) -> Result<(), SinkError> {
        let w = self.writer.as_mut().expect("a sink in use has its writer");
        let source = match w.write_all(block).and_then(|()| w.flush()) {
            Ok(()) => {
                self.complete_bytes += block.len() as u64;
                return Ok(());
            }
            Err(e) => e,
        };
        let bytes = self.complete_bytes;
        let rollback = match self.truncate {
            None => Rollback::Unsupported,
            Some(cut) => match cut(w, bytes) {
                Ok(()) => Rollback::Done {
                    rows: self.rows - rows - self.pending_rows,
                    bytes,
                },
                Err(error) => Rollback::Failed { bytes, error },
            },
        };
        Err(SinkError::Write {
            row: first,
            source,
            rollback,
        })
    }

    fn non_finite_output(&self, i: usize, t: f64, x: &[f64]) -> SinkError {
        SinkError::NonFiniteOutput {
            column: self.output_columns[i].clone(),
            value: self.out_buf[i],
            t,
            state: NamedState::new(&self.state_columns, x),
        }
    }
}

impl<'a, W: Write + Truncate> CsvSink<'a, W> {
    /// Like [`CsvSink::new`], and a failed write leaves only whole rows: the
    /// writer is cut back to the end of the last complete row (or to empty if the
    /// header fails).
    pub fn new_whole_rows(writer: W, state_columns: &[String]) -> Result<Self, SinkError> {
        Self::build(
            writer,
            state_columns,
            &[],
            None,
            Some(<W as Truncate>::truncate_to),
        )
    }

    /// Like [`CsvSink::with_outputs`], keeping whole rows on a failed write.
    pub fn with_outputs_whole_rows(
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
            Some(<W as Truncate>::truncate_to),
        )
    }

    /// Like [`CsvSink::for_model`], keeping whole rows on a failed write (e.g.
    /// over a [`File`] the caller created).
    pub fn for_model_whole_rows(writer: W, system: &'a ModelSystem<'a>) -> Result<Self, SinkError> {
        Self::build_for_model(writer, system, Some(<W as Truncate>::truncate_to))
    }
}

impl<'a> CsvSink<'a, File> {
    /// Create (truncate) the file at `path` and write the header.  Unbuffered,
    /// whole rows only (see the module documentation).
    pub fn create(path: impl AsRef<Path>, state_columns: &[String]) -> Result<Self, SinkError> {
        Self::new_whole_rows(File::create(path)?, state_columns)
    }

    /// Create (truncate) the file at `path` for the states and outputs of
    /// `system`.  Unbuffered, whole rows only.
    pub fn for_model_file(
        path: impl AsRef<Path>,
        system: &'a ModelSystem<'a>,
    ) -> Result<Self, SinkError> {
        Self::for_model_whole_rows(File::create(path)?, system)
    }
}

impl<W: Write> SampleSink for CsvSink<'_, W> {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        if x.len() != self.state_columns.len() {
            return Err(SinkError::Other(format!(
                "sample has {} states, the CSV header has {} state columns",
                x.len(),
                self.state_columns.len()
            )));
        }
        if let Some(f) = self.outputs.as_mut() {
            f(t, x, &mut self.out_buf).map_err(|e| match e {
                // ModelSystem::outputs checks its outputs itself.
                ModelError::NonFiniteOutput {
                    output,
                    value,
                    t,
                    state,
                } => SinkError::NonFiniteOutput {
                    column: output,
                    value,
                    t,
                    state,
                },
                e => SinkError::Output(e),
            })?;
            if let Some(i) = self.out_buf.iter().position(|v| !v.is_finite()) {
                return Err(self.non_finite_output(i, t, x));
            }
        }
        self.line.clear();
        let mut digits = ryu::Buffer::new();
        for (i, v) in std::iter::once(&t)
            .chain(x)
            .chain(&self.out_buf)
            .enumerate()
        {
            if i > 0 {
                self.line.push(b',');
            }
            // shortest round-trip, with exponents for tiny and huge values; never needs
            // CSV quoting
            self.line.extend_from_slice(digits.format(*v).as_bytes());
        }
        self.line.push(b'\n');
        // Whole rows go out in blocks (module doc); a failed write is cut back to
        // the rows before it.
        self.pending.extend_from_slice(&self.line);
        self.pending_rows += 1;
        self.rows += 1;
        if self.pending.len() >= BLOCK_BYTES || self.last_write.elapsed() >= BLOCK_INTERVAL {
            self.write_pending()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), SinkError> {
        self.write_pending()
    }
}

/// Rows are written when this many bytes of them are held back ...
const BLOCK_BYTES: usize = 64 * 1024;
/// ... or this long after the last write.
const BLOCK_INTERVAL: std::time::Duration = std::time::Duration::from_millis(10);

impl<W: Write> Drop for CsvSink<'_, W> {
    /// A sink dropped without [`SampleSink::flush`] (a panic unwinding) still writes
    /// its whole rows.
    fn drop(&mut self) {
        if self.writer.is_some() {
            let _ = self.write_pending();
        }
    }
}
