//! Planning inside the loop on Sutton and Barto's Dyna maze (docs/planning.md):
//!
//! 1. Figure 8.2: steps per episode over 50 episodes, averaged over 30 runs, for Dyna-Q with 0,
//!    5 and 50 planning steps (qlearn's `Trainer::train_planned` with vsam's `DynaQPlanner`).
//! 2. Example 8.4: updates until the greedy path is the shortest, for Dyna-Q and prioritized
//!    sweeping (vsam's `PrioritizedSweepingPlanner`), on the maze at resolution factors 1 to 6.
//!
//! `--quick` (CI): 5 runs of the figure, factors 1 and 2 with 2 runs each.
//!
//! `cargo run --release --example dyna_maze -- --out docs/figures`

use clap::Parser;
use somrl_examples::dyna_exp::{self, Method, SweepParams};
use somrl_examples::plot::{Series, line_chart};
use somrl_examples::{cli, stats::Summary};
use std::process::ExitCode;

/// Dyna-Q and prioritized sweeping on the Dyna maze (Sutton and Barto, Examples 8.1 and 8.4).
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Runs averaged in Figure 8.2 (--quick: 5).
    #[arg(long, default_value_t = 30)]
    runs: usize,
    /// Episodes of each run of Figure 8.2.
    #[arg(long, default_value_t = 50)]
    episodes: usize,
    /// Runs per method and resolution in Example 8.4 (--quick: 2).
    #[arg(long, default_value_t = 10)]
    sweep_runs: usize,
    /// The largest resolution factor of Example 8.4 (--quick: 2).
    #[arg(long, default_value_t = 6)]
    max_factor: usize,
    /// The step size of Example 8.4 (the book does not give it).
    #[arg(long, default_value_t = 0.5)]
    sweep_alpha: f64,
    /// Example 8.4's relaxed "optimal path": a greedy path of at most this times the shortest
    /// (reported beside the shortest path itself; the book does not say how near).
    #[arg(long, default_value_t = 1.2)]
    slack: f64,
}

