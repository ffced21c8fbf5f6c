//! `biomotion reactions MODEL [--set NAME=VALUE].. [--init NAME=VALUE].. [--input
//! NAME=VALUE].. [--t-end T] [--dt-out DT] [--on child|parent] [--frame ground|child|parent]
//! --out FILE.csv [--plot FILE.png]`: the run is `simulate`'s (solver, stops, equilibrated
//! muscles).

use anyhow::{Context, Result};
use biomotion::plot::plot_figure;
use biomotion::runtime::reactions::ReactionFrame;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    #[command(flatten)]
    pub run: super::run_args::RunArgs,
    /// The reaction on the child (at the joint's centre on it) or on the parent (at the
    /// joint's centre on the parent), as OpenSim's `apply_on_bodies` (default child).
    #[arg(long, default_value = "child", value_parser = on_body)]
    pub on: biomotion::reactions::OnBody,
    /// Components in the ground frame, the child's or the parent's (default ground).
    #[arg(long, default_value = "ground", value_parser = frame)]
    pub frame: ReactionFrame,
    /// CSV file: t, the state, then per joint its force, moment and point.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Also plot them (.png or .svg).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

fn on_body(s: &str) -> Result<biomotion::reactions::OnBody, String> {
    match s {
        "child" => Ok(biomotion::reactions::OnBody::Child),
        "parent" => Ok(biomotion::reactions::OnBody::Parent),
        _ => Err(format!("unknown body `{s}`: use child or parent")),
    }
}

fn frame(s: &str) -> Result<ReactionFrame, String> {
    ReactionFrame::from_name(s)
        .ok_or_else(|| format!("unknown frame `{s}`: use ground, child or parent"))
}

pub fn run(a: Args) -> Result<()> {
    let outputs: Vec<(&str, &std::path::Path)> = [
        ("--out", Some(a.out.as_path())),
        ("--plot", a.plot.as_deref()),
    ]
    .into_iter()
    .filter_map(|(f, p)| Some((f, p?)))
    .collect();
    super::paths::distinct(&[], &outputs)?;
    // a plot that cannot be written is refused before the run, not after it
    if let Some(p) = &a.plot {
        biomotion::plot::image_format(p)?;
    }
    // sampled every step by default
    let request = a.run.request(&a.model);
    let table = biomotion::reactions::along_run(&request, a.on, a.frame, &a.out)?;
    if let Some(p) = &a.plot {
        plot_figure(&table.figure(&a.model), p)
            .with_context(|| format!("cannot plot to `{}`", p.display()))?;
    }
    Ok(())
}
