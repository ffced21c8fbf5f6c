//! `biomotion moment-arms`: each muscle's length and moment arm `-dL/dq` as one
//! coordinate sweeps a range, the others at the model's initial state -- the first
//! question asked of a musculoskeletal model.  The values are the generated outputs
//! (`L_m`, `moment_arm_<q>`: symbolic lengths and derivatives), read by name, so any
//! model with muscles works.

use crate::plot::{Figure, FigurePanel};
use crate::runtime::{Model, ModelError};
use std::io::Write;

#[derive(Debug, thiserror::Error)]
pub enum MomentArmError {
    #[error("model `{0}` has no muscles")]
    NoMuscles(String),
    #[error("model `{model}` has no muscle `{name}`; its muscles are: {known}")]
    UnknownMuscle {
        model: String,
        name: String,
        known: String,
    },
    #[error("model `{model}` has no coordinate `{name}`; its coordinates are: {known}")]
    UnknownCoordinate {
        model: String,
        name: String,
        known: String,
    },
    #[error("model `{model}` has no moment arms about `{name}` (with quaternion coordinates the arms are about the speeds: {speeds})")]
    NoArm {
        model: String,
        name: String,
        speeds: String,
    },
    #[error("the sweep needs at least 2 steps, got {0}")]
    Steps(usize),
    #[error("the sweep's range must be finite, got {from} to {to}")]
    Range { from: f64, to: f64 },
    #[error("at {coordinate} = {value}: {source}")]
    Model {
        coordinate: String,
        value: f64,
        source: ModelError,
    },
}

/// The lengths and moment arms of the muscles over a coordinate's range.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub model: String,
    pub coordinate: String,
    /// whether the coordinate is an angle (radians; the plot shows degrees)
    pub angle: bool,
    pub values: Vec<f64>,
    pub muscles: Vec<String>,
    /// per muscle, per value
    pub lengths: Vec<Vec<f64>>,
    /// about the swept coordinate
    pub arms: Vec<Vec<f64>>,
    /// per muscle, its arms about the other coordinates it crosses (with
    /// [`sweep_about`] and [`About::Crossed`]), each named
    pub others: Vec<Vec<(String, Vec<f64>)>>,
}

/// Which moment arms a sweep reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum About {
    /// about the swept coordinate only
    Swept,
    /// also about every other coordinate a muscle crosses (its arm not zero
    /// everywhere on the sweep), as OpenSim's MuscleAnalysis reports them: a
    /// biarticular muscle's arm about its other joint as this one moves
    Crossed,
}

/// Sweep `coordinate` over `steps` values from `from` to `to` (the other states as
/// declared initially) for the muscle `muscle`, or all of them: the arms about the
/// swept coordinate.
pub fn sweep(
    model: &dyn Model,
    muscle: Option<&str>,
    coordinate: &str,
    from: f64,
    to: f64,
    steps: usize,
) -> Result<Sweep, MomentArmError> {
    sweep_about(model, muscle, coordinate, from, to, steps, About::Swept)
}

