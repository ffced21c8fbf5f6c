//! Input tables: measured torques or excitations over time, driving a model's inputs.
//!
//! An [`InputTable`] is a strictly increasing time column plus named value
//! columns, read from
//!
//! - CSV ([`InputTable::from_csv_path`]): a header row, one column named `t` or
//!   `time` (any case, any position), the other columns named;
//! - OpenSim storage files `.sto` / `.mot` ([`InputTable::from_storage_path`]): a
//!   header block ending with the line `endheader` (`name`, `version=1`,
//!   `nRows=…`, `nColumns=…`, `inDegrees=yes|no`, `DataType=double`; also the older
//!   header that only lists `nRows`/`nColumns`, or SIMM's `datarows`/`datacolumns`),
//!   then a tab- or whitespace-separated line of column labels starting with
//!   `time`, then the rows.  `nRows`/`nColumns` are checked against the data.
//!
//! [`InputTable::interpolant`] evaluates every column at a time `t`
//! ([`Interpolation::Linear`] or the natural cubic spline
//! [`Interpolation::Cubic`]); [`InputTable::bind`] maps the columns onto a model's
//! inputs by name, giving a [`BoundTable`] for [`crate::system::Inputs::Table`].
//!
//! Angles are never converted behind the caller's back: [`InputTable::in_degrees`]
//! reports the file's `inDegrees` flag, and [`InputTable::degrees_to_radians`]
//! converts the columns the caller names.
//!
//! Every error names where it happened: the file and line for files, the row for
//! tables built in memory, the time and the table's range for evaluation.

use crate::error::ModelError;
use std::fmt;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use thiserror::Error;

/// Where in the input a problem was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Location {
    /// A data row of a table built in memory (0-based index into the times).
    Row(usize),
    /// A line of a file (1-based).
    Line { file: String, line: usize },
    /// A file as a whole.
    File(String),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Row(r) => write!(f, "row {r}"),
            Location::Line { file, line } => write!(f, "`{file}` line {line}"),
            Location::File(file) => write!(f, "`{file}`"),
        }
    }
}

/// Why a table could not be read, built, bound or evaluated.
#[derive(Debug, Error)]
pub enum InputTableError {
    #[error("cannot read `{file}`: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("`{file}`: unknown input table format (expected a `.csv`, `.sto` or `.mot` file)")]
    UnknownFormat { file: String },
    /// Syntax the reader does not accept (CSV quoting, a bad header value, ...).
    #[error("{at}: {message}")]
    Malformed { at: Location, message: String },
    /// A storage file whose header block never ends.  `at` is the line that looks
    /// like the column labels if there is one, else the last line.
    #[error("{at}: no `endheader` line in the file's {lines} lines (an OpenSim storage header block ends with a line `endheader`){}", labels_hint(.labels))]
    MissingEndheader {
        at: Location,
        lines: usize,
        labels: Option<String>,
    },
    #[error("{at}: no time column: expected {expected}, found `{found}`")]
    NoTimeColumn {
        at: Location,
        expected: &'static str,
        found: String,
    },
    #[error("{at}: column `{name}` appears twice")]
    DuplicateColumn { at: Location, name: String },
    #[error("{at}: {got} fields, the column labels name {expected}")]
    FieldCount {
        at: Location,
        expected: usize,
        got: usize,
    },
    #[error("{at}: column `{column}`: `{text}` is not a number")]
    BadNumber {
        at: Location,
        column: String,
        text: String,
    },
    #[error("{at}: column `{column}`: value {value} is not finite{}", if value.is_infinite() { " (its text overflows the largest double, 1.8e308)" } else { "" })]
    NonFinite {
        at: Location,
        column: String,
        value: f64,
    },
    #[error("{at}: time {time} is not greater than the previous time {previous} (times must increase strictly)")]
    NotIncreasing {
        at: Location,
        time: f64,
        previous: f64,
    },
    #[error("{source_name}: an input table needs at least 2 rows, found {rows}")]
    TooFewRows { source_name: String, rows: usize },
    /// A header count (`nRows`, `nColumns`) that the data contradicts; `at` is
    /// the header line.
    #[error("{at}: the header says {key}={declared} but the file has {found} {what}")]
    CountMismatch {
        at: Location,
        key: String,
        declared: usize,
        found: usize,
        what: &'static str,
    },
    #[error("column `{column}` has {got} values, the time column has {expected}")]
    ColumnLength {
        column: String,
        expected: usize,
        got: usize,
    },
    #[error("{source_name}: time {t} is outside the table's range [{first}, {last}]")]
    OutOfRange {
        source_name: String,
        t: f64,
        first: f64,
        last: f64,
    },
    #[error("{source_name}: {}; {}", unknown_list(.columns, .suggestions), inputs_list(.inputs))]
    UnknownColumns {
        source_name: String,
        columns: Vec<String>,
        /// For each unknown column, the closest input name if one is close.
        suggestions: Vec<Option<String>>,
        inputs: Vec<String>,
    },
    #[error("{source_name}: no column for the model input(s) {} (missing inputs are an error with `MissingInputs::Error`)", backticked(.missing))]
    MissingInputs {
        source_name: String,
        missing: Vec<String>,
    },
    #[error("{source_name}: no column `{name}` (columns: {})", backticked(.columns))]
    NoSuchColumn {
        source_name: String,
        name: String,
        columns: Vec<String>,
    },
    #[error("input slice has {got} entries, the table was bound to {expected} inputs")]
    SliceLength { expected: usize, got: usize },
}

