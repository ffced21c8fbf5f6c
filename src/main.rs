//! The `biomotion` command line: list the models, simulate one to CSV (and a plot),
//! print its equations, evaluate its dynamics from JSON.  The work is done by the
//! library (`biomotion::{simulation, plot, dynamics_json, hand_check}`); the
//! commands under `cli/` parse arguments and print.

mod cli;

fn main() -> std::process::ExitCode {
    // A closed pipe (`biomotion list | head`) ends the program quietly, as it does any
    // Unix filter, instead of a panic in `println!` (Rust ignores SIGPIPE by default).
    #[cfg(unix)]
    // SAFETY: restoring a signal's default disposition before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    cli::main()
}
