//! `tiltlab`: the command-line front end on the physics core.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("tiltlab: {message}");
            ExitCode::FAILURE
        }
    }
}