fn backticked(names: &[String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn labels_hint(labels: &Option<String>) -> String {
    match labels {
        Some(l) => format!("; this line looks like the column labels `{l}`"),
        None => String::new(),
    }
}

fn unknown_list(columns: &[String], suggestions: &[Option<String>]) -> String {
    let items: Vec<String> = columns
        .iter()
        .zip(suggestions)
        .map(|(c, s)| match s {
            Some(s) => format!("`{c}` (did you mean `{s}`?)"),
            None => format!("`{c}`"),
        })
        .collect();
    if items.len() == 1 {
        format!("column {} is not an input of the model", items[0])
    } else {
        format!("columns {} are not inputs of the model", items.join(", "))
    }
}

fn inputs_list(inputs: &[String]) -> String {
    if inputs.is_empty() {
        "the model has no inputs".into()
    } else {
        format!("the model's inputs are: {}", backticked(inputs))
    }
}

/// A table error inside a right-hand side (an out-of-range time) becomes
/// [`ModelError::InputTable`] carrying the full message.
impl From<InputTableError> for ModelError {
    fn from(e: InputTableError) -> Self {
        ModelError::InputTable(e.to_string())
    }
}

/// How values between the table's times are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Interpolation {
    /// Piecewise linear: exact at the knots and on linear data, C0.
    #[default]
    Linear,
    /// Natural cubic spline: exact at the knots, C2 (continuous value, slope and
    /// curvature at interior knots), end conditions `S'' = 0` at the first and last
    /// time.  Exact on linear data; O(h^4) away from the ends (the natural end
    /// conditions cost accuracy near the ends unless the data's second derivative
    /// vanishes there).  With 2 rows it is the straight line.
    Cubic,
}

impl Interpolation {
    /// `"linear"` or `"cubic"` (any case).
    pub fn from_name(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "linear" => Some(Interpolation::Linear),
            "cubic" => Some(Interpolation::Cubic),
            _ => None,
        }
    }
}

impl fmt::Display for Interpolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Interpolation::Linear => "linear",
            Interpolation::Cubic => "cubic",
        })
    }
}

/// Inputs of the model that no table column names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MissingInputs {
    /// Set them to 0 (reported by [`BoundTable::missing_inputs`] so callers can warn).
    #[default]
    Zero,
    /// [`InputTableError::MissingInputs`].
    Error,
}

/// Options of [`InputTable::bind`]; the default is linear interpolation with
/// missing inputs set to 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BindOptions {
    pub interpolation: Interpolation,
    pub missing: MissingInputs,
}

impl BindOptions {
    pub fn new(interpolation: Interpolation) -> Self {
        BindOptions {
            interpolation,
            missing: MissingInputs::Zero,
        }
    }
    pub fn missing(mut self, missing: MissingInputs) -> Self {
        self.missing = missing;
        self
    }
}

/// Measured values over time: a strictly increasing, finite time column (at least
/// 2 rows) and named columns of finite values.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// File name, or `input table` for tables built in memory (used in messages).
    source: String,
    times: Vec<f64>,
    names: Vec<String>,
    /// Row-major: `values[row * n_columns + column]`.
    values: Vec<f64>,
    in_degrees: Option<bool>,
    converted: Vec<bool>,
}

