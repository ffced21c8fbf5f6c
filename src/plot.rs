//! Plots of a simulated trajectory: the generalized coordinates against time,
//! angles in degrees and lengths in metres (one panel each when a model has both),
//! and for a model with muscles their forces and lengths, with labelled axes, a
//! legend and the model title.  [`plot_figure`] draws any set of labelled series
//! (the experiments' figures).
//!
//! Drawing uses plotters without system font libraries: the embedded DejaVu Sans
//! (`assets/fonts/`) is registered as `sans-serif` before the first plot.  The file
//! extension picks the format: `.png` or `.svg`.

use crate::runtime::{integrate::SampleSink, Model, SinkError, Trajectory};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// The embedded font (DejaVu Sans, licence in `assets/fonts/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Image size in pixels.
pub const WIDTH: u32 = 1200;
pub const HEIGHT: u32 = 720;
const LEGEND_WIDTH: u32 = 190;

/// Colours for the first twenty lines (then plotters' accessible palette).
const COLORS: [RGBColor; 20] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(0, 0, 128),
    RGBColor(128, 0, 0),
    RGBColor(0, 128, 128),
    RGBColor(128, 128, 0),
    RGBColor(255, 0, 255),
    RGBColor(0, 100, 0),
    RGBColor(218, 165, 32),
    RGBColor(250, 128, 114),
    RGBColor(70, 130, 180),
];

/// Why a plot could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("the embedded font could not be loaded")]
    Font,
    #[error("nothing to plot: the trajectory is empty")]
    Empty,
    #[error("sample {index} has {got} states, the model has {expected}")]
    StateLength {
        index: usize,
        expected: usize,
        got: usize,
    },
    #[error("cannot tell the image format of `{0}`: use a .png or .svg file name")]
    Format(String),
    #[error("drawing the plot failed: {0}")]
    Draw(String),
}

/// Register the embedded font once per process.
pub fn register_embedded_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// One line of the plot.
struct Line {
    label: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

/// One panel: lines sharing a y axis.
struct Panel {
    y_label: String,
    lines: Vec<Line>,
}

/// A figure of labelled series: panels stacked vertically sharing the x axis.
#[derive(Debug, Clone, Default)]
pub struct Figure {
    pub title: String,
    pub x_label: String,
    /// heading of the legend column
    pub legend_title: String,
    pub panels: Vec<FigurePanel>,
}

/// One panel of a [`Figure`]: its y-axis label (with unit) and its series.
#[derive(Debug, Clone, Default)]
pub struct FigurePanel {
    pub y_label: String,
    /// (label, points)
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

/// Draw `figure` to `path` (`.png` or `.svg`).
pub fn plot_figure(figure: &Figure, path: &Path) -> Result<(), PlotError> {
    let mut k = 0;
    let panels: Vec<Panel> = figure
        .panels
        .iter()
        .map(|p| Panel {
            y_label: p.y_label.clone(),
            lines: p
                .series
                .iter()
                .map(|(label, points)| {
                    k += 1;
                    Line {
                        label: label.clone(),
                        color: color(k - 1),
                        points: points
                            .iter()
                            .copied()
                            .filter(|(x, y)| x.is_finite() && y.is_finite())
                            .collect(),
                    }
                })
                .collect(),
        })
        .collect();
    let xs: Vec<f64> = panels
        .iter()
        .flat_map(|p| p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0)))
        .collect();
    if xs.is_empty() {
        return Err(PlotError::Empty);
    }
    render(
        path,
        &figure.title,
        &figure.x_label,
        &figure.legend_title,
        &xs,
        &panels,
    )
}

fn render(
    path: &Path,
    title: &str,
    x_label: &str,
    legend_title: &str,
    xs: &[f64],
    panels: &[Panel],
) -> Result<(), PlotError> {
    register_embedded_font()?;
    let svg = image_format(path)? == ImageFormat::Svg;
    let draw_error = |e: &dyn std::fmt::Display| PlotError::Draw(e.to_string());
    let labels = Labels {
        title,
        x_label,
        legend_title,
    };
    if svg {
        let root = SVGBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, &labels, xs, panels)
            .and_then(|()| root.present())
            .map_err(|e| draw_error(&e))
    } else {
        let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, &labels, xs, panels)
            .and_then(|()| root.present())
            .map_err(|e| draw_error(&e))
    }
}

struct Labels<'a> {
    title: &'a str,
    x_label: &'a str,
    legend_title: &'a str,
}

fn color(i: usize) -> RGBColor {
    match COLORS.get(i) {
        Some(c) => *c,
        None => {
            let (r, g, b) = Palette99::COLORS[(i - COLORS.len()) % Palette99::COLORS.len()];
            RGBColor(r, g, b)
        }
    }
}

