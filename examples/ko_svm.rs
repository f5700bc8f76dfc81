//! Ko et al. in simulation: Q-learning over discovered states in the Ko world until the goal is
//! reached, the SVM generalization, and its measures; draws Fig. 4 (Q map), 5 (paths), 6 (the
//! SVMs' action preference everywhere) and 7 (sensor readings classified good or bad).
//!
//! `cargo run --release --example ko_svm -- --help`

use clap::Parser;
use somrl_examples::{cli, figures, ko_exp};
use std::process::ExitCode;

/// Ko, Oh, Jung and Heo (RL + SVM) reproduced in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let exp = ko_exp::settings(c.quick)?;
    let bar = c.progress(1, "Ko et al.");
    let out = ko_exp::run(&exp, c.seed)?;
    bar.finish_and_clear();
    let n = out.numbers();
    println!("Ko et al., seed {}:\n\n{}", c.seed, ko_exp::table(&n));
    let dir = c.out_dir("ko")?;
    let files = figures::ko(&out, &dir)?;
    println!("figures:");
    for f in &files {
        println!("  {}", f.display());
    }
    if let Some(path) = &c.json {
        cli::write_json(path, &serde_json::json!({"ko": n, "figures": files}))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("ko_svm", run(&Args::parse()))
}