/// Rows checked as they arrive: finite values, strictly increasing times.
struct Rows {
    names: Vec<String>,
    times: Vec<f64>,
    values: Vec<f64>,
}

impl Rows {
    fn new(names: Vec<String>) -> Self {
        Rows {
            names,
            times: Vec::new(),
            values: Vec::new(),
        }
    }

    fn push(
        &mut self,
        at: impl Fn() -> Location,
        time: f64,
        row: &[f64],
    ) -> Result<(), InputTableError> {
        if !time.is_finite() {
            return Err(InputTableError::NonFinite {
                at: at(),
                column: "time".into(),
                value: time,
            });
        }
        if let Some(&previous) = self.times.last() {
            if time <= previous {
                return Err(InputTableError::NotIncreasing {
                    at: at(),
                    time,
                    previous,
                });
            }
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(InputTableError::NonFinite {
                at: at(),
                column: self.names[j].clone(),
                value: row[j],
            });
        }
        self.times.push(time);
        self.values.extend_from_slice(row);
        Ok(())
    }

    fn finish(
        self,
        source: String,
        in_degrees: Option<bool>,
    ) -> Result<InputTable, InputTableError> {
        if self.times.len() < 2 {
            return Err(InputTableError::TooFewRows {
                source_name: source,
                rows: self.times.len(),
            });
        }
        let converted = vec![false; self.names.len()];
        Ok(InputTable {
            source,
            times: self.times,
            names: self.names,
            values: self.values,
            in_degrees,
            converted,
        })
    }
}

/// Column names must be non-empty and distinct.
fn check_names(names: &[String], at: impl Fn() -> Location) -> Result<(), InputTableError> {
    for (k, name) in names.iter().enumerate() {
        if name.is_empty() {
            return Err(InputTableError::Malformed {
                at: at(),
                message: format!("column {} has an empty name", k + 1),
            });
        }
        if names[..k].contains(name) {
            return Err(InputTableError::DuplicateColumn {
                at: at(),
                name: name.clone(),
            });
        }
    }
    Ok(())
}

fn parse_number(
    text: &str,
    at: impl Fn() -> Location,
    column: &str,
) -> Result<f64, InputTableError> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| InputTableError::BadNumber {
            at: at(),
            column: column.into(),
            text: text.into(),
        })
}

fn read_file(path: &Path) -> Result<String, InputTableError> {
    std::fs::read_to_string(path).map_err(|source| InputTableError::Io {
        file: path.display().to_string(),
        source,
    })
}

fn line_at(file: &str, line: usize) -> Location {
    Location::Line {
        file: file.into(),
        line,
    }
}

fn csv_error(file: &str, e: csv::Error) -> InputTableError {
    let line = e.position().map(|p| p.line() as usize);
    let message = e.to_string();
    match e.into_kind() {
        csv::ErrorKind::Io(source) => InputTableError::Io {
            file: file.into(),
            source,
        },
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => InputTableError::FieldCount {
            at: match pos {
                Some(p) => line_at(file, p.line() as usize),
                None => Location::File(file.into()),
            },
            expected: expected_len as usize,
            got: len as usize,
        },
        _ => InputTableError::Malformed {
            at: match line {
                Some(l) => line_at(file, l),
                None => Location::File(file.into()),
            },
            message,
        },
    }
}

/// A header count (`nRows=3`) and the line it was on.
#[derive(Clone, Copy)]
struct Declared {
    value: usize,
    line: usize,
}

impl InputTable {
    /// A table from a time column and named value columns, checked: at least 2
    /// rows, finite strictly increasing times, finite values, distinct non-empty
    /// names, every column as long as the time column.  Errors name the row
    /// (0-based).
    pub fn new(times: Vec<f64>, columns: Vec<(String, Vec<f64>)>) -> Result<Self, InputTableError> {
        let names: Vec<String> = columns.iter().map(|(n, _)| n.clone()).collect();
        check_names(&names, || Location::File("input table".into()))?;
        for (name, col) in &columns {
            if col.len() != times.len() {
                return Err(InputTableError::ColumnLength {
                    column: name.clone(),
                    expected: times.len(),
                    got: col.len(),
                });
            }
        }
        let mut rows = Rows::new(names);
        let mut row = vec![0.0; columns.len()];
        for (i, &t) in times.iter().enumerate() {
            for (slot, (_, col)) in row.iter_mut().zip(&columns) {
                *slot = col[i];
            }
            rows.push(|| Location::Row(i), t, &row)?;
        }
        rows.finish("input table".into(), None)
    }

