//! Ko et al. in simulation: Q-learning over discovered states in the Ko world until the goal is
//! reached, the SVM generalization, and its measures; draws Fig. 4 (Q map), 5 (paths), 6 (the
//! SVMs' action preference everywhere) and 7 (sensor readings classified good or bad).
//! With `--study`, both protocols over seeds 1-10 and the protocol curve, as in `reproduce`.
//!
//! `cargo run --release --example ko_svm -- --help`

use clap::Parser;
use qlearn_svm::KoProtocol;
use somrl_examples::{cli, figures, ko_exp};
use std::process::ExitCode;

/// Where learning episodes start and when the SVMs are fitted.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Protocol {
    /// The paper's: episodes from the world's start, the SVMs after the first success.
    Paper,
    /// Random starts, 1,000 more episodes after the first success.
    ExploringStarts,
}

/// Ko, Oh, Jung and Heo (RL + SVM) reproduced in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// The protocol of a single run.
    #[arg(long, value_enum, default_value_t = Protocol::Paper)]
    protocol: Protocol,
    /// Run both protocols over seeds 1-10 (1-3 with --quick) and the protocol curve instead;
    /// the figures come from --seed.
    #[arg(long)]
    study: bool,
    /// Compare the model-selection criteria instead (label agreement, greedy agreement with and
    /// without visit weights, a rollout score) over seeds 1-10 (1-3 with --quick) of --protocol.
    #[arg(long)]
    selection: bool,
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    let dir = c.out_dir("ko")?;
    if args.study {
        let bar = c.progress(ko_exp::study_runs(c.quick) as u64, "Ko et al.");
        let study = ko_exp::study(c.quick, c.seed, || bar.inc(1))?;
        bar.finish_and_clear();
        println!(
            "Ko et al.\n\n{}\nprotocol curve\n\n{}",
            ko_exp::table(&study),
            ko_exp::curve_table(&study)
        );
        let mut files = Vec::new();
        for (p, out) in study.protocols.iter().zip(&study.outcomes) {
            files.extend(figures::ko(out, ko_exp::protocol_name(p.protocol), &dir)?);
        }
        files.extend(figures::ko_curve(&study, &dir)?);
        print_files(&files);
        if let Some(path) = &c.json {
            cli::write_json(
                path,
                &serde_json::json!({"ko": ko_exp::json(&study), "figures": files}),
            )?;
        }
        return Ok(());
    }
    let protocol = match args.protocol {
        Protocol::Paper => KoProtocol::Paper,
        Protocol::ExploringStarts => KoProtocol::ExploringStarts,
    };
    let exp = ko_exp::settings(protocol, c.quick)?;
    if args.selection {
        let seeds: Vec<u64> = (1..=if c.quick { 3 } else { 10 }).collect();
        let bar = c.progress(seeds.len() as u64, "Ko et al., model selection");
        let runs = ko_exp::selection(&exp, &seeds, || bar.inc(1))?;
        bar.finish_and_clear();
        println!(
            "Ko et al., {} protocol, model selection over C {:?} x gamma {:?}:\n\n{}",
            ko_exp::protocol_name(protocol),
            ko_exp::SELECTION_CS,
            ko_exp::SELECTION_GAMMAS,
            ko_exp::selection_table(&runs)
        );
        if let Some(path) = &c.json {
            cli::write_json(path, &serde_json::json!({ "ko_selection": runs }))?;
        }
        return Ok(());
    }
    let bar = c.progress(1, "Ko et al.");
    let out = ko_exp::run(&exp, c.seed)?;
    bar.finish_and_clear();
    let n = ko_exp::KoNumbers::of(&out.result);
    println!(
        "Ko et al., {} protocol, seed {}:\n\n{}",
        ko_exp::protocol_name(protocol),
        c.seed,
        ko_exp::run_table(&n)
    );
    let files = figures::ko(&out, ko_exp::protocol_name(protocol), &dir)?;
    print_files(&files);
    if let Some(path) = &c.json {
        cli::write_json(path, &serde_json::json!({"ko": n, "figures": files}))?;
    }
    Ok(())
}

fn print_files(files: &[std::path::PathBuf]) {
    println!("figures:");
    for f in files {
        println!("  {}", f.display());
    }
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("ko_svm", run(&Args::parse()))
}
