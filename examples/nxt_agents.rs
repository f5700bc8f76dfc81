//! Beyond the NXT study (issue 21): Touzet's goal-directed agent (no reward, a goal input) and
//! Smith's continuous action map, in the study's NXT world, against the six controllers, scored
//! by the study's total reward over 800 iterations (mean and 95% interval over the seeds).
//!
//! `cargo run --release --example nxt_agents -- --help`

use clap::Parser;
use somrl_examples::{cli, nxt_agents};
use std::process::ExitCode;

/// Touzet's goal-directed agent and Smith's continuous actions in the simulated NXT world.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Runs per controller (at least 2; --quick makes it 3).
    #[arg(long, default_value_t = 30)]
    runs: usize,
    /// Iterations per run (the paper's 800; --quick makes it 200).
    #[arg(long, default_value_t = 800)]
    iterations: u64,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let (runs, iterations) = if c.quick {
        (3, 200)
    } else {
        (args.runs, args.iterations)
    };
    if runs < 2 || iterations == 0 {
        return Err("--runs must be at least 2 and --iterations at least 1".into());
    }
    let v = nxt_agents::study(c, runs, iterations)?;
    if let Some(path) = &c.json {
        cli::write_json(path, &v)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::exit_code("nxt_agents", run(&Args::parse()))
}