    /// Read a `.csv`, `.sto` or `.mot` file, chosen by extension (any case).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, InputTableError> {
        let path = path.as_ref();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("csv") => Self::from_csv_path(path),
            Some("sto") | Some("mot") => Self::from_storage_path(path),
            _ => Err(InputTableError::UnknownFormat {
                file: path.display().to_string(),
            }),
        }
    }

    /// Read a CSV file (see [`InputTable::from_csv_reader`]).
    pub fn from_csv_path(path: impl AsRef<Path>) -> Result<Self, InputTableError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let f = std::fs::File::open(path).map_err(|source| InputTableError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_csv_reader(std::io::BufReader::new(f), &file)
    }

    /// CSV text; `file` names it in error messages.
    pub fn from_csv_str(text: &str, file: &str) -> Result<Self, InputTableError> {
        Self::from_csv_reader(text.as_bytes(), file)
    }

    /// CSV with a header row: exactly one column named `t` or `time` (any case,
    /// any position), the others named distinctly.  Fields are trimmed, lines
    /// starting with `#` are comments, every row has as many fields as the header.
    /// `file` names the source in error messages.
    pub fn from_csv_reader<R: std::io::Read>(
        reader: R,
        file: &str,
    ) -> Result<Self, InputTableError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .flexible(false)
            .from_reader(reader);
        let headers = rdr.headers().map_err(|e| csv_error(file, e))?.clone();
        let header_line = headers.position().map_or(1, |p| p.line() as usize);
        let at_header = || line_at(file, header_line);
        let time_cols: Vec<usize> = headers
            .iter()
            .enumerate()
            .filter(|(_, h)| h.eq_ignore_ascii_case("t") || h.eq_ignore_ascii_case("time"))
            .map(|(k, _)| k)
            .collect();
        let time_col = match time_cols.as_slice() {
            [k] => *k,
            [] => {
                return Err(InputTableError::NoTimeColumn {
                    at: at_header(),
                    expected: "a column named `t` or `time`",
                    found: headers.iter().collect::<Vec<_>>().join(","),
                })
            }
            [a, b, ..] => {
                return Err(InputTableError::Malformed {
                    at: at_header(),
                    message: format!(
                        "two time columns, `{}` and `{}`",
                        &headers[*a], &headers[*b]
                    ),
                })
            }
        };
        let names: Vec<String> = headers
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != time_col)
            .map(|(_, h)| h.to_string())
            .collect();
        check_names(&names, at_header)?;
        let mut rows = Rows::new(names);
        let mut row = vec![0.0; headers.len() - 1];
        for record in rdr.records() {
            let record = record.map_err(|e| csv_error(file, e))?;
            let line = record.position().map_or(0, |p| p.line() as usize);
            let at = || line_at(file, line);
            let mut time = 0.0;
            let mut j = 0;
            for (k, field) in record.iter().enumerate() {
                if k == time_col {
                    time = parse_number(field, at, &headers[k])?;
                } else {
                    row[j] = parse_number(field, at, &headers[k])?;
                    j += 1;
                }
            }
            rows.push(at, time, &row)?;
        }
        rows.finish(file.into(), None)
    }

    /// Read an OpenSim storage file (`.sto`, `.mot`; see
    /// [`InputTable::from_storage_str`]).
    pub fn from_storage_path(path: impl AsRef<Path>) -> Result<Self, InputTableError> {
        let path = path.as_ref();
        let text = read_file(path)?;
        Self::from_storage_str(&text, &path.display().to_string())
    }

    /// An OpenSim storage file's text (`.sto`, `.mot`); `file` names it in error
    /// messages.
    ///
    /// Header block up to the line `endheader`: the first line is the name; lines
    /// `key=value` or `key value` with keys `nRows` (also `nr`, `datarows`),
    /// `nColumns` (also `nc`, `datacolumns`, counting the time column), `inDegrees`
    /// (`yes`/`no`) and `DataType` (only `double`) are read; other lines (`version`,
    /// `OpenSimVersion`, descriptions) are ignored.  Then, after optional blank
    /// lines, the column labels separated by tabs or spaces, the first `time`
    /// (any case); then one row per line.  Given counts are checked against the data.
    pub fn from_storage_str(text: &str, file: &str) -> Result<Self, InputTableError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .peekable();
        let mut n_rows: Option<Declared> = None;
        let mut n_columns: Option<Declared> = None;
        let mut in_degrees: Option<bool> = None;
        let mut labels_like: Option<(usize, String)> = None;
        let mut last_line = 0;
        let mut ended = false;
        for (line, content) in lines.by_ref() {
            last_line = line;
            if content.eq_ignore_ascii_case("endheader") {
                ended = true;
                break;
            }
            if content.is_empty() {
                continue;
            }
            let at = || line_at(file, line);
            let split = content.find([' ', '\t', '=']).unwrap_or(content.len());
            let key = &content[..split];
            let value = content[split..].trim_start_matches([' ', '\t', '=']).trim();
            let count = || -> Result<Declared, InputTableError> {
                value
                    .parse::<usize>()
                    .map(|v| Declared { value: v, line })
                    .map_err(|_| InputTableError::Malformed {
                        at: at(),
                        message: format!("`{key}` must be a non-negative integer, got `{value}`"),
                    })
            };
            match key.to_ascii_lowercase().as_str() {
                "nrows" | "nr" | "datarows" => n_rows = Some(count()?),
                "ncolumns" | "nc" | "datacolumns" => n_columns = Some(count()?),
                "indegrees" => {
                    in_degrees = Some(match value.to_ascii_lowercase().as_str() {
                        "yes" => true,
                        "no" => false,
                        _ => {
                            return Err(InputTableError::Malformed {
                                at: at(),
                                message: format!(
                                    "`inDegrees` must be `yes` or `no`, got `{value}`"
                                ),
                            })
                        }
                    })
                }
                "datatype" => {
                    if !value.eq_ignore_ascii_case("double") {
                        return Err(InputTableError::Malformed {
                            at: at(),
                            message: format!(
                                "`DataType={value}` is not supported (only `double`: one number per column)"
                            ),
                        });
                    }
                }
                _ => {
                    let mut tokens = content.split_whitespace();
                    if labels_like.is_none()
                        && tokens
                            .next()
                            .is_some_and(|t| t.eq_ignore_ascii_case("time"))
                        && tokens.next().is_some()
                        && !content.contains('=')
                    {
                        labels_like = Some((line, content.to_string()));
                    }
                }
            }
        }
        if !ended {
            let (line, labels) = match labels_like {
                Some((l, s)) => (l, Some(s)),
                None => (last_line, None),
            };
            return Err(InputTableError::MissingEndheader {
                at: if line == 0 {
                    Location::File(file.into())
                } else {
                    line_at(file, line)
                },
                lines: last_line,
                labels,
            });
        }
        let endheader_line = last_line;

        // Column labels: the first non-blank line after `endheader`.
        let (labels_line, labels): (usize, Vec<String>) = loop {
            match lines.next() {
                None => {
                    return Err(InputTableError::Malformed {
                        at: line_at(file, endheader_line),
                        message: "no column labels after `endheader`".into(),
                    })
                }
                Some((_, "")) => continue,
                Some((l, content)) => {
                    break (l, content.split_whitespace().map(str::to_string).collect())
                }
            }
        };
        let at_labels = || line_at(file, labels_line);
        if !labels[0].eq_ignore_ascii_case("time") {
            return Err(InputTableError::NoTimeColumn {
                at: at_labels(),
                expected: "the first column label to be `time`",
                found: labels[0].clone(),
            });
        }
        let names = labels[1..].to_vec();
        check_names(&names, at_labels)?;
        if let Some(d) = n_columns {
            if d.value != labels.len() {
                return Err(InputTableError::CountMismatch {
                    at: line_at(file, d.line),
                    key: "nColumns".into(),
                    declared: d.value,
                    found: labels.len(),
                    what: "columns (counting time)",
                });
            }
        }

        let mut rows = Rows::new(names);
        let mut row = vec![0.0; labels.len() - 1];
        for (line, content) in lines {
            if content.is_empty() {
                continue;
            }
            let at = || line_at(file, line);
            let got = content.split_whitespace().count();
            if got != labels.len() {
                return Err(InputTableError::FieldCount {
                    at: at(),
                    expected: labels.len(),
                    got,
                });
            }
            let mut fields = content.split_whitespace();
            let time = parse_number(fields.next().unwrap_or(""), at, &labels[0])?;
            for (j, (slot, field)) in row.iter_mut().zip(fields).enumerate() {
                *slot = parse_number(field, at, &labels[j + 1])?;
            }
            rows.push(at, time, &row)?;
        }
        if let Some(d) = n_rows {
            if d.value != rows.times.len() {
                return Err(InputTableError::CountMismatch {
                    at: line_at(file, d.line),
                    key: "nRows".into(),
                    declared: d.value,
                    found: rows.times.len(),
                    what: "data rows",
                });
            }
        }
        rows.finish(file.into(), in_degrees)
    }

    /// The file name, or `input table` for a table built in memory.
    pub fn source(&self) -> &str {
        &self.source
    }
    /// The times (strictly increasing).
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    /// Column names in file order (without the time column).
    pub fn column_names(&self) -> &[String] {
        &self.names
    }
    /// Number of rows (at least 2).
    pub fn n_rows(&self) -> usize {
        self.times.len()
    }
    /// `(first time, last time)`.
    pub fn range(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }
    /// The values of a column, if the table has one of that name.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.names.iter().position(|n| n == name)?;
        let m = self.names.len();
        Some(
            (0..self.times.len())
                .map(|i| self.values[i * m + j])
                .collect(),
        )
    }
    /// The value at a row and column index.
    pub fn value(&self, row: usize, column: usize) -> f64 {
        self.values[row * self.names.len() + column]
    }

    /// The storage header's `inDegrees` flag: `Some(true)` for `inDegrees=yes`,
    /// `Some(false)` for `no`, `None` when the file does not say (and for CSV and
    /// tables built in memory).  Nothing is converted automatically: call
    /// [`InputTable::degrees_to_radians`] with the angle columns.
    pub fn in_degrees(&self) -> Option<bool> {
        self.in_degrees
    }

    /// Multiply the named columns by `pi / 180`, whatever [`InputTable::in_degrees`]
    /// says (the caller decides which columns are angles).  A column already
    /// converted by an earlier call is left alone, so converting twice converts
    /// once.  An unknown name is an error and converts nothing.
    pub fn degrees_to_radians(&mut self, columns: &[&str]) -> Result<(), InputTableError> {
        let mut idx = Vec::with_capacity(columns.len());
        for name in columns {
            match self.names.iter().position(|n| n == name) {
                Some(j) => idx.push(j),
                None => {
                    return Err(InputTableError::NoSuchColumn {
                        source_name: self.source.clone(),
                        name: name.to_string(),
                        columns: self.names.clone(),
                    })
                }
            }
        }
        let m = self.names.len();
        for j in idx {
            if std::mem::replace(&mut self.converted[j], true) {
                continue;
            }
            for i in 0..self.times.len() {
                self.values[i * m + j] = self.values[i * m + j].to_radians();
            }
        }
        Ok(())
    }

    /// An evaluator of every column at a time (spline coefficients computed here,
    /// once).
    pub fn interpolant(&self, interpolation: Interpolation) -> Interpolant {
        Interpolant::new(self, interpolation)
    }

    /// Map the columns onto a model's inputs by name.  Every column must name an
    /// input ([`InputTableError::UnknownColumns`] lists the inputs and suggests the
    /// closest name); inputs without a column are 0 or an error
    /// ([`BindOptions::missing`]), and [`BoundTable::missing_inputs`] lists them.
    pub fn bind(
        &self,
        input_names: &[String],
        options: BindOptions,
    ) -> Result<BoundTable, InputTableError> {
        let mut targets = Vec::with_capacity(self.names.len());
        let mut unknown = Vec::new();
        for name in &self.names {
            match input_names.iter().position(|n| n == name) {
                Some(k) => targets.push(k),
                None => unknown.push(name.clone()),
            }
        }
        if !unknown.is_empty() {
            let suggestions = unknown.iter().map(|c| closest(c, input_names)).collect();
            return Err(InputTableError::UnknownColumns {
                source_name: self.source.clone(),
                columns: unknown,
                suggestions,
                inputs: input_names.to_vec(),
            });
        }
        let zeroed: Vec<usize> = (0..input_names.len())
            .filter(|k| !targets.contains(k))
            .collect();
        let missing: Vec<String> = zeroed.iter().map(|&k| input_names[k].clone()).collect();
        if options.missing == MissingInputs::Error && !missing.is_empty() {
            return Err(InputTableError::MissingInputs {
                source_name: self.source.clone(),
                missing,
            });
        }
        Ok(BoundTable {
            interpolant: self.interpolant(options.interpolation),
            targets,
            zeroed,
            input_names: input_names.to_vec(),
            missing,
        })
    }
}

