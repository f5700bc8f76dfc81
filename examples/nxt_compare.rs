//! The NXT study's six controllers (Qa, Qb, QSOMa, QSOMb, QTa, QTb) on the simulated NXT robot,
//! 800 iterations each over many seeds: the paper's results table with ours beside it, 95%
//! confidence intervals, learning curves, and the codebooks that explain why the (a) variants fail.
//!
//! `cargo run --release --example nxt_compare -- --help`

use clap::{Parser, ValueEnum};
use robot_model::MotorEncoding;
use somrl_examples::nxt_exp::{self, Controller, NxtRow, NxtSettings};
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
    /// Motor speed at command 1, deg/s (the paper's full speed 900; before issue 16: 540).
    #[arg(long, default_value_t = robot_model::NXT_FULL_SPEED)]
    motor_speed: f64,
    /// The sonar's specular limit, degrees of incidence beyond which a ray returns no echo.
    #[arg(long, default_value_t = robot_model::NXT_SPECULAR_LIMIT_DEG, conflicts_with = "ideal_sonar")]
    specular_limit: f64,
    /// An ideal sonar that hears every surface at any angle (before issue 16).
    #[arg(long)]
    ideal_sonar: bool,
    /// How the (a) variants' SOM input encodes the motor speeds.
    #[arg(long, value_enum, default_value_t = Encoding::Magnitude)]
    encoding: Encoding,
    /// The course's size as a multiple of 240 x 180 cm (the boxes scaled with it).
    #[arg(long, default_value_t = 1.0)]
    arena_scale: f64,
    /// Also run every controller at specular limits of 20 to 60 degrees (the other settings as
    /// given) and draw nxt_specular_sweep.png.
    #[arg(long)]
    sweep: bool,
}

/// The specular limits of `--sweep`, degrees.
const SWEEP: [f64; 9] = [20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0];

/// The motor encodings (robot_model::MotorEncoding).
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Encoding {
    /// speed x 100/1800, in -50..50.
    Signed,
    /// |speed| x 100/1800, in 0..50.
    Magnitude,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let runs = if c.quick { 5 } else { args.runs };
    if runs < 2 || args.iterations == 0 {
        return Err("--runs must be at least 2 and --iterations at least 1".into());
    }
    if !(args.arena_scale.is_finite() && (0.5..=10.0).contains(&args.arena_scale)) {
        return Err("--arena-scale must be in [0.5, 10]".into());
    }
    let settings = NxtSettings {
        motor_speed: args.motor_speed,
        specular_limit_deg: (!args.ideal_sonar).then_some(args.specular_limit),
        encoding: match args.encoding {
            Encoding::Signed => MotorEncoding::Signed,
            Encoding::Magnitude => MotorEncoding::Magnitude,
        },
        arena_scale: args.arena_scale,
    };
    let bar = c.progress((runs * 6) as u64, "NXT controllers");
    let all = nxt_exp::run_all_with(&settings, runs, args.iterations, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    let rows: Vec<(Controller, NxtRow)> = all
        .iter()
        .map(|(k, rs)| (*k, NxtRow::of(rs, args.iterations)))
        .collect();
    println!(
        "NXT study, {runs} runs per controller, {} iterations, seeds {}..{}; {}\n",
        args.iterations,
        c.seed,
        c.seed.wrapping_add(runs as u64 - 1),
        nxt_exp::settings_line(&settings)
    );
    println!("{}", nxt_exp::table(&rows));
    let qa_qb = nxt_exp::qa_vs_qb(&all);
    if let Some(w) = &qa_qb {
        println!(
            "Qa against Qb (Welch's t-test over the runs): t = {:.2}, df = {:.1}, p = {:.3}",
            w.t, w.df, w.p
        );
    }
    let census = nxt_exp::sonar_census(&all);
    println!(
        "sonar readings: {} of {} at 230 cm or more, {} without echo (255)",
        census.at_least_230, census.readings, census.no_echo
    );
    let diagnosis = nxt_exp::diagnose(&all);
    println!(
        "\nfinal codebooks over the runs (mean lowest - mean highest weight):\n\n{}",
        nxt_exp::diagnosis_table(&diagnosis)
    );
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
    let mut files = figures::nxt(&all, &dir)?;
    if args.sweep {
        let mut sweep = Vec::new();
        println!(
            "specular sweep (means over the runs):\n\n| limit | Qa | Qb | QSOMa | QSOMb | QTa | QTb | Qa vs Qb p |\n|---|---|---|---|---|---|---|---|"
        );
        for deg in SWEEP {
            let s = NxtSettings {
                specular_limit_deg: Some(deg),
                ..settings
            };
            let runs_at = nxt_exp::run_all_with(&s, runs, args.iterations, c.seed, || {})?;
            let rows_at: Vec<(Controller, NxtRow)> = runs_at
                .iter()
                .map(|(k, rs)| (*k, NxtRow::of(rs, args.iterations)))
                .collect();
            let cells: Vec<String> = rows_at
                .iter()
                .map(|(_, r)| format!("{:.1} +- {:.1}", r.totals.mean, r.totals.ci95))
                .collect();
            let p = nxt_exp::qa_vs_qb(&runs_at).map_or(f64::NAN, |w| w.p);
            println!("| {deg} | {} | {p:.2} |", cells.join(" | "));
            sweep.push((deg, rows_at));
        }
        println!();
        files.push(figures::nxt_sweep(
            &sweep,
            &dir.join("nxt_specular_sweep.png"),
        )?);
    }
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
                "settings": settings,
                "sonar_spread": {"QSOMa": a, "QSOMb": b},
                "qa_vs_qb_welch": qa_qb,
                "sonar_census": census,
                "codebooks": diagnosis.iter().map(|(k, d)| (k.name().to_string(), serde_json::json!(d))).collect::<serde_json::Map<_, _>>(),
                "figures": files,
            }),
        )?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("nxt_compare", run(&Args::parse()))
}
