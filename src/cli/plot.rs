//! `biomotion plot MODEL FILE.csv --out FILE.png`

use anyhow::{Context, Result};
use biomotion::plot::{plot_trajectory, read_trajectory_csv};
use biomotion::setup::model_by_name;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model the CSV file was simulated with (names the columns and the title).
    pub model: String,
    /// CSV file written by `biomotion simulate`.
    pub csv: PathBuf,
    /// Output image (PNG, or SVG for a `.svg` name).
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
}

pub fn run(a: Args) -> Result<()> {
    super::paths::distinct(
        &[("the CSV", a.csv.as_path())],
        &[("--out", a.out.as_path())],
    )?;
    let model = model_by_name(&a.model)?;
    let text = std::fs::read_to_string(&a.csv)
        .with_context(|| format!("cannot read `{}`", a.csv.display()))?;
    let trajectory = read_trajectory_csv(model.as_ref(), &text).with_context(|| {
        format!(
            "`{}` is not a CSV file of model `{}`",
            a.csv.display(),
            a.model
        )
    })?;
    plot_trajectory(model.as_ref(), &trajectory, &a.out)
        .with_context(|| format!("cannot plot to `{}`", a.out.display()))?;
    println!(
        "plot of {} samples written to {}",
        trajectory.len(),
        a.out.display()
    );
    Ok(())
}