/// The input name closest to `name` (edit distance, ignoring case), if close
/// enough to be a likely typo.
fn closest(name: &str, candidates: &[String]) -> Option<String> {
    let lower = name.to_lowercase();
    candidates
        .iter()
        .map(|c| (edit_distance(&lower, &c.to_lowercase()), c))
        .filter(|(d, _)| *d <= (name.chars().count() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c.clone())
}

/// Levenshtein distance over chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// Evaluates every column of an [`InputTable`] at a time.
///
/// The interval is found from the last one used (integration asks for nearby
/// times in order), else by binary search; evaluation does not allocate.  Times
/// within a few ulps outside the range (`4 eps max(|t_first|, |t_last|)`) are
/// clamped to the ends, so a run ending on the last time works despite rounding
/// in `t + h`; farther outside is [`InputTableError::OutOfRange`].
#[derive(Debug)]
pub struct Interpolant {
    source: String,
    interpolation: Interpolation,
    times: Vec<f64>,
    n_columns: usize,
    /// Row-major values, as in the table.
    values: Vec<f64>,
    /// Row-major second derivatives of the spline at the knots (empty for linear).
    second: Vec<f64>,
    tolerance: f64,
    /// Last interval used (a hint, always checked).
    hint: AtomicUsize,
}

impl Clone for Interpolant {
    fn clone(&self) -> Self {
        Interpolant {
            source: self.source.clone(),
            interpolation: self.interpolation,
            times: self.times.clone(),
            n_columns: self.n_columns,
            values: self.values.clone(),
            second: self.second.clone(),
            tolerance: self.tolerance,
            hint: AtomicUsize::new(self.hint.load(Ordering::Relaxed)),
        }
    }
}

impl Interpolant {
    fn new(table: &InputTable, interpolation: Interpolation) -> Self {
        let times = table.times.clone();
        let m = table.names.len();
        let (first, last) = table.range();
        let second = match interpolation {
            Interpolation::Linear => Vec::new(),
            Interpolation::Cubic => natural_second_derivatives(&times, &table.values, m),
        };
        Interpolant {
            source: table.source.clone(),
            interpolation,
            times,
            n_columns: m,
            values: table.values.clone(),
            second,
            tolerance: 4.0 * f64::EPSILON * first.abs().max(last.abs()),
            hint: AtomicUsize::new(0),
        }
    }

    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    pub fn n_columns(&self) -> usize {
        self.n_columns
    }
    /// `(first time, last time)`.
    pub fn range(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The interval `i` (knots `i`, `i + 1`) holding `t`, and `t` clamped to the range.
    fn locate(&self, t: f64) -> Result<(usize, f64), InputTableError> {
        let n = self.times.len();
        let (first, last) = (self.times[0], self.times[n - 1]);
        // Written so that NaN fails too.
        if !(t >= first - self.tolerance && t <= last + self.tolerance) {
            return Err(InputTableError::OutOfRange {
                source_name: self.source.clone(),
                t,
                first,
                last,
            });
        }
        let t = t.clamp(first, last);
        let holds = |i: usize| self.times[i] <= t && (t < self.times[i + 1] || i == n - 2);
        let hint = self.hint.load(Ordering::Relaxed).min(n - 2);
        let i = if holds(hint) {
            hint
        } else if hint + 2 < n && holds(hint + 1) {
            hint + 1
        } else {
            // Knots <= t: at least one, since t >= first.
            (self.times.partition_point(|&x| x <= t) - 1).min(n - 2)
        };
        if i != hint {
            self.hint.store(i, Ordering::Relaxed);
        }
        Ok((i, t))
    }

    #[inline]
    fn at(&self, i: usize, t: f64, j: usize) -> f64 {
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let h = t1 - t0;
        // a = 1, b = 0 exactly at t0 and a = 0, b = 1 exactly at t1.
        let a = (t1 - t) / h;
        let b = (t - t0) / h;
        let m = self.n_columns;
        let (y0, y1) = (self.values[i * m + j], self.values[(i + 1) * m + j]);
        let linear = a * y0 + b * y1;
        if self.second.is_empty() {
            return linear;
        }
        let (s0, s1) = (self.second[i * m + j], self.second[(i + 1) * m + j]);
        linear + ((a * a * a - a) * s0 + (b * b * b - b) * s1) * (h * h / 6.0)
    }

    /// All columns at `t` into `out` (length [`Interpolant::n_columns`]).
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), InputTableError> {
        if out.len() != self.n_columns {
            return Err(InputTableError::SliceLength {
                expected: self.n_columns,
                got: out.len(),
            });
        }
        let (i, t) = self.locate(t)?;
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.at(i, t, j);
        }
        Ok(())
    }

    /// One column (by index in [`InputTable::column_names`]) at `t`.
    pub fn value(&self, column: usize, t: f64) -> Result<f64, InputTableError> {
        let (i, t) = self.locate(t)?;
        Ok(self.at(i, t, column))
    }
}

