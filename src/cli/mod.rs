//! Argument parsing (clap derive) and dispatch: one file per command.

mod bench;
mod dynamics;
mod equations;
mod experiment;
mod induced;
mod javelin;
mod list;
mod moment_arms;
mod paths;
mod plot;
mod reactions;
mod run_args;
mod simulate;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Planar and spatial multibody models: equations derived at build time, simulated here.
#[derive(Debug, Parser)]
#[command(name = "biomotion", version, about, allow_negative_numbers = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List the models with their size and default simulation settings.
    List(list::Args),
    /// Simulate a model and write the samples to CSV (and optionally a plot).
    Simulate(simulate::Args),
    /// Print a model's derived equations of motion.
    Equations(equations::Args),
    /// Evaluate mass matrix, forcing, accelerations and energies at states read from JSON.
    Dynamics(dynamics::Args),
    /// Each muscle's length and moment arm as one coordinate sweeps a range (CSV, plot).
    MomentArms(moment_arms::Args),
    /// The accelerations each force induces (gravity, loads, muscles, velocity products) along a run (CSV, plot).
    InducedAccelerations(induced::Args),
    /// Every joint's reaction force and moment on its child along a run (CSV, plot).
    Reactions(reactions::Args),
    /// Plot the coordinates from a CSV file written by `simulate`.
    Plot(plot::Args),
    /// Time the generated n-link dynamics on this machine (a table, or JSON with --json).
    Bench(bench::Args),
    /// Run one of the chapter's experiments (omit the name to list them).
    Experiment(experiment::Args),
    /// Throw the javelin with release parameters; prints the distance in metres.
    Javelin(javelin::Args),
}

/// Parse, run, and turn an error into a message on stderr and exit status 1.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List(a) => list::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Equations(a) => equations::run(a),
        Command::Dynamics(a) => dynamics::run(a),
        Command::MomentArms(a) => moment_arms::run(a),
        Command::InducedAccelerations(a) => induced::run(a),
        Command::Reactions(a) => reactions::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Experiment(a) => experiment::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Javelin(a) => javelin::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// `NAME=VALUE` for clap.
pub(crate) fn assignment(s: &str) -> Result<(String, f64), String> {
    biomotion::setup::parse_assignment(s).map_err(|e| e.to_string())
}
