//! `biomotion dynamics MODEL --input FILE.json` (or `-` for stdin)

use anyhow::{Context, Result};
use biomotion::dynamics_json::write_json;
use std::io::Read;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// JSON file `{"params": {..}, "states": [{"q": [..], "u": [..], "inputs": [..], "extra": [..]}]}`,
    /// or `-` for stdin.  `extra`: the states after `q` and `u` (each muscle's `L_CE` in
    /// metres, positive, and `A` in [0, 1]), by default the model's initial ones.
    #[arg(long, value_name = "FILE.json")]
    pub input: PathBuf,
    /// Indent the JSON (default: compact, one state's results per line).
    #[arg(long)]
    pub pretty: bool,
    /// Refuse states whose results would be larger than this many megabytes.
    #[arg(long, value_name = "MB", default_value_t = biomotion::simulation::DEFAULT_MAX_OUTPUT_MB)]
    pub max_output_mb: f64,
}

pub fn run(a: Args) -> Result<()> {
    let text = if a.input.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .context("cannot read the JSON input from stdin")?;
        s
    } else {
        std::fs::read_to_string(&a.input)
            .with_context(|| format!("cannot read `{}`", a.input.display()))?
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    write_json(&a.model, &text, &mut out, a.pretty, a.max_output_mb).with_context(|| {
        let source = if a.input.as_os_str() == "-" {
            "stdin".to_string()
        } else {
            format!("`{}`", a.input.display())
        };
        format!("dynamics of `{}` from {source}", a.model)
    })?;
    Ok(())
}