/// Second derivatives `M` at the knots of the natural cubic spline through each
/// column (`M = 0` at both ends): the tridiagonal system
/// `h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1})`
/// (`d_i` the slope of interval `i`), diagonally dominant, solved by the Thomas
/// algorithm; the elimination depends only on the times and is shared by the columns.
fn natural_second_derivatives(times: &[f64], values: &[f64], m: usize) -> Vec<f64> {
    let n = times.len();
    let mut second = vec![0.0; n * m];
    if n < 3 {
        return second;
    }
    let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    // Interior knots 1..=n-2: c'_i (upper factor) and the pivots w_i.
    let mut c = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 1..n - 1 {
        let diag = 2.0 * (h[i - 1] + h[i]);
        w[i] = if i == 1 {
            diag
        } else {
            diag - h[i - 1] * c[i - 1]
        };
        c[i] = h[i] / w[i];
    }
    let mut d = vec![0.0; n];
    for j in 0..m {
        let y = |i: usize| values[i * m + j];
        for i in 1..n - 1 {
            let rhs = 6.0 * ((y(i + 1) - y(i)) / h[i] - (y(i) - y(i - 1)) / h[i - 1]);
            d[i] = if i == 1 {
                rhs / w[i]
            } else {
                (rhs - h[i - 1] * d[i - 1]) / w[i]
            };
        }
        let mut next = 0.0; // M_{n-1} = 0
        for i in (1..n - 1).rev() {
            let mi = d[i] - c[i] * next;
            second[i * m + j] = mi;
            next = mi;
        }
    }
    second
}

