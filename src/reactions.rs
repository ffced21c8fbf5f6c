//! The `reactions` command: a run of a model, and at each sample every joint's
//! reaction on its child (force, and moment about the joint's centre) in the chosen
//! frame's components, written to CSV a whole row at a time as the run goes (OpenSim's
//! JointReaction analysis along a forward simulation).

use crate::plot::{Figure, FigurePanel};
use crate::runtime::reactions::{JointReaction, ReactionFrame};
use crate::runtime::{simulate, CsvSink, Model, ModelError};
use crate::simulation::{PreparedRun, RunRequest};
use anyhow::{Context, Result};
use std::path::Path;

/// The reactions along a run: `values[sample][column]`, columns per joint
/// `JOINT_F{x,y,z}`, `JOINT_M{..}` (the frame's components), `JOINT_point_{x,y,z}`.
pub struct ReactionTable {
    pub on: OnBody,
    pub frame: ReactionFrame,
    pub joints: Vec<String>,
    pub dim: usize,
    pub columns: Vec<String>,
    pub times: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

fn axes(dim: usize) -> (&'static [&'static str], &'static [&'static str]) {
    if dim == 3 {
        (&["x", "y", "z"], &["x", "y", "z"])
    } else {
        (&["x", "y"], &["z"])
    }
}

/// Which body's reaction: the parent's on the child at the joint's centre on the child
/// (OpenSim's `apply_on_bodies` child), or the child's on the parent at its centre on
/// the parent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnBody {
    Child,
    Parent,
}

/// The columns of the reactions at state `x`, and their values.
fn row(
    rs: &[JointReaction],
    on: OnBody,
    frame: ReactionFrame,
    dim: usize,
) -> (Vec<String>, Vec<f64>) {
    let (f_axes, m_axes) = axes(dim);
    let (mut names, mut values) = (Vec::new(), Vec::new());
    for r in rs {
        let (force, moment, point) = match on {
            OnBody::Child => (r.force(frame).to_vec(), r.moment(frame).to_vec(), &r.point),
            OnBody::Parent => (
                r.force_on_parent(frame),
                r.moment_on_parent(frame),
                &r.parent_point,
            ),
        };
        for (a, v) in f_axes.iter().zip(&force) {
            names.push(format!("{}_F{a}", r.joint));
            values.push(*v);
        }
        for (a, v) in m_axes.iter().zip(&moment) {
            names.push(format!("{}_M{a}", r.joint));
            values.push(*v);
        }
        for (a, v) in f_axes.iter().zip(point) {
            names.push(format!("{}_point_{a}", r.joint));
            values.push(*v);
        }
    }
    (names, values)
}

fn reactions_at(
    model: &dyn Model,
    t: f64,
    x: &[f64],
    inputs: &[f64],
) -> Result<Vec<JointReaction>, ModelError> {
    model.joint_reactions(t, x, inputs)?.ok_or_else(|| {
        ModelError::Other(if model.n_coordinates() == 0 {
            format!("model `{}` has no joints, so no joint reactions", model.name())
        } else {
            format!(
                "model `{}` has no joint reactions (they are derived for models up to the symbolic size)",
                model.name()
            )
        })
    })
}

/// Runs the request as `simulate` would (its solver, stops, inputs and sampling); at
/// every sample the reactions go to `out` (CSV: `t`, the state, the reactions), flushed
/// row by row, and to the returned table.  A run that fails part-way still leaves its
/// samples in the file, and is reported as the error.
pub fn along_run(
    request: &RunRequest,
    on: OnBody,
    frame: ReactionFrame,
    out: &Path,
) -> Result<ReactionTable> {
    let prepared = PreparedRun::new(request)?;
    let model = prepared.model.as_ref();
    let system = prepared.system()?;
    let first = system.with_inputs(0.0, &prepared.x0, |u| {
        reactions_at(model, 0.0, &prepared.x0, u)
    })?;
    let dim = first.first().map_or(2, |r| r.point.len());
    let (columns, _) = row(&first, on, frame, dim);
    let mut table = ReactionTable {
        on,
        frame,
        joints: first.iter().map(|r| r.joint.clone()).collect(),
        dim,
        columns: columns.clone(),
        times: Vec::new(),
        values: Vec::new(),
    };
    let file =
        std::fs::File::create(out).with_context(|| format!("cannot create `{}`", out.display()))?;
    let (times, values) = (&mut table.times, &mut table.values);
    let mut sink = CsvSink::with_outputs_whole_rows(
        file,
        &model.state_names(),
        &columns,
        |t, x, o: &mut [f64]| {
            let rs = system.with_inputs(t, x, |u| reactions_at(model, t, x, u))?;
            let (_, v) = row(&rs, on, frame, dim);
            o.copy_from_slice(&v);
            times.push(t);
            values.push(v);
            Ok(())
        },
    )
    .with_context(|| format!("cannot write `{}`", out.display()))?;
    let run = simulate(
        &system,
        prepared.solver,
        &prepared.x0,
        0.0,
        &prepared.options,
        &mut sink,
    );
    drop(sink);
    run.with_context(|| {
        format!(
            "the run of `{}` failed (the samples before it are in `{}`)",
            model.name(),
            out.display()
        )
    })?;
    Ok(table)
}

impl ReactionTable {
    /// Per joint a panel of the force's components and one of the moment's.
    pub fn figure(&self, model: &str) -> Figure {
        let (f_axes, m_axes) = axes(self.dim);
        let per_joint = f_axes.len() * 2 + m_axes.len();
        let series =
            |j: usize, off: usize, kind: &str, axes: &[&str]| -> Vec<(String, Vec<(f64, f64)>)> {
                axes.iter()
                    .enumerate()
                    .map(|(i, a)| {
                        let c = j * per_joint + off + i;
                        let pts = self.times.iter().zip(&self.values).map(|(t, v)| (*t, v[c]));
                        (format!("{kind}{a}"), pts.collect())
                    })
                    .collect()
            };
        let mut panels = Vec::new();
        for (j, name) in self.joints.iter().enumerate() {
            panels.push(FigurePanel {
                y_label: format!("{name} force (N)"),
                series: series(j, 0, "F", f_axes),
            });
            panels.push(FigurePanel {
                y_label: format!("{name} moment (N m)"),
                series: series(j, f_axes.len(), "M", m_axes),
            });
        }
        Figure {
            title: format!(
                "{model}: joint reactions on the {}, {} components",
                match self.on {
                    OnBody::Child => "child",
                    OnBody::Parent => "parent",
                },
                self.frame.name()
            ),
            x_label: "time (s)".to_string(),
            legend_title: "component".to_string(),
            panels,
        }
    }
}
