//! The `biomotion` command line: list the models, simulate one to CSV (and a plot),
//! print its equations, evaluate its dynamics from JSON.  The work is done by the
//! library (`biomotion::{simulation, plot, dynamics_json, hand_check}`); the
//! commands under `cli/` parse arguments and print.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
