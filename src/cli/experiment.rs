//! `biomotion experiment NAME [--out-dir DIR] [--method simplex|annealing] [--seed N]`

use anyhow::{bail, Result};
use biomotion::experiments::{self, ExperimentOptions, EXPERIMENTS};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Experiment name (`all` runs every one; omit to list them).
    pub name: Option<String>,
    /// Directory for the figures and CSV files.
    #[arg(long, default_value = "experiments")]
    pub out_dir: PathBuf,
    /// Optimizer for `javelin-optimize`: simplex (default) or annealing.
    #[arg(long)]
    pub method: Option<String>,
    /// Random seed for simulated annealing (default 1).
    #[arg(long)]
    pub seed: Option<u64>,
}

/// The experiments that take `--method` and `--seed`.
const OPTIMIZING: [&str; 1] = ["javelin-optimize"];

pub fn run(a: Args) -> Result<()> {
    if a.method.is_some() || a.seed.is_some() {
        let name = a.name.as_deref().unwrap_or("");
        if !OPTIMIZING.contains(&name) {
            bail!(
                "--method and --seed apply to {} only, not to `{name}`",
                OPTIMIZING.join(", ")
            );
        }
    }
    if a.seed.is_some() && a.method.as_deref() != Some("annealing") {
        bail!("--seed applies to --method annealing only");
    }
    let defaults = ExperimentOptions::default();
    let options = ExperimentOptions {
        out_dir: a.out_dir,
        method: a.method.unwrap_or(defaults.method),
        seed: a.seed.unwrap_or(defaults.seed),
    };
    match a.name.as_deref() {
        None => {
            for (name, what, _) in EXPERIMENTS {
                println!("{name:<24} {what}");
            }
        }
        Some("all") => {
            for (name, _, _) in EXPERIMENTS {
                println!("== {name}");
                println!("{}", experiments::run(name, &options)?);
            }
        }
        Some(name) => print!("{}", experiments::run(name, &options)?),
    }
    Ok(())
}
