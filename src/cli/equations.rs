//! `biomotion equations MODEL [--latex] [--compare-hand]`

use anyhow::{bail, Result};
use biomotion::hand_check::compare_arm;
use biomotion::setup::model_by_name;

/// Relative differences above this mean the two derivations disagree.
const TOLERANCE: f64 = 1e-9;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// Print LaTeX instead of text.
    #[arg(long)]
    pub latex: bool,
    /// Arm only: show the hand derivation of the listing too, and compare both numerically.
    #[arg(long)]
    pub compare_hand: bool,
    /// Number of random states for the numeric comparison.
    #[arg(long, default_value_t = 5, requires = "compare_hand")]
    pub samples: usize,
    /// Seed of the random states.
    #[arg(long, default_value_t = 2024, requires = "compare_hand")]
    pub seed: u64,
}

pub fn run(a: Args) -> Result<()> {
    let model = model_by_name(&a.model)?;
    let generated = if a.latex {
        model.equations_latex()
    } else {
        model.equations_text()
    };
    if !a.compare_hand {
        print!("{generated}");
        if !generated.ends_with('\n') {
            println!();
        }
        return Ok(());
    }
    if a.model != "arm" {
        bail!(
            "--compare-hand: only `arm` has a hand derivation (biomotion::hand::arm), `{}` has none",
            a.model
        );
    }
    if a.samples == 0 {
        bail!("--samples must be at least 1");
    }
    println!("=== Generated equations (derived at build time by biomotion-codegen) ===");
    println!("{}", generated.trim_end());
    println!();
    println!("=== Hand derivation (src/hand/arm.rs, the chapter's Listing 2) ===");
    println!("{}", biomotion::hand::arm::TEXT.trim_end());
    println!();

    let params = biomotion::models::arm::Params::default();
    let c = compare_arm(&params, a.samples, a.seed);
    println!(
        "=== Numeric check: generated vs hand mass_matrix_and_forcing at {} random states (seed {}) ===",
        a.samples, a.seed
    );
    println!("relative difference = max |generated - hand| / max |hand| per quantity; default parameters");
    println!(
        "{:>9} {:>9} {:>9} {:>9} {:>10} {:>9} | {:>9} {:>9} {:>9}",
        "phi1", "phi2", "phi1_dot", "phi2_dot", "M_shoulder", "M_elbow", "M", "f", "q''"
    );
    for s in &c.states {
        println!(
            "{:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>10.4} {:>9.4} | {:>9.2e} {:>9.2e} {:>9.2e}",
            s.q[0],
            s.q[1],
            s.u[0],
            s.u[1],
            s.torques[0],
            s.torques[1],
            s.mass_matrix,
            s.forcing,
            s.accelerations
        );
    }
    let max = c.max_relative_difference();
    println!("max relative difference: {max:.3e}");
    if max.is_nan() || max > TOLERANCE {
        bail!("the generated and hand-derived equations disagree (max relative difference {max:e} > {TOLERANCE:e})");
    }
    Ok(())
}