/// Group the coordinates into an angle panel (degrees) and a length panel (metres);
/// muscles add a force panel and a length panel (contractile element and
/// muscle-tendon lengths), from the model's outputs.
fn panels(model: &dyn Model, times: &[f64], states: &[Vec<f64>]) -> Vec<Panel> {
    let names = model.state_names();
    let is_angle = model.coordinate_is_angle();
    let mut angles = Panel {
        y_label: "angle [deg]".into(),
        lines: Vec::new(),
    };
    let mut lengths = Panel {
        y_label: "position [m]".into(),
        lines: Vec::new(),
    };
    for (i, &angle) in is_angle.iter().enumerate() {
        let scale = if angle {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        };
        let points = times
            .iter()
            .zip(states)
            .map(|(&t, x)| (t, x[i] * scale))
            .filter(|(t, y)| t.is_finite() && y.is_finite())
            .collect();
        let line = Line {
            label: format!("{} [{}]", names[i], if angle { "deg" } else { "m" }),
            color: color(i),
            points,
        };
        if angle {
            angles.lines.push(line);
        } else {
            lengths.lines.push(line);
        }
    }
    let (forces, muscle_lengths) = muscle_panels(model, times, states, is_angle.len());
    [angles, lengths, forces, muscle_lengths]
        .into_iter()
        .filter(|p| !p.lines.is_empty())
        .collect()
}

/// Muscle forces `F` and lengths `L_CE`, `L_m` (outputs named `[PREFIX]F` next to
/// `[PREFIX]L_m`), evaluated with zero inputs.
fn muscle_panels(
    model: &dyn Model,
    times: &[f64],
    states: &[Vec<f64>],
    first_color: usize,
) -> (Panel, Panel) {
    let outs = model.output_names();
    let snames = model.state_names();
    let mut forces = Panel {
        y_label: "muscle force [N]".into(),
        lines: Vec::new(),
    };
    let mut lengths = Panel {
        y_label: "muscle length [m]".into(),
        lines: Vec::new(),
    };
    let muscles: Vec<(usize, usize, String)> = outs
        .iter()
        .enumerate()
        .filter_map(|(i, n)| {
            let prefix = n.strip_suffix('F')?;
            let lm = outs.iter().position(|o| *o == format!("{prefix}L_m"))?;
            Some((i, lm, prefix.to_string()))
        })
        .collect();
    if muscles.is_empty() {
        return (forces, lengths);
    }
    let inputs = vec![0.0; model.input_names().len()];
    let mut out = vec![0.0; outs.len()];
    let mut series: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 3 * muscles.len()];
    for (&t, x) in times.iter().zip(states) {
        if model.outputs(t, x, &inputs, &mut out).is_err() {
            continue;
        }
        for (k, (fi, li, prefix)) in muscles.iter().enumerate() {
            series[3 * k].push((t, out[*fi]));
            series[3 * k + 1].push((t, out[*li]));
            if let Some(s) = snames.iter().position(|n| *n == format!("{prefix}L_CE")) {
                series[3 * k + 2].push((t, x[s]));
            }
        }
    }
    let mut c = first_color;
    for (k, (_, _, prefix)) in muscles.iter().enumerate() {
        let mut line = |label: String, points: &Vec<(f64, f64)>| {
            c += 1;
            Line {
                label,
                color: color(c - 1),
                points: points.clone(),
            }
        };
        forces
            .lines
            .push(line(format!("{prefix}F [N]"), &series[3 * k]));
        lengths
            .lines
            .push(line(format!("{prefix}L_m [m]"), &series[3 * k + 1]));
        if !series[3 * k + 2].is_empty() {
            lengths
                .lines
                .push(line(format!("{prefix}L_CE [m]"), &series[3 * k + 2]));
        }
    }
    (forces, lengths)
}

/// `[lo, hi]` with a margin, never empty.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = (0.05 * lo.abs()).max(1.0);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Image formats the plots can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Svg,
}

/// The format a file name asks for (`.png` or `.svg`, any case).
pub fn image_format(path: &Path) -> Result<ImageFormat, PlotError> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("png") => Ok(ImageFormat::Png),
        Some("svg") => Ok(ImageFormat::Svg),
        _ => Err(PlotError::Format(path.display().to_string())),
    }
}

/// Plot the coordinates of `states` (full model states at `times`) to `path`.
pub fn plot_coordinates(
    model: &dyn Model,
    times: &[f64],
    states: &[Vec<f64>],
    path: &Path,
) -> Result<(), PlotError> {
    if times.is_empty() || states.is_empty() {
        return Err(PlotError::Empty);
    }
    let n = model.n_states();
    if let Some((index, x)) = states.iter().enumerate().find(|(_, x)| x.len() != n) {
        return Err(PlotError::StateLength {
            index,
            expected: n,
            got: x.len(),
        });
    }
    let panels = panels(model, times, states);
    render(path, model.title(), "time [s]", "series", times, &panels)
}

/// Plot a [`Trajectory`] of `model`.
pub fn plot_trajectory(
    model: &dyn Model,
    trajectory: &Trajectory,
    path: &Path,
) -> Result<(), PlotError> {
    plot_coordinates(model, &trajectory.times, &trajectory.states, path)
}

