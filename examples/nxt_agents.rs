//! Beyond the NXT study (issue 21): Touzet's goal-directed agent (no reward, a goal input) and
//! Smith's continuous action map, in the study's NXT world, against the six controllers, scored
//! by the study's total reward over 800 iterations (mean and 95% interval over the seeds).
//!
//! `cargo run --release --example nxt_agents -- --help`

use clap::Parser;
use somrl_examples::nxt_agents::{self, ActionMapInit, Goal, SituationMap};
use somrl_examples::nxt_exp::{self, NxtSettings};
use somrl_examples::{cli, figures, plot};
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
    let start = std::time::Instant::now();
    let settings = NxtSettings::paper();
    let goals = [
        (SituationMap::Smith, Goal::FarAndFree),
        (SituationMap::Touzet, Goal::FarAndFree),
        (SituationMap::Smith, Goal::FarFreeForward),
        (SituationMap::Touzet, Goal::FarFreeForward),
    ];
    let inits = [
        (ActionMapInit::Three, 3.0),
        (ActionMapInit::Three, 0.5),
        (ActionMapInit::Nine, 3.0),
        (ActionMapInit::Nine, 0.5),
    ];
    let bar = c.progress(
        (runs * (6 + goals.len() + inits.len())) as u64,
        "NXT agents",
    );
    let six = nxt_exp::run_all_with(&settings, runs, iterations, c.seed, || bar.inc(1))?;
    let mut rows: Vec<(String, Vec<nxt_exp::NxtRun>)> = six
        .into_iter()
        .map(|(k, rs)| (k.name().to_string(), rs))
        .collect();
    for (map, goal) in goals {
        let rs = nxt_agents::runs_of(
            runs,
            c.seed,
            || bar.inc(1),
            |seed| nxt_agents::run_goal_directed(&settings, map, goal, iterations, seed),
        )?;
        rows.push((format!("{}, {}", map.name(), goal.name()), rs));
    }
    let mut speeds = Vec::new();
    for (init, radius) in inits {
        let name = format!("{}, radius {radius} lr", init.name());
        let rs = (0..runs as u64)
            .map(|i| {
                let r = nxt_agents::run_continuous(
                    &settings,
                    init,
                    radius,
                    iterations,
                    c.seed.wrapping_add(i),
                );
                bar.inc(1);
                r
            })
            .collect::<Result<Vec<_>, _>>()?;
        let n = rs.len() as f64;
        speeds.push((
            name.clone(),
            rs.iter().map(|r| r.mean_forward).sum::<f64>() / n,
            rs.iter().map(|r| r.both_forward).sum::<f64>() / n,
            rs.iter()
                .map(|r| r.run.codebook.as_deref().map_or(0.0, nxt_agents::spread))
                .sum::<f64>()
                / n,
        ));
        rows.push((name, rs.into_iter().map(|r| r.run).collect()));
    }
    bar.finish_and_clear();
    println!(
        "NXT world, {runs} runs per controller, {iterations} iterations, seeds {}..{}; {} ({:.1} s)\n",
        c.seed,
        c.seed.wrapping_add(runs as u64 - 1),
        nxt_exp::settings_line(&settings),
        start.elapsed().as_secs_f64()
    );
    println!("{}", nxt_agents::table(&rows, iterations));
    let totals = |name: &str| -> Vec<f64> {
        rows.iter()
            .find(|(n, _)| n == name)
            .map(|(_, rs)| rs.iter().map(|r| r.total).collect())
            .unwrap_or_default()
    };
    let mut welch = Vec::new();
    for (a, b) in goals
        .iter()
        .flat_map(|(m, g)| {
            let name = format!("{}, {}", m.name(), g.name());
            let same_map = match m {
                SituationMap::Smith => "QSOMb",
                SituationMap::Touzet => "QTb",
            };
            [(name.clone(), same_map), (name, "Qa")]
        })
        .chain(speeds.iter().map(|(n, ..)| (n.clone(), "QSOMb")))
    {
        let a = a.as_str();
        if let Some(w) = somrl_examples::stats::welch(&totals(a), &totals(b)) {
            println!(
                "{a} against {b}, Welch's t-test: t = {:.2}, df = {:.1}, p = {:.4}",
                w.t, w.df, w.p
            );
            welch.push(serde_json::json!({"a": a, "b": b, "t": w.t, "df": w.df, "p": w.p}));
        }
    }
    // What the rewards say about the behaviour: 1.0 only driving forward with the sonar beyond
    // 20 cm, 0.5 only otherwise (turning, backing) beyond 20 cm, 0 only on a bump.
    println!(
        "\niterations by reward (fractions of all iterations of all runs):\n\n| | 1.0 (forward, clear) | 0.5 (not forward, clear) | 0 (bumper pressed) | other (within 20 cm) |\n|---|---|---|---|---|"
    );
    let mut by_reward = Vec::new();
    for (name, rs) in &rows {
        let all: Vec<f64> = rs.iter().flat_map(|r| r.rewards.iter().copied()).collect();
        let n = all.len().max(1) as f64;
        let frac = |v: f64| all.iter().filter(|&&r| r == v).count() as f64 / n;
        let (one, half, zero) = (frac(1.0), frac(0.5), frac(0.0));
        println!(
            "| {name} | {one:.3} | {half:.3} | {zero:.3} | {:.3} |",
            1.0 - one - half - zero
        );
        by_reward.push(serde_json::json!({"name": name, "one": one, "half": half, "zero": zero}));
    }
    println!("\nSmith's agents' commands (means over the runs of the per-run means):\n");
    println!(
        "| | mean (left + right) / 2, of full speed | iterations with both motors forward | final action units' spread |\n|---|---|---|---|"
    );
    for (name, fwd, both, spread) in &speeds {
        println!("| {name} | {fwd:.3} | {both:.3} | {spread:.3} |");
    }
    let dir = c.out_dir("nxt_agents")?;
    let curves = |pick: &dyn Fn(&str) -> bool| -> Vec<plot::Series<'_>> {
        rows.iter()
            .filter(|(n, _)| pick(n))
            .map(|(n, rs)| figures::reward_curve(n, rs))
            .collect()
    };
    let mut files = Vec::new();
    for (file, pick) in [
        (
            "nxt_goal_directed_curves.png",
            &(|n: &str| n == "QSOMb" || n == "QTb" || n.starts_with("Goal-directed"))
                as &dyn Fn(&str) -> bool,
        ),
        (
            "nxt_action_map_curves.png",
            &(|n: &str| n == "QSOMb" || n.starts_with("Smith")) as &dyn Fn(&str) -> bool,
        ),
    ] {
        let p = dir.join(file);
        plot::line_chart(
            &p,
            "Reward per iteration (mean and one s.d. over runs, 25-iteration window)",
            "iteration",
            "reward per iteration",
            &curves(pick),
        )?;
        files.push(p);
    }
    println!("\nfigures:");
    for f in &files {
        println!("  {}", f.display());
    }
    if let Some(path) = &c.json {
        let json: serde_json::Map<String, serde_json::Value> = rows
            .iter()
            .map(|(name, rs)| {
                let totals: Vec<f64> = rs.iter().map(|r| r.total).collect();
                (
                    name.clone(),
                    serde_json::json!({
                        "summary": nxt_exp::NxtRow::of(rs, iterations),
                        "totals": totals,
                    }),
                )
            })
            .collect();
        cli::write_json(
            path,
            &serde_json::json!({
                "runs": runs, "iterations": iterations, "seed": c.seed,
                "settings": settings, "rows": json, "welch": welch, "figures": files, "by_reward": by_reward,
                "smith_commands": speeds.iter().map(|(n, f, b, sp)| serde_json::json!({"name": n, "mean_forward": f, "both_forward": b, "action_spread": sp})).collect::<Vec<_>>(),
            }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::exit_code("nxt_agents", run(&Args::parse()))
}
