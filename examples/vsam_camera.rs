//! The VSAM paper end to end in simulation: camera images, the SOM of eq. 2-5, 600 random
//! actions into the state-action map, offline Q-learning (eq. 6), and the greedy policy driven
//! on the robot. Prints our numbers beside the paper's and draws Fig. 5, 6, 8, the coverage curve
//! and Table 1; with `--seeds N`, the spread over N seeds; with `--curve`, the exploration curve.
//!
//! `cargo run --release --example vsam_camera -- --help`

use clap::{Parser, ValueEnum};
use somrl_examples::{cli, figures, vsam_exp};
use std::process::ExitCode;
use vsam::ReplayReward;

/// How the SOM's training images are collected.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Images {
    /// An image every 10th action of one random walk (the reproduction's choice).
    Every10,
    /// An image after every action of one random walk (the collection before issue 16).
    Walk,
    /// Each image at an independent random pose.
    Poses,
}

/// The reward of each offline update.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Reward {
    /// The next node's reward slot (the paper's Table 1 and "r <- immediate reward in s'").
    NodeSlot,
    /// The mean reward of the recorded (s, a, s') transition (before issue 16).
    Transition,
}

/// The greedy policy's tie-break.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Ties {
    /// Uniformly at random among the best recorded actions (`vsam::RecordedGreedy`).
    Random,
    /// The lowest action index (before issue 16).
    Lowest,
}

/// The VSAM paper (Visual State-Action Map) reproduced in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// How the SOM's training images are collected.
    #[arg(long, value_enum, default_value_t = Images::Every10)]
    images: Images,
    /// The reward of each offline Q-learning update.
    #[arg(long, value_enum, default_value_t = Reward::NodeSlot)]
    reward: Reward,
    /// How the greedy policy breaks ties.
    #[arg(long, value_enum, default_value_t = Ties::Random)]
    ties: Ties,
    /// Exploration actions (paper: 600).
    #[arg(long, default_value_t = 600)]
    exploration: u64,
    /// Run seeds `--seed` .. `--seed` + N - 1 and print the mean and 95% interval of each
    /// measure (the figures are those of the first seed).
    #[arg(long, default_value_t = 1, value_name = "N")]
    seeds: u64,
    /// Also measure the exploration curve over the seeds (600, 1,200, 3,000, 6,000 exploration
    /// actions) and draw it.
    #[arg(long)]
    curve: bool,
    /// Also save the trained SOM, the state-action map and the Q-table as JSON in the output
    /// directory (written atomically), and check that they load back.
    #[arg(long)]
    save_models: bool,
}

/// The exploration lengths of the curve.
const CURVE: [u64; 4] = [600, 1_200, 3_000, 6_000];

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let base = if c.quick {
        vsam_exp::VsamSettings::quick()
    } else {
        vsam_exp::VsamSettings::paper()
    };
    let settings = vsam_exp::VsamSettings {
        image_collection: match args.images {
            Images::Every10 => vsam_exp::ImageCollection::Walk { every: 10 },
            Images::Walk => vsam_exp::ImageCollection::Walk { every: 1 },
            Images::Poses => vsam_exp::ImageCollection::RandomPoses,
        },
        reward: match args.reward {
            Reward::NodeSlot => ReplayReward::NodeSlot,
            Reward::Transition => ReplayReward::Transition,
        },
        ties: match args.ties {
            Ties::Random => vsam_exp::TieBreak::Random,
            Ties::Lowest => vsam_exp::TieBreak::Lowest,
        },
        exploration: args.exploration,
        ..base
    };
    if args.exploration == 0 || args.exploration > 1_000_000 {
        return Err(format!(
            "--exploration {}: expected 1 to 1,000,000 actions",
            args.exploration
        )
        .into());
    }
    if args.seeds == 0 || args.seeds > 1_000 {
        return Err(format!("--seeds {}: expected 1 to 1,000", args.seeds).into());
    }
    let last = c
        .seed
        .checked_add(args.seeds - 1)
        .ok_or("--seed + --seeds overflows u64")?;
    let seeds: Vec<u64> = (c.seed..=last).collect();
    let bar = c.progress(args.seeds, "VSAM");
    let (numbers, first) = vsam_exp::run_seeds(&settings, &seeds, |seed| {
        bar.set_message(format!("seed {seed}"));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let out = first.ok_or("no seed ran")?;
    let dir = c.out_dir("vsam")?;
    let mut files = figures::vsam(&out, &dir)?;
    println!(
        "VSAM paper, seed {}:\n\n{}",
        c.seed,
        vsam_exp::table(&out.numbers)
    );
    let label = format!("{}-{}", c.seed, last);
    let spread = vsam_exp::spread(&numbers)?;
    if args.seeds > 1 {
        println!("{}", vsam_exp::spread_table(&spread, &label)?);
        println!("{}", vsam_exp::coverage_table(&spread, &label)?);
    }
    let curve = if args.curve {
        let bar = c.progress((CURVE.len() * seeds.len()) as u64, "exploration curve");
        let curve = vsam_exp::exploration_curve(&settings, &seeds, &CURVE, |n, seed| {
            bar.set_message(format!("{n} actions, seed {seed}"));
            bar.inc(1);
        })?;
        bar.finish_and_clear();
        println!(
            "exploration curve, seeds {label}:\n\n{}",
            vsam_exp::curve_table(&curve)?
        );
        files.extend(figures::vsam_exploration(&curve, &dir)?);
        Some(curve)
    } else {
        None
    };
    println!(
        "Table 1 excerpt (first rows of seed {}; all in {}):",
        c.seed,
        dir.join("vsam_table1.md").display()
    );
    for line in out.table1.to_markdown().lines().take(8) {
        println!("{line}");
    }
    println!("\nfigures:");
    for f in &files {
        println!("  {}", f.display());
    }
    if args.save_models {
        let (som, map, table) = (
            dir.join("som.json"),
            dir.join("map.json"),
            dir.join("q_table.json"),
        );
        cli::save_model(&som, &out.som)?;
        cli::save_model(&map, &out.map)?;
        cli::save_model(&table, &out.table)?;
        let back: som_core::Som<f32> = cli::load_model(&som)?;
        let _: vsam::StateActionMap = cli::load_model(&map)?;
        let _: qlearn::QTable = cli::load_model(&table)?;
        assert_eq!(back.weights_flat(), out.som.weights_flat());
        println!(
            "models saved: {}, {}, {}",
            som.display(),
            map.display(),
            table.display()
        );
    }
    if let Some(path) = &c.json {
        let json = serde_json::json!({
            "settings": settings,
            "vsam": out.numbers,
            "seeds": seeds,
            "per_seed": numbers,
            "spread": spread,
            "exploration_curve": curve,
            "figures": files,
        });
        cli::write_json(path, &json)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("vsam_camera", run(&Args::parse()))
}
