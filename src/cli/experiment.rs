//! `biomotion experiment NAME [--out-dir DIR] [--method simplex|annealing] [--seed N]`

use anyhow::Result;
use biomotion::experiments::{self, ExperimentOptions, EXPERIMENTS};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Experiment name (`all` runs every one; omit to list them).
    pub name: Option<String>,
    /// Directory for the figures and CSV files.
    #[arg(long, default_value = "experiments")]
    pub out_dir: PathBuf,
    /// Optimizer for `javelin-optimize`: simplex or annealing.
    #[arg(long, default_value = "simplex")]
    pub method: String,
    /// Random seed for simulated annealing.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

pub fn run(a: Args) -> Result<()> {
    let options = ExperimentOptions {
        out_dir: a.out_dir,
        method: a.method,
        seed: a.seed,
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
