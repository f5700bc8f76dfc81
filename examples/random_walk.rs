//! The 19-state random walk of Sutton and Barto (2nd ed., example 7.1 and chapter 12): the RMS
//! error over the 19 states against alpha, for lambda in {0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99,
//! 1}, averaged over 100 runs of 10 episodes, for TD(lambda) with accumulating traces (the book's
//! figure 12.6) and true online TD(lambda) (its figure 12.8), both with qlearn's traces. Writes
//! four figures (the book's measure, the error averaged over the 10 episodes, and the error after
//! the 10th) and prints the best alpha of each lambda. `--quick` runs 10 runs on 6 alphas (CI).
//!
//! `cargo run --release --example random_walk -- --out docs`

use clap::Parser;
use somrl_examples::cli;
use somrl_examples::walk_exp::{Algorithm, Curve, LAMBDAS, Settings, curves, figure};
use std::process::ExitCode;

/// TD(lambda) and true online TD(lambda) on the 19-state random walk.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Independent runs (--quick: 10).
    #[arg(long, default_value_t = 100)]
    runs: usize,
    /// Episodes per run.
    #[arg(long, default_value_t = 10)]
    episodes: usize,
    /// The traces' cut-off: 0 runs the book's algorithms exactly.
    #[arg(long, default_value_t = 0.0)]
    cutoff: f64,
}

/// The step sizes: finer where the high lambdas have their best.
fn alphas(quick: bool) -> Vec<f64> {
    if quick {
        return vec![0.05, 0.1, 0.2, 0.4, 0.6, 0.8];
    }
    let mut a = vec![0.01, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15, 0.175];
    a.extend((4..=20).map(|i| f64::from(i) / 20.0));
    a
}

fn print_best(name: &str, curves: &[Curve]) {
    println!("{name}: the best alpha of each lambda, RMS error mean [95% CI] over the runs");
    println!("  lambda | averaged over the episodes (the book's) | after the last episode");
    for c in curves {
        let show = |after_last| match c.best(after_last) {
            Some(p) => format!("alpha {:<5} {}", p.alpha, p.measure(after_last).mean_ci(3)),
            None => "every alpha diverged".to_string(),
        };
        println!("  {:<6} | {:<39} | {}", c.lambda, show(false), show(true));
    }
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let settings = Settings {
        runs: if c.quick { 10 } else { args.runs },
        episodes: args.episodes,
        alphas: alphas(c.quick),
        lambdas: LAMBDAS.to_vec(),
        cutoff: args.cutoff,
        seed: c.seed,
    };
    if settings.runs == 0 || settings.episodes == 0 {
        return Err("--runs and --episodes must be at least 1".into());
    }
    let dir = c.out_dir("random_walk")?;
    let bar = c.progress(2, "random walk");
    let td = curves(Algorithm::TdLambda, &settings)?;
    bar.inc(1);
    let true_online = curves(Algorithm::TrueOnline, &settings)?;
    bar.finish_and_clear();
    let n = format!("{} runs", settings.runs);
    let y = (0.1, 0.55);
    for (curves, file, what) in [
        (
            &td,
            "random_walk_td_lambda",
            "TD(lambda), accumulating traces",
        ),
        (
            &true_online,
            "random_walk_true_online",
            "True online TD(lambda)",
        ),
    ] {
        let title = format!("{what}: 19-state random walk, {n}");
        figure(&dir.join(format!("{file}.png")), &title, curves, false, y)?;
        let title = format!("{what}: after {} episodes, {n}", settings.episodes);
        figure(
            &dir.join(format!("{file}_after.png")),
            &title,
            curves,
            true,
            y,
        )?;
    }
    print_best("TD(lambda), accumulating traces", &td);
    print_best("true online TD(lambda)", &true_online);
    println!("figures in {}", dir.display());
    if let Some(path) = &c.json {
        cli::write_json(
            path,
            &serde_json::json!({ "settings": settings, "td_lambda": td, "true_online": true_online }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::exit_code("random_walk", run(&Args::parse()))
}
