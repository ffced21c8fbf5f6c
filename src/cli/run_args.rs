//! The flags of a run that `reactions` and `induced-accelerations` make as `simulate`
//! makes it (its solver, steps and stop conditions are the model's): parameters,
//! initial values, constant inputs, equilibrated muscles, end time and sampling.

use biomotion::simulation::RunRequest;

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Set a parameter, e.g. `--set m2=2.0` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub set: Vec<(String, f64)>,
    /// Set an initial state entry (repeatable).
    #[arg(long, value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub init: Vec<(String, f64)>,
    /// A constant input `NAME=VALUE` (default 0; repeatable).
    #[arg(long = "input", value_name = "NAME=VALUE", value_parser = super::assignment)]
    pub inputs: Vec<(String, f64)>,
    /// Start every muscle in static equilibrium (as `simulate --equilibrate`).
    #[arg(long)]
    pub equilibrate: bool,
    /// End time (default: the model's; the run ends earlier where a stop condition holds).
    #[arg(long)]
    pub t_end: Option<f64>,
    /// Sample spacing (default: the command's).
    #[arg(long)]
    pub dt_out: Option<f64>,
}

impl RunArgs {
    /// The run of `model` these flags ask for.
    pub fn request(self, model: &str) -> RunRequest {
        RunRequest {
            model: model.to_string(),
            t_end: self.t_end,
            params: self.set,
            init: self.init,
            inputs: self.inputs,
            dt_out: self.dt_out,
            equilibrate: self.equilibrate,
            ..Default::default()
        }
    }
}