/// An [`InputTable`] bound to a model's inputs: writes the inputs at `t`.
#[derive(Debug, Clone)]
pub struct BoundTable {
    interpolant: Interpolant,
    /// Input index of each table column.
    targets: Vec<usize>,
    /// Inputs without a column (written as 0).
    zeroed: Vec<usize>,
    input_names: Vec<String>,
    missing: Vec<String>,
}

impl BoundTable {
    /// The model's inputs at `t` into `inputs` (length [`BoundTable::n_inputs`]):
    /// table columns interpolated, missing inputs 0.  No allocation.
    pub fn write(&self, t: f64, inputs: &mut [f64]) -> Result<(), InputTableError> {
        if inputs.len() != self.input_names.len() {
            return Err(InputTableError::SliceLength {
                expected: self.input_names.len(),
                got: inputs.len(),
            });
        }
        let (i, t) = self.interpolant.locate(t)?;
        for &k in &self.zeroed {
            inputs[k] = 0.0;
        }
        for (j, &k) in self.targets.iter().enumerate() {
            inputs[k] = self.interpolant.at(i, t, j);
        }
        Ok(())
    }
    /// The input names this table was bound to (the model's, in order).
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }
    pub fn n_inputs(&self) -> usize {
        self.input_names.len()
    }
    /// Inputs no column names (set to 0), in the model's order: for a warning.
    pub fn missing_inputs(&self) -> &[String] {
        &self.missing
    }
    /// `(first time, last time)`: a run must stay inside.
    pub fn range(&self) -> (f64, f64) {
        self.interpolant.range()
    }
    pub fn interpolation(&self) -> Interpolation {
        self.interpolant.interpolation()
    }
    pub fn interpolant(&self) -> &Interpolant {
        &self.interpolant
    }
}