/// Read the state columns of `model` back from a CSV file written by
/// `biomotion simulate` (header `t`, the state names, then any other columns).
pub fn read_trajectory_csv(model: &dyn Model, text: &str) -> Result<Trajectory, CsvReadError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or(CsvReadError::Empty)?;
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let t_col = header
        .iter()
        .position(|h| *h == "t")
        .ok_or_else(|| CsvReadError::MissingColumn("t".to_string()))?;
    let cols = model
        .state_names()
        .iter()
        .map(|name| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| CsvReadError::MissingColumn(name.clone()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut trajectory = Trajectory::new();
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != header.len() {
            return Err(CsvReadError::Row {
                line: i + 1,
                message: format!("{} fields, the header has {}", fields.len(), header.len()),
            });
        }
        let number = |c: usize| {
            fields[c].parse::<f64>().map_err(|_| CsvReadError::Row {
                line: i + 1,
                message: format!("`{}` (column `{}`) is not a number", fields[c], header[c]),
            })
        };
        trajectory.times.push(number(t_col)?);
        trajectory
            .states
            .push(cols.iter().map(|&c| number(c)).collect::<Result<_, _>>()?);
    }
    Ok(trajectory)
}

/// A CSV file that [`read_trajectory_csv`] cannot use.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum CsvReadError {
    #[error("the CSV file is empty")]
    Empty,
    #[error("the CSV header has no column `{0}`")]
    MissingColumn(String),
    #[error("CSV line {line}: {message}")]
    Row { line: usize, message: String },
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    labels: &Labels,
    times: &[f64],
    panels: &[Panel],
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let body = root.margin(8, 0, 0, 0).titled(labels.title, (FAMILY, 26))?;
    let (width, _) = body.dim_in_pixel();
    let (plot_area, legend_area) = body.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
    let areas = plot_area.split_evenly((panels.len(), 1));

    let t_lo = times.iter().copied().fold(f64::INFINITY, f64::min);
    let t_hi = times.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (t_lo, t_hi) = if t_hi > t_lo {
        (t_lo, t_hi)
    } else {
        padded(t_lo, t_hi)
    };

    for (area, panel) in areas.iter().zip(panels) {
        let ys = panel
            .lines
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1));
        let (y_lo, y_hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
            (lo.min(y), hi.max(y))
        });
        let (y_lo, y_hi) = padded(y_lo, y_hi);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(t_lo..t_hi, y_lo..y_hi)?;
        chart
            .configure_mesh()
            .x_desc(labels.x_label)
            .y_desc(panel.y_label.as_str())
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 18))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for line in &panel.lines {
            chart.draw_series(LineSeries::new(
                line.points.iter().copied(),
                line.color.stroke_width(2),
            ))?;
        }
    }

    // Legend in its own column, so it never covers the data.
    let lines: Vec<&Line> = panels.iter().flat_map(|p| &p.lines).collect();
    let (_, legend_height) = legend_area.dim_in_pixel();
    let top = 24i32;
    let spacing = ((legend_height as i32 - top - 10) / lines.len().max(1) as i32).clamp(8, 26);
    let font_size = (spacing - 4).clamp(8, 17);
    legend_area.draw(&Text::new(labels.legend_title, (10, 4), (FAMILY, 17)))?;
    for (i, line) in lines.iter().enumerate() {
        let y = top + spacing * i as i32 + spacing / 2;
        legend_area.draw(&PathElement::new(
            vec![(10, y), (40, y)],
            line.color.stroke_width(3),
        ))?;
        legend_area.draw(&Text::new(
            line.label.clone(),
            (48, y - font_size / 2 - 1),
            (FAMILY, font_size),
        ))?;
    }
    Ok(())
}

/// A sink that keeps at most about `max_points` samples for plotting (every
/// `stride`-th sample, plus always the last one).
#[derive(Debug, Clone)]
pub struct PlotSamples {
    stride: usize,
    count: usize,
    kept: Trajectory,
    last: Option<(f64, Vec<f64>)>,
}

impl PlotSamples {
    /// Keep every `stride`-th sample (`stride` 0 is treated as 1).
    pub fn every(stride: usize) -> Self {
        PlotSamples {
            stride: stride.max(1),
            count: 0,
            kept: Trajectory::new(),
            last: None,
        }
    }

    /// A stride that keeps about `max_points` of `expected_samples`.
    pub fn for_expected(expected_samples: usize, max_points: usize) -> Self {
        Self::every(expected_samples.div_ceil(max_points.max(1)))
    }

    /// The kept samples, ending with the last sample received.
    pub fn finish(mut self) -> Trajectory {
        if let Some((t, x)) = self.last.take() {
            if self.kept.times.last() != Some(&t) {
                self.kept.times.push(t);
                self.kept.states.push(x);
            }
        }
        self.kept
    }
}

impl SampleSink for PlotSamples {
    fn sample(&mut self, t: f64, x: &[f64]) -> Result<(), SinkError> {
        if self.count.is_multiple_of(self.stride) {
            self.kept.times.push(t);
            self.kept.states.push(x.to_vec());
            self.last = None;
        } else {
            match &mut self.last {
                Some((lt, lx)) => {
                    *lt = t;
                    lx.clear();
                    lx.extend_from_slice(x);
                }
                None => self.last = Some((t, x.to_vec())),
            }
        }
        self.count += 1;
        Ok(())
    }
}
