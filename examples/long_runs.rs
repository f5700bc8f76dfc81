//! Long runs: 10 million online SOM steps and 10 million Q-learning updates, checking after every
//! million that nothing became NaN or infinite and that Q stays within its bound
//! max(|Q0|, R_max / (1 - gamma)). `--quick` runs 200,000 of each (CI).
//!
//! `cargo run --release --example long_runs`

use clap::Parser;
use qlearn::{Agent, EpsilonGreedy, GridWorld, QTable, Rewards, StepSize, Tabular, run_episode};
use rand::{RngExt, SeedableRng};
use som_core::{Gaussian, Lattice, Som};
use somrl_examples::cli;
use somrl_traits::Constant;
use std::process::ExitCode;
use std::time::Instant;

/// Long runs of the online SOM and of Q-learning, with their invariants checked.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Steps of each run (--quick: 200,000).
    #[arg(long, default_value_t = 10_000_000)]
    steps: u64,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let steps = if c.quick { 200_000 } else { args.steps };
    let chunk = 1_000_000u64.min(steps);
    let mut rng = rand::rngs::StdRng::seed_from_u64(c.seed);
    // The SOM: 10 x 10, 16-d samples from a fixed distribution, learning rate and radius decaying
    // over the whole run, online steps on fresh samples.
    let mut som = Som::<f32>::new(
        Lattice::hexagonal(10, 10)?,
        16,
        Gaussian::minisom(3.0, 0.5, steps)?.into(),
    )?;
    let bar = c.progress(2 * steps / chunk, "long runs");
    let start = Instant::now();
    let mut x = [0f32; 16];
    let mut done = 0;
    while done < steps {
        for t in done..(done + chunk).min(steps) {
            for (k, v) in x.iter_mut().enumerate() {
                *v = rng.random::<f32>() * (1.0 + k as f32);
            }
            som.step(&x, t)?;
        }
        done = (done + chunk).min(steps);
        if let Some(v) = som.weights_flat().iter().find(|v| !v.is_finite()) {
            return Err(format!("SOM weight became {v} after {done} steps").into());
        }
        bar.inc(1);
    }
    let som_s = start.elapsed().as_secs_f64();
    // Q-learning on cliff walking: rewards in [-100, -1], gamma 0.9, Q starting at 0, so
    // |Q| <= 100 / (1 - 0.9) = 1000.
    let mut env = GridWorld::cliff_walking();
    let mut agent = Agent::builder()
        .fixed(Tabular::new(48))
        .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
        .step_size(StepSize::global(Constant::new(0.5)?)?)
        .gamma(0.9)
        .table(QTable::builder().n_states(48).n_actions(4).build()?)
        .build()?;
    let bound = 100.0 / (1.0 - 0.9);
    let start = Instant::now();
    let mut checked = 0;
    while agent.steps() < steps {
        let left = (steps - agent.steps()).min(10_000);
        run_episode(&mut env, &mut agent, left, Rewards::Total, &mut rng)?;
        if agent.steps() >= checked + chunk || agent.steps() >= steps {
            checked = agent.steps();
            if let Some(q) = agent
                .table()
                .values()
                .iter()
                .find(|q| !q.is_finite() || q.abs() > bound)
            {
                return Err(format!(
                    "Q-value {q} after {checked} updates: outside [-{bound}, {bound}]"
                )
                .into());
            }
            bar.inc(1);
        }
    }
    let q_s = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let max_q = agent
        .table()
        .values()
        .iter()
        .fold(0.0f64, |m, q| m.max(q.abs()));
    println!("online SOM: {steps} steps in {som_s:.1} s, every weight finite");
    println!(
        "Q-learning: {} updates in {q_s:.1} s, every value finite, max |Q| = {max_q:.2} <= {bound}",
        agent.steps()
    );
    if let Some(path) = &c.json {
        cli::write_json(
            path,
            &serde_json::json!({
                "som_steps": steps, "som_seconds": som_s,
                "q_updates": agent.steps(), "q_seconds": q_s, "max_abs_q": max_q, "q_bound": bound,
            }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("long_runs", run(&Args::parse()))
}
