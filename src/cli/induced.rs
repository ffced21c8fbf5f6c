//! `biomotion induced-accelerations MODEL [--input NAME=VALUE].. [--t-end T] [--dt-out DT]
//! [--out FILE.csv] [--plot FILE.png]`

use anyhow::{Context, Result};
use biomotion::induced::along_run;
use biomotion::plot::plot_figure;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// A constant input `NAME=VALUE` (default 0; repeatable).
    #[arg(long = "input", value_parser = super::assignment)]
    pub inputs: Vec<(String, f64)>,
    /// End time (default: the model's).
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Sample spacing (default: t_end / 100).
    #[arg(long)]
    pub dt_out: Option<f64>,
    /// Write the CSV here instead of standard output.
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Also plot them (.png or .svg).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let model = biomotion::setup::model_by_name(&a.model)?;
    let inputs = biomotion::setup::constant_inputs(
        model.as_ref(),
        a.inputs.iter().map(|(n, v)| (n.as_str(), *v)),
    )?;
    let t_end = a.t_end.unwrap_or(model.default_settings().t_end);
    let dt_out = a.dt_out.unwrap_or(t_end / 100.0);
    let table = along_run(
        model.as_ref(),
        &model.default_state(),
        inputs,
        t_end,
        dt_out,
    )?;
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
