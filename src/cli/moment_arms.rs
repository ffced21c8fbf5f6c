//! `biomotion moment-arms MODEL [--muscle NAME] --coordinate Q [--from A --to B --steps N]
//! [--all-coordinates] [--out FILE.csv] [--plot FILE.png]`

use anyhow::{Context, Result};
use biomotion::moment_arms::{sweep_about, About};
use biomotion::plot::plot_figure;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// One muscle (default: every muscle of the model).
    #[arg(long)]
    pub muscle: Option<String>,
    /// The coordinate to sweep (default: the model's first).
    #[arg(long)]
    pub coordinate: Option<String>,
    /// Start of the range (radians for an angle; default: initial value - 1).
    #[arg(long)]
    pub from: Option<f64>,
    /// End of the range (default: initial value + 1).
    #[arg(long)]
    pub to: Option<f64>,
    /// Number of values, ends included.
    #[arg(long, default_value_t = 21)]
    pub steps: usize,
    /// Also each muscle's moment arms about every other coordinate it crosses (its
    /// arm not zero over the whole sweep), as OpenSim's MuscleAnalysis reports them;
    /// their columns follow the swept coordinate's.
    #[arg(long)]
    pub all_coordinates: bool,
    /// Write the CSV here instead of standard output.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Refuse a sweep whose CSV would be larger than this many megabytes.
    #[arg(long, value_name = "MB", default_value_t = biomotion::simulation::DEFAULT_MAX_OUTPUT_MB)]
    pub max_output_mb: f64,
    /// Also plot moment arms and lengths (.png or .svg).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [("--out", &a.out), ("--plot", &a.plot)]
        .into_iter()
        .filter_map(|(f, p)| Some((f, p.as_deref()?)))
        .collect();
    super::paths::distinct(&[], &outputs)?;
    let model = biomotion::setup::model_by_name(&a.model)?;
    // before any work: a row is the value and, per muscle, its length and one arm per
    // coordinate at most, each up to 24 characters
    let muscles = if a.muscle.is_some() {
        1
    } else {
        model.muscle_names().len()
    };
    let row = 25 * (1 + muscles * (1 + model.n_speeds()));
    let megabytes = a.steps as f64 * row as f64 / 1e6;
    if megabytes > a.max_output_mb {
        anyhow::bail!(
            "--steps {} would write up to {} MB, more than --max-output-mb {}; give fewer steps or raise the limit",
            a.steps,
            biomotion::number::rounded(megabytes, 3),
            biomotion::number::number(a.max_output_mb)
        );
    }
    let coords = model.state_names()[..model.n_coordinates()].to_vec();
    let coordinate = match a.coordinate {
        Some(c) => c,
        None => coords
            .first()
            .cloned()
            .with_context(|| format!("model `{}` has no coordinates", a.model))?,
    };
    let x0 = model.default_state();
    let centre = coords
        .iter()
        .position(|c| *c == coordinate)
        .map_or(0.0, |k| x0[k]);
    let about = if a.all_coordinates {
        About::Crossed
    } else {
        About::Swept
    };
    let s = sweep_about(
        model.as_ref(),
        a.muscle.as_deref(),
        &coordinate,
        a.from.unwrap_or(centre - 1.0),
        a.to.unwrap_or(centre + 1.0),
        a.steps,
        about,
    )?;
    match &a.out {
        Some(path) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(path)
                    .with_context(|| format!("cannot create `{}`", path.display()))?,
            );
            s.write_csv(&mut f)
                .with_context(|| format!("cannot write `{}`", path.display()))?;
        }
        None => s.write_csv(&mut std::io::stdout().lock())?,
    }
    if let Some(p) = &a.plot {
        plot_figure(&s.figure(), p).with_context(|| format!("cannot plot to `{}`", p.display()))?;
    }
    Ok(())
}
