//! The `induced-accelerations` command: a run of a model, and at each sample the
//! generalized accelerations each source induces (`M^-1` of its part of the forcing:
//! gravity, each load, each muscle, the velocity products), whose sum is the
//! acceleration.

use crate::plot::{Figure, FigurePanel};
use crate::runtime::induced::induced_accelerations;
use crate::runtime::{simulate, Trajectory};
use crate::simulation::{PreparedRun, RunRequest};
use anyhow::{bail, Context, Result};
use std::io::Write;

/// Each sample's induced accelerations: `values[sample][source][speed]`.
pub struct InducedTable {
    pub speeds: Vec<String>,
    pub sources: Vec<String>,
    pub times: Vec<f64>,
    pub values: Vec<Vec<Vec<f64>>>,
}

/// The run `simulate` makes of `request` (its solver, steps, stop conditions, input
/// table and equilibrated muscles), sampled every `request.dt_out` (default: a
/// hundredth of the run), with the acceleration split at every sample.  The samples
/// before a failure are still split, and the failure reported.
pub fn along_run(request: &RunRequest) -> Result<InducedTable> {
    let mut request = request.clone();
    if request.dt_out.is_none() {
        let t_end = match request.t_end {
            Some(t) => t,
            None => {
                crate::setup::model_by_name(&request.model)?
                    .default_settings()
                    .t_end
            }
        };
        request.dt_out = Some(t_end / 100.0);
    }
    let prepared = PreparedRun::new(&request)?;
    let model = prepared.model.as_ref();
    let system = prepared.system()?;
    let mut traj = Trajectory::new();
    let run = simulate(
        &system,
        prepared.solver,
        &prepared.x0,
        0.0,
        &prepared.options,
        &mut traj,
    );
    let mut table = InducedTable {
        speeds: model.state_names()
            [model.n_coordinates()..model.n_coordinates() + model.n_speeds()]
            .to_vec(),
        sources: Vec::new(),
        times: Vec::new(),
        values: Vec::new(),
    };
    for (t, x) in traj.times.iter().zip(&traj.states) {
        let parts = system.with_inputs(*t, x, |u| induced_accelerations(model, *t, x, u))?;
        let Some(parts) = parts else {
            bail!("model `{}` does not split its forces", model.name());
        };
        if table.sources.is_empty() {
            table.sources = parts.iter().map(|(n, _)| n.clone()).collect();
        }
        table.times.push(*t);
        table
            .values
            .push(parts.into_iter().map(|(_, v)| v).collect());
    }
    run.with_context(|| format!("the run of `{}` failed", model.name()))?;
    Ok(table)
}

impl InducedTable {
    /// `time`, then per speed each source's `SPEED_rate_from_SOURCE` and the total `SPEED_rate`.
    pub fn write_csv(&self, w: &mut impl Write) -> std::io::Result<()> {
        let mut head = vec!["time".to_string()];
        for s in &self.speeds {
            for src in &self.sources {
                head.push(format!("{s}_rate_from_{src}"));
            }
            head.push(format!("{s}_rate"));
        }
        writeln!(w, "{}", head.join(","))?;
        for (t, v) in self.times.iter().zip(&self.values) {
            let mut row = vec![format!("{t:?}")];
            for k in 0..self.speeds.len() {
                let mut total = 0.0;
                for part in v {
                    row.push(format!("{:?}", part[k]));
                    total += part[k];
                }
                row.push(format!("{total:?}"));
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    }

    /// One panel per speed: each source's induced acceleration and the total.
    pub fn figure(&self, model: &str) -> Figure {
        let panels = self
            .speeds
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let mut series: Vec<(String, Vec<(f64, f64)>)> = self
                    .sources
                    .iter()
                    .enumerate()
                    .map(|(j, src)| {
                        let pts = self
                            .times
                            .iter()
                            .zip(&self.values)
                            .map(|(t, v)| (*t, v[j][k]));
                        (src.clone(), pts.collect())
                    })
                    .collect();
                let total = self
                    .times
                    .iter()
                    .zip(&self.values)
                    .map(|(t, v)| (*t, v.iter().map(|p| p[k]).sum()));
                series.push(("total".to_string(), total.collect()));
                FigurePanel {
                    y_label: format!("{s}_rate"),
                    series,
                }
            })
            .collect();
        Figure {
            title: format!("{model}: induced accelerations"),
            x_label: "time (s)".to_string(),
            legend_title: "source".to_string(),
            panels,
        }
    }
}
