//! `biomotion list`

use anyhow::{Context, Result};
use biomotion::models;

#[derive(Debug, clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct Args {}

pub fn run(_: Args) -> Result<()> {
    let rows = models::NAMES
        .iter()
        .map(|&name| {
            let m = models::by_name(name)
                .with_context(|| format!("model `{name}` is listed but missing"))?;
            let s = m.default_settings();
            Ok([
                name.to_string(),
                m.n_speeds().to_string(),
                s.solver.to_string(),
                biomotion::number::number(s.step),
                biomotion::number::number(s.t_end),
                m.title().to_string(),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    let header = ["MODEL", "DOF", "SOLVER", "STEP [s]", "T_END [s]", "TITLE"];
    let mut widths = header.map(str::len);
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.len());
        }
    }
    let line = |cells: [&str; 6]| {
        let mut s = String::new();
        for (i, cell) in cells.iter().enumerate() {
            if i + 1 == cells.len() {
                s.push_str(cell);
            } else {
                s.push_str(&format!("{cell:<w$}  ", w = widths[i]));
            }
        }
        s
    };
    println!("{}", line(header));
    for row in &rows {
        println!("{}", line(row.each_ref().map(String::as_str)));
    }
    Ok(())
}