/// [`sweep`], with the arms `about` asks for.
pub fn sweep_about(
    model: &dyn Model,
    muscle: Option<&str>,
    coordinate: &str,
    from: f64,
    to: f64,
    steps: usize,
    about: About,
) -> Result<Sweep, MomentArmError> {
    let names = model.output_names();
    let all = model.muscle_names();
    if all.is_empty() {
        return Err(MomentArmError::NoMuscles(model.name().into()));
    }
    let chosen: Vec<String> = match muscle {
        None => all.clone(),
        Some(m) if all.iter().any(|n| n == m) => vec![m.to_string()],
        Some(m) => {
            return Err(MomentArmError::UnknownMuscle {
                model: model.name().into(),
                name: m.into(),
                known: all.join(", "),
            })
        }
    };
    // a model's only muscle has unprefixed outputs
    let prefix = |m: &str| {
        if all.len() == 1 {
            String::new()
        } else {
            format!("{m}_")
        }
    };
    let coords: Vec<String> = model.state_names()[..model.n_coordinates()].to_vec();
    let Some(k) = coords.iter().position(|c| c == coordinate) else {
        return Err(MomentArmError::UnknownCoordinate {
            model: model.name().into(),
            name: coordinate.into(),
            known: coords.join(", "),
        });
    };
    if steps < 2 {
        return Err(MomentArmError::Steps(steps));
    }
    if !(from.is_finite() && to.is_finite()) {
        return Err(MomentArmError::Range { from, to });
    }
    let index = |name: String| names.iter().position(|n| *n == name);
    let l_idx: Vec<usize> = chosen
        .iter()
        .map(|m| index(format!("{}L_m", prefix(m))).expect("every muscle's length"))
        .collect();
    let r_idx = chosen
        .iter()
        .map(|m| index(format!("{}moment_arm_{coordinate}", prefix(m))))
        .collect::<Option<Vec<usize>>>()
        .ok_or_else(|| {
            let nq = model.n_coordinates();
            MomentArmError::NoArm {
                model: model.name().into(),
                name: coordinate.into(),
                speeds: model.state_names()[nq..nq + model.n_speeds()].join(", "),
            }
        })?;
    // the arms about the other coordinates (about the speeds, with quaternions)
    let nq = model.n_coordinates();
    let speeds = model.state_names()[nq..nq + model.n_speeds()].to_vec();
    let other_idx: Vec<Vec<(String, usize)>> = chosen
        .iter()
        .map(|m| match about {
            About::Swept => Vec::new(),
            About::Crossed => speeds
                .iter()
                .map(|s| s.strip_suffix("_dot").unwrap_or(s).to_string())
                .filter(|c| c != coordinate)
                .filter_map(|c| Some((c.clone(), index(format!("{}moment_arm_{c}", prefix(m)))?)))
                .collect(),
        })
        .collect();
    let mut others: Vec<Vec<(String, Vec<f64>)>> = other_idx
        .iter()
        .map(|v| v.iter().map(|(c, _)| (c.clone(), Vec::new())).collect())
        .collect();
    let inputs = vec![0.0; model.input_names().len()];
    let mut x = model.default_state();
    let mut out = vec![0.0; names.len()];
    let values: Vec<f64> = (0..steps)
        // the ends exactly as asked (a range's end is inside it)
        .map(|i| match i {
            0 => from,
            i if i == steps - 1 => to,
            i => from + (to - from) * i as f64 / (steps - 1) as f64,
        })
        .collect();
    let (mut lengths, mut arms) = (
        vec![Vec::new(); chosen.len()],
        vec![Vec::new(); chosen.len()],
    );
    // a length that holds only over a range (a regression's) is not reported outside it
    let ranges: Vec<_> = (model.valid_ranges().iter())
        .filter(|r| chosen.iter().any(|m| m == r.muscle))
        .copied()
        .collect();
    for &v in &values {
        x[k] = v;
        crate::runtime::muscle::valid_range::check(&ranges, &x).map_err(|source| {
            MomentArmError::Model {
                coordinate: coordinate.into(),
                value: v,
                source,
            }
        })?;
        model
            .outputs(0.0, &x, &inputs, &mut out)
            .map_err(|source| MomentArmError::Model {
                coordinate: coordinate.into(),
                value: v,
                source,
            })?;
        for (m, (&li, &ri)) in l_idx.iter().zip(&r_idx).enumerate() {
            lengths[m].push(out[li]);
            arms[m].push(out[ri]);
            for (j, (_, oi)) in other_idx[m].iter().enumerate() {
                others[m][j].1.push(out[*oi]);
            }
        }
    }
    // a muscle crosses the coordinates its arm about is not zero everywhere
    for o in &mut others {
        o.retain(|(_, v)| v.iter().any(|&r| r != 0.0));
    }
    Ok(Sweep {
        model: model.name().into(),
        coordinate: coordinate.into(),
        angle: model.coordinate_is_angle()[k],
        values,
        muscles: chosen,
        lengths,
        arms,
        others,
    })
}

impl Sweep {
    /// CSV: the coordinate, then each muscle's length and moment arm (SI units).
    pub fn write_csv(&self, w: &mut impl Write) -> std::io::Result<()> {
        let mut header = vec![self.coordinate.clone()];
        for m in &self.muscles {
            header.push(format!("{m}_L_m"));
            header.push(format!("{m}_moment_arm_{}", self.coordinate));
        }
        for (m, o) in self.muscles.iter().zip(&self.others) {
            header.extend(o.iter().map(|(c, _)| format!("{m}_moment_arm_{c}")));
        }
        writeln!(w, "{}", header.join(","))?;
        for (i, v) in self.values.iter().enumerate() {
            let mut row = vec![format!("{v:?}")];
            for m in 0..self.muscles.len() {
                row.push(format!("{:?}", self.lengths[m][i]));
                row.push(format!("{:?}", self.arms[m][i]));
            }
            for o in &self.others {
                row.extend(o.iter().map(|(_, v)| format!("{:?}", v[i])));
            }
            writeln!(w, "{}", row.join(","))?;
        }
        Ok(())
    }

    /// Moment arms and lengths against the coordinate (degrees for an angle).
    pub fn figure(&self) -> Figure {
        let (scale, unit) = if self.angle {
            (180.0 / std::f64::consts::PI, "deg")
        } else {
            (1.0, "m")
        };
        let series = |ys: &[Vec<f64>], f: f64, what: &str| -> Vec<(String, Vec<(f64, f64)>)> {
            self.muscles
                .iter()
                .zip(ys)
                .map(|(m, y)| {
                    let pts = self
                        .values
                        .iter()
                        .zip(y)
                        .map(|(v, y)| (v * scale, y * f))
                        .collect();
                    (format!("{m} {what}"), pts)
                })
                .collect()
        };
        let arm_unit = if self.angle { "mm" } else { "1 (x 1000)" };
        Figure {
            title: format!("{}: moment arms about {}", self.model, self.coordinate),
            x_label: format!("{} [{unit}]", self.coordinate),
            legend_title: "muscle".into(),
            panels: vec![
                FigurePanel {
                    y_label: format!("moment arm [{arm_unit}]"),
                    series: series(&self.arms, 1000.0, "arm"),
                },
                FigurePanel {
                    y_label: "muscle-tendon length [m]".into(),
                    series: series(&self.lengths, 1.0, "length"),
                },
            ],
        }
    }
}