/// log10, for the figure of Example 8.4 (its updates span four decades).
fn log10(x: f64) -> f64 {
    x.max(1.0).log10()
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let (runs, sweep_runs, max_factor) = if c.quick {
        (5, 2, 2)
    } else {
        (args.runs, args.sweep_runs, args.max_factor)
    };
    if runs < 2 || args.episodes < 2 || sweep_runs < 1 || max_factor < 1 {
        return Err(
            "need --runs >= 2, --episodes >= 2, --sweep-runs >= 1, --max-factor >= 1".into(),
        );
    }
    let dir = c.out_dir("dyna_maze")?;
    let plannings = [0usize, 5, 50];
    let bar = c.progress((runs * plannings.len()) as u64, "Figure 8.2");
    let curves = dyna_exp::figure_8_2(&plannings, runs, args.episodes, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    // The book plots from episode 2: the first is a random walk (about the same for every n,
    // since nothing is learned before the goal is first reached).
    let names: Vec<String> = curves
        .iter()
        .map(|k| format!("{} planning steps", k.planning))
        .collect();
    let series: Vec<Series<'_>> = curves
        .iter()
        .zip(&names)
        .map(|(k, name)| Series {
            name,
            points: k
                .per_episode
                .iter()
                .enumerate()
                .skip(1)
                .map(|(e, s)| ((e + 1) as f64, s.mean))
                .collect(),
            band: Some(
                k.per_episode
                    .iter()
                    .enumerate()
                    .skip(1)
                    .map(|(e, s)| ((e + 1) as f64, s.mean - s.ci95, s.mean + s.ci95))
                    .collect(),
            ),
        })
        .collect();
    let fig1 = dir.join("dyna_maze_steps.png");
    line_chart(
        &fig1,
        &format!("Dyna maze: steps per episode, mean of {runs} runs (band: 95% interval)"),
        "episode",
        "steps per episode",
        &series,
    )?;
    println!(
        "Figure 8.2 ({runs} runs, mean [95% interval] of the steps of an episode; the shortest path is 14):"
    );
    println!(
        "| planning steps | episode 1 | episode 2 | episode 3 | episode 5 | episode 10 | episode {} |",
        args.episodes
    );
    println!("|---|---|---|---|---|---|---|");
    for k in &curves {
        let at = |e: usize| k.per_episode[(e - 1).min(k.per_episode.len() - 1)].mean_ci(1);
        println!(
            "| {} | {} | {} | {} | {} | {} | {} |",
            k.planning,
            at(1),
            at(2),
            at(3),
            at(5),
            at(10),
            at(args.episodes)
        );
    }
    println!("figure: {}", fig1.display());
    println!("\nRuns whose greedy policy takes a shortest path (14 steps) after episode k:");
    println!(
        "| planning steps | k = 1 | 2 | 3 | 5 | 10 | 20 | {} |",
        args.episodes
    );
    println!("|---|---|---|---|---|---|---|---|");
    for k in &curves {
        let at = |e: usize| {
            let f = k.greedy_shortest[(e - 1).min(k.greedy_shortest.len() - 1)];
            format!("{:.0}%", 100.0 * f)
        };
        println!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            k.planning,
            at(1),
            at(2),
            at(3),
            at(5),
            at(10),
            at(20),
            at(args.episodes)
        );
    }

    let params = SweepParams {
        planning: 5,
        alpha: args.sweep_alpha,
        theta: 1e-4,
        max_real_steps: 2_000_000,
        slack: args.slack,
    };
    let factors: Vec<usize> = (1..=max_factor).collect();
    let bar = c.progress((factors.len() * 2 * sweep_runs) as u64, "Example 8.4");
    let points = dyna_exp::example_8_4(&factors, sweep_runs, params, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    println!(
        "\nExample 8.4 ({sweep_runs} runs, n = {}, alpha = {}, theta = {}: updates of Q until the greedy path is a shortest one, and at most {} x the shortest; mean [95% interval] over the runs that found it within {} real steps, and how many did not):",
        params.planning, params.alpha, params.theta, params.slack, params.max_real_steps
    );
    println!(
        "| states | Dyna-Q, shortest | PS, shortest | Dyna-Q, <= {0} x | PS, <= {0} x |",
        params.slack
    );
    println!("|---|---|---|---|---|");
    let point = |m: Method, f: usize| points.iter().find(|p| p.method == m && p.factor == f);
    let text = |s: Option<&Summary>, missing: usize| {
        let s = s.map_or("-".to_string(), |s| s.mean_ci(0));
        if missing > 0 {
            format!("{s} ({missing} not found)")
        } else {
            s
        }
    };
    for &f in &factors {
        let (Some(d), Some(p)) = (
            point(Method::DynaQ, f),
            point(Method::PrioritizedSweeping, f),
        ) else {
            continue;
        };
        println!(
            "| {} | {} | {} | {} | {} |",
            d.states,
            text(d.shortest.as_ref(), d.shortest_missing),
            text(p.shortest.as_ref(), p.shortest_missing),
            text(d.near.as_ref(), d.near_missing),
            text(p.near.as_ref(), p.near_missing),
        );
    }
    type Pick = fn(&dyna_exp::SweepPoint) -> Option<&Summary>;
    type Band = Vec<(f64, f64, f64)>;
    let line = |m: Method, pick: Pick| -> (Vec<(f64, f64)>, Band) {
        let pts: Vec<_> = points
            .iter()
            .filter(|p| p.method == m)
            .filter_map(|p| pick(p).map(|s| (p.states as f64, s)))
            .collect();
        (
            pts.iter().map(|(x, s)| (*x, log10(s.mean))).collect(),
            pts.iter()
                .map(|(x, s)| {
                    let ci = if s.ci95.is_finite() { s.ci95 } else { 0.0 };
                    (*x, log10(s.mean - ci), log10(s.mean + ci))
                })
                .collect(),
        )
    };
    let names = [
        "Dyna-Q, shortest path".to_string(),
        "prioritized sweeping, shortest path".to_string(),
        format!("Dyna-Q, <= {} x shortest", params.slack),
        format!("prioritized sweeping, <= {} x shortest", params.slack),
    ];
    let picks: [(Method, Pick); 4] = [
        (Method::DynaQ, |p| p.shortest.as_ref()),
        (Method::PrioritizedSweeping, |p| p.shortest.as_ref()),
        (Method::DynaQ, |p| p.near.as_ref()),
        (Method::PrioritizedSweeping, |p| p.near.as_ref()),
    ];
    let series: Vec<Series<'_>> = picks
        .iter()
        .zip(&names)
        .map(|((m, pick), name)| {
            let (points, band) = line(*m, *pick);
            Series {
                name,
                points,
                band: Some(band),
            }
        })
        .collect();
    let fig2 = dir.join("dyna_maze_sweeping.png");
    line_chart(
        &fig2,
        &format!(
            "Updates until the path is found, mean of the runs that found it ({sweep_runs} runs)"
        ),
        "maze size (free cells)",
        "log10 updates of Q",
        &series,
    )?;
    println!("figure: {}", fig2.display());
    if let Some(path) = &c.json {
        cli::write_json(
            path,
            &serde_json::json!({
                "seed": c.seed, "figure_8_2": curves, "example_8_4": points, "example_8_4_params": params,
            }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::exit_code("dyna_maze", run(&Args::parse()))
}
