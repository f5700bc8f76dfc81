//! Values shared between neighbouring units: Q-learning on an 8 x 8 SOM's winner (tabular)
//! against the same map's soft encodings (a Gaussian of the lattice distance around the winner;
//! inverse distances to the 4 nearest units) on a point robot's walk to a goal, over seeds.
//! Prints the steps per episode early and late in learning (mean and 95% interval over seeds)
//! and Welch's p of each soft arm's early steps against the hard arm's.
//!
//! `cargo run --release --example soft_states -- --help`

use clap::Parser;
use somrl_examples::{cli, soft_exp};
use std::process::ExitCode;

/// Hard against soft SOM states for Q-learning.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let dir = c.out_dir("soft_states")?;
    let runs = if c.quick { 3 } else { 10 } * soft_exp::Encoding::ALL.len();
    let bar = c.progress(runs as u64, "soft states");
    let study = soft_exp::study(c.quick, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    println!(
        "Q-learning on SOM states, seeds {:?}, {} episodes each\n\n{}",
        study.seeds,
        study.episodes,
        soft_exp::table(&study)
    );
    let curve = dir.join("curves.json");
    cli::write_json(&curve, &study)?;
    println!("wrote {}", curve.display());
    if let Some(path) = &c.json {
        cli::write_json(path, &study)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
