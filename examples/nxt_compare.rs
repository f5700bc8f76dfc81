//! The NXT study's six controllers (Qa, Qb, QSOMa, QSOMb, QTa, QTb) on the simulated NXT robot,
//! 800 iterations each over many seeds: the paper's results table with ours beside it, 95%
//! confidence intervals, learning curves, and the codebooks that explain why the (a) variants fail.
//!
//! `cargo run --release --example nxt_compare -- --help`

use clap::Parser;
use somrl_examples::nxt_exp::{self, Controller, NxtRow};
use somrl_examples::{cli, figures};
use std::process::ExitCode;

/// The NXT study (Q-learning with SOM-encoded states) reproduced in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Runs per controller (at least 2; --quick makes it 5).
    #[arg(long, default_value_t = 30)]
    runs: usize,
    /// Iterations per run (the paper's 800).
    #[arg(long, default_value_t = 800)]
    iterations: u64,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let runs = if c.quick { 5 } else { args.runs };
    if runs < 2 || args.iterations == 0 {
        return Err("--runs must be at least 2 and --iterations at least 1".into());
    }
    let bar = c.progress((runs * 6) as u64, "NXT controllers");
    let all = nxt_exp::run_all(runs, args.iterations, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    let rows: Vec<(Controller, NxtRow)> = all
        .iter()
        .map(|(k, rs)| (*k, NxtRow::of(rs, args.iterations)))
        .collect();
    println!(
        "NXT study, {runs} runs per controller, {} iterations, seeds {}..:\n",
        args.iterations, c.seed
    );
    println!("{}", nxt_exp::table(&rows));
    let spread = |k: Controller| {
        let rs = &all
            .iter()
            .find(|(c, _)| *c == k)
            .expect("every controller ran")
            .1;
        let s: Vec<f64> = rs
            .iter()
            .filter_map(|r| r.codebook.as_deref().map(nxt_exp::sonar_spread))
            .collect();
        s.iter().sum::<f64>() / s.len() as f64
    };
    let (a, b) = (spread(Controller::QSomA), spread(Controller::QSomB));
    println!(
        "sonar component's spread over the 36 units (scaled 0-100): QSOMa {a:.1}, QSOMb {b:.1}"
    );
    let dir = c.out_dir("nxt")?;
    let files = figures::nxt(&all, &dir)?;
    println!("\nfigures:");
    for f in &files {
        println!("  {}", f.display());
    }
    if let Some(path) = &c.json {
        let controllers: serde_json::Map<String, serde_json::Value> = rows
            .iter()
            .map(|(k, r)| {
                (
                    k.name().to_string(),
                    serde_json::json!({"ours": r, "published": k.published()}),
                )
            })
            .collect();
        cli::write_json(
            path,
            &serde_json::json!({
                "runs": runs, "iterations": args.iterations, "seed": c.seed,
                "controllers": controllers,
                "sonar_spread": {"QSOMa": a, "QSOMb": b},
                "figures": files,
            }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("nxt_compare", run(&Args::parse()))
}
