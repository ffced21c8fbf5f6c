//! `biomotion javelin --release THETA0,THETA0_DOT,ALPHA0 [--interpolate]`: the
//! chapter's javelin function, the distance in metres.

use anyhow::{bail, Result};
use biomotion::experiments::javelin::{throw_distance, Landing};

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Release orientation theta0 [rad], angular velocity theta0' [rad/s] and angle
    /// of attack alpha0 [rad], comma separated (the chapter's first throw: 0.5,0,0.1).
    #[arg(
        long,
        value_name = "THETA0,THETA0_DOT,ALPHA0",
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true
    )]
    pub release: Vec<f64>,
    /// Interpolate the landing point to y = 0 (default: x of the first step with
    /// y <= 0, as the listing does).
    #[arg(long)]
    pub interpolate: bool,
}

pub fn run(a: Args) -> Result<()> {
    let [t0, w0, a0] = a.release[..] else {
        bail!("--release needs three numbers: THETA0,THETA0_DOT,ALPHA0");
    };
    let landing = if a.interpolate {
        Landing::Interpolated
    } else {
        Landing::FirstStepBelowGround
    };
    let throw = throw_distance([t0, w0, a0], landing)?;
    println!("{:.4}", throw.distance);
    Ok(())
}
