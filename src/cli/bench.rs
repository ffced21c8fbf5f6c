//! `biomotion bench [--json]`: nanoseconds per call of the generated n-link dynamics.

use anyhow::Result;
use biomotion::bench::table;
use std::time::Duration;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print a JSON array of objects instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Repeats per figure (the median is reported); at least 1.
    #[arg(long, default_value_t = 11, value_parser = clap::value_parser!(u64).range(1..))]
    pub repeats: u64,
    /// Shortest batch of calls, in milliseconds; at least 1.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..))]
    pub batch_ms: u64,
}

pub fn run(a: Args) -> Result<()> {
    let rows = table(a.repeats as usize, Duration::from_millis(a.batch_ms));
    if a.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    println!(
        "{:>11}  {:>3}  {:>8}  {:>9}  {:>18}  {:>21}  {:>13}",
        "model", "n", "ops", "derive s", "accelerations ns", "state derivative ns", "jacobian ns"
    );
    for r in &rows {
        println!(
            "{:>11}  {:>3}  {:>8}  {:>9.4}  {:>18.1}  {:>21.1}  {:>13}",
            r.model,
            r.n,
            // models above 20 coordinates have no symbolic mass matrix to count
            if r.ops == 0 {
                "-".to_string()
            } else {
                r.ops.to_string()
            },
            r.derive_s,
            r.accelerations_ns,
            r.state_derivative_ns,
            r.jacobian_ns
                .map(|j| format!("{j:.1}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    println!(
        "(wall-clock ns per call, median of {} repeats, one thread)",
        a.repeats
    );
    Ok(())
}
