//! `biomotion moment-arms MODEL [--muscle NAME] --coordinate Q [--from A --to B --steps N]
//! [--out FILE.csv] [--plot FILE.png]`

use anyhow::{Context, Result};
use biomotion::moment_arms::sweep;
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
    /// Write the CSV here instead of standard output.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Also plot moment arms and lengths (.png or .svg).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let model = biomotion::setup::model_by_name(&a.model)?;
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
    let s = sweep(
        model.as_ref(),
        a.muscle.as_deref(),
        &coordinate,
        a.from.unwrap_or(centre - 1.0),
        a.to.unwrap_or(centre + 1.0),
        a.steps,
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
