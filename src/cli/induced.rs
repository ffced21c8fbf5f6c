//! `biomotion induced-accelerations MODEL [--set NAME=VALUE].. [--init NAME=VALUE]..
//! [--input NAME=VALUE].. [--equilibrate] [--t-end T] [--dt-out DT] [--out FILE.csv]
//! [--plot FILE.png]`: the run is `simulate`'s (solver, stops, equilibrated muscles).

use anyhow::{Context, Result};
use biomotion::induced::along_run;
use biomotion::plot::plot_figure;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    #[command(flatten)]
    pub run: super::run_args::RunArgs,
    /// Write the CSV here instead of standard output.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Also plot them (.png or .svg).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [("--out", &a.out), ("--plot", &a.plot)]
        .into_iter()
        .filter_map(|(f, p)| Some((f, p.as_deref()?)))
        .collect();
    super::paths::distinct(&[], &outputs)?;
    if let Some(p) = &a.plot {
        biomotion::plot::image_format(p)?;
    }
    // the run is `simulate`'s: its solver, steps and stop conditions
    let request = a.run.request(&a.model);
    let table = along_run(&request)?;
    match &a.out {
        Some(path) => {
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(path)
                    .with_context(|| format!("cannot create `{}`", path.display()))?,
            );
            table
                .write_csv(&mut f)
                .with_context(|| format!("cannot write `{}`", path.display()))?;
        }
        None => table.write_csv(&mut std::io::stdout().lock())?,
    }
    if let Some(p) = &a.plot {
        plot_figure(&table.figure(&a.model), p)
            .with_context(|| format!("cannot plot to `{}`", p.display()))?;
    }
    Ok(())
}
