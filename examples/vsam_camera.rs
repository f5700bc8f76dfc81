//! The VSAM paper end to end in simulation: camera images, the SOM of eq. 2-5, 600 random
//! actions into the state-action map, offline Q-learning (eq. 6), and the greedy policy driven
//! on the robot. Prints our numbers beside the paper's and draws Fig. 5, 6, 8, the coverage curve
//! and Table 1.
//!
//! `cargo run --release --example vsam_camera -- --help`

use clap::Parser;
use somrl_examples::{cli, figures, vsam_exp};
use std::process::ExitCode;

/// The VSAM paper (Visual State-Action Map) reproduced in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Also save the trained SOM, the state-action map and the Q-table as JSON in the output
    /// directory (written atomically), and check that they load back.
    #[arg(long)]
    save_models: bool,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let settings = if c.quick {
        vsam_exp::VsamSettings::quick()
    } else {
        vsam_exp::VsamSettings::paper()
    };
    let bar = c.progress(5, "VSAM");
    let out = vsam_exp::run_vsam(&settings, c.seed, |stage| {
        bar.set_message(stage.to_string());
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    let dir = c.out_dir("vsam")?;
    let files = figures::vsam(&out, &dir)?;
    println!(
        "VSAM paper, seed {}:\n\n{}",
        c.seed,
        vsam_exp::table(&out.numbers)
    );
    println!(
        "Table 1 excerpt (first rows; all in {}):",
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
            "figures": files,
        });
        cli::write_json(path, &json)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("vsam_camera", run(&Args::parse()))
}
