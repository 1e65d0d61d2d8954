//! `tensioner`: the command-line test rig of the hydraulic chain-tensioner model.
//!
//! Glue over the `hydraulic_tensioner` library, one way through: the arguments are parsed
//! ([`args`]) and turned into a validated configuration ([`config`]); a command runs the
//! experiments and formats the results with pure functions ([`rig`], [`sweep`], [`paper`],
//! [`gap`], [`params`], [`format`], and [`plot`] from the package's library, which the
//! validation report's generator shares); [`output`] writes the files (whole or not at all)
//! and prints.

mod args;
mod config;
mod format;
mod gap;
mod output;
mod paper;
mod params;
mod progress;
mod rig;
mod sweep;

use clap::Parser;
use std::process::ExitCode;
use tensioner_cli::plot;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match run(cli).and_then(output::Output::emit) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {:#}", e);
            ExitCode::FAILURE
        }
    }
}

/// Runs one command to its output, writing nothing yet.
fn run(cli: args::Cli) -> anyhow::Result<output::Output> {
    match cli.command {
        args::Command::Rig(a) => rig::run(a),
        args::Command::Sweep(a) => sweep::run(a),
        args::Command::Paper(a) => paper::run(a),
        args::Command::Gap(a) => gap::run(a),
        args::Command::Params(a) => params::run(a),
    }
}
