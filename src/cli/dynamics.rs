//! `biomotion dynamics MODEL --input FILE.json` (or `-` for stdin)

use anyhow::{Context, Result};
use biomotion::dynamics_json::evaluate_json;
use std::io::Read;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Model name (see `biomotion list`).
    pub model: String,
    /// JSON file `{"params": {..}, "states": [{"q": [..], "u": [..], "inputs": [..]}]}`, or `-` for stdin.
    #[arg(long, value_name = "FILE.json")]
    pub input: PathBuf,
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
    let out = evaluate_json(&a.model, &text).with_context(|| {
        let source = if a.input.as_os_str() == "-" {
            "stdin".to_string()
        } else {
            format!("`{}`", a.input.display())
        };
        format!("dynamics of `{}` from {source}", a.model)
    })?;
    println!("{out}");
    Ok(())
}
