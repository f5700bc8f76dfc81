//! All three papers at their default settings, one side-by-side summary: the README's main job.
//!
//! `cargo run --release --example reproduce -- --json r.json`
//!
//! `--open-questions` runs the NXT study's open questions instead, the two agents beyond it
//! among them (docs/reproductions/nxt-open-questions.md).

use clap::Parser;
use somrl_examples::nxt_exp::{self, Controller, NxtRow};
use somrl_examples::{cli, figures, ko_exp, vsam_exp};
use std::process::ExitCode;

/// Reproduces the VSAM paper, the NXT study and Ko et al. in simulation.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: cli::Common,
    /// Also run the VSAM exploration curve (600 to 6,000 exploration actions over the seeds,
    /// about 40 more runs: 15-20 s); `vsam_camera --seeds 10 --curve` runs it alone.
    #[arg(long)]
    vsam_curve: bool,
    /// Run the NXT study's open questions instead of the three papers: why motor speeds
    /// pollute QSOMa's map and why QTa is poor, how the approach scales with 1, 3 and 5
    /// sonars, Touzet's goal-directed agent and Smith's continuous actions
    /// (docs/reproductions/nxt-open-questions.md; 30 runs per cell, about half a minute in
    /// release; with --quick 3 runs per cell).
    #[arg(long)]
    open_questions: bool,
}

/// The NXT study's open questions: the tables on standard output, the figures under
/// `--out` (or target/somrl-out/nxt-open), the numbers in `--json`.
fn open_questions(c: &cli::Common) -> Result<(), Box<dyn std::error::Error>> {
    use somrl_examples::nxt_open;
    let start = std::time::Instant::now();
    let runs = nxt_open::study_runs(c.quick);
    let bar = c.progress(nxt_open::study_size(runs) as u64, "NXT open questions");
    let study = nxt_open::study(runs, 800, c.seed, &mut || bar.inc(1))?;
    bar.finish_and_clear();
    let dir = c.out_dir("nxt-open")?;
    let files = figures::nxt_open(&study, &dir)?;
    println!(
        "The NXT study's open questions ({runs} runs per cell, seeds {}..{}, 800 iterations, {:.1} s; {})\n",
        c.seed,
        c.seed.wrapping_add(runs as u64 - 1),
        start.elapsed().as_secs_f64(),
        nxt_exp::settings_line(&nxt_exp::NxtSettings::paper())
    );
    println!(
        "Pollution: total reward by motor weight\n\n{}",
        nxt_open::pollution_table(&study)
    );
    println!(
        "Pollution: the map at the last probe (iteration 800; over its last 100 inputs)\n\n{}",
        nxt_open::mechanism_table(&study)
    );
    println!(
        "Pollution: correlation over runs of the total reward with each measure\n\n{}",
        nxt_open::correlation_table(&study)
    );
    println!(
        "Scalability: sonars fanned {} degrees apart\n\n{}",
        nxt_open::FAN_SPACING_DEG,
        nxt_open::scaling_table(&study)
    );
    println!("figures:");
    for f in &files {
        println!("  {}", f.display());
    }
    // The two agents beyond the study (Touzet's goal-directed agent, Smith's action map), with
    // as many runs per row and the study's 800 iterations.
    println!("\nTouzet's goal-directed agent and Smith's continuous actions\n");
    let agents = somrl_examples::nxt_agents::study(c, runs, 800)?;
    if let Some(path) = &c.json {
        let mut v = nxt_open::json(&study);
        v["figures"] = serde_json::json!(files);
        v["agents"] = agents;
        cli::write_json(path, &v)?;
    }
    Ok(())
}

fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let c = &args.common;
    if args.open_questions {
        return open_questions(c);
    }
    let start = std::time::Instant::now();
    let runs = if c.quick { 5 } else { 30 };
    // VSAM over ten seeds (three with --quick), from --seed on; the figures are the first seed's.
    let vsam_seeds: Vec<u64> = (0..if c.quick { 3 } else { 10 })
        .map(|i| c.seed.wrapping_add(i))
        .collect();
    let curve_runs = if args.vsam_curve { VSAM_CURVE.len() } else { 0 };
    let bar = c.progress(
        (vsam_seeds.len() * (1 + curve_runs) + runs * 6 + ko_exp::study_runs(c.quick)) as u64,
        "reproducing",
    );
    let settings = if c.quick {
        vsam_exp::VsamSettings::quick()
    } else {
        vsam_exp::VsamSettings::paper()
    };
    let (vsam_numbers, vsam) = vsam_exp::run_seeds(&settings, &vsam_seeds, |seed| {
        bar.set_message(format!("VSAM: seed {seed}"));
        bar.inc(1);
    })?;
    let vsam = vsam.ok_or("no VSAM seed ran")?;
    let vsam_spread = vsam_exp::spread(&vsam_numbers)?;
    let vsam_curve = vsam_exp::exploration_curve(
        &settings,
        &vsam_seeds,
        &VSAM_CURVE[..curve_runs],
        |n, seed| {
            bar.set_message(format!("VSAM: {n} actions, seed {seed}"));
            bar.inc(1);
        },
    )?;
    bar.set_message("NXT controllers");
    let nxt = nxt_exp::run_all(runs, 800, c.seed, || bar.inc(1))?;
    bar.set_message("Ko et al.");
    let ko = ko_exp::study(c.quick, c.seed, || bar.inc(1))?;
    bar.finish_and_clear();
    let root = c.out_dir("reproduce")?;
    let vsam_dir = root.join("vsam").tap_create()?;
    let mut files = figures::vsam(&vsam, &vsam_dir)?;
    if !vsam_curve.is_empty() {
        files.extend(figures::vsam_exploration(&vsam_curve, &vsam_dir)?);
    }
    files.extend(figures::nxt(&nxt, &root.join("nxt").tap_create()?)?);
    let ko_dir = root.join("ko").tap_create()?;
    for (p, out) in ko.protocols.iter().zip(&ko.outcomes) {
        files.extend(figures::ko(
            out,
            ko_exp::protocol_name(p.protocol),
            &ko_dir,
        )?);
    }
    files.extend(figures::ko_curve(&ko, &ko_dir)?);
    let rows: Vec<(Controller, NxtRow)> = nxt
        .iter()
        .map(|(k, rs)| (*k, NxtRow::of(rs, 800)))
        .collect();
    println!(
        "somrl: the three papers in simulation (seed {}, {:.1} s)\n",
        c.seed,
        start.elapsed().as_secs_f64()
    );
    let label = format!("{}-{}", vsam_seeds[0], vsam_seeds[vsam_seeds.len() - 1]);
    println!(
        "VSAM paper ({} seeds; 600 exploration actions)\n\n{}\n{}",
        vsam_seeds.len(),
        vsam_exp::spread_table(&vsam_spread, &label)?,
        vsam_exp::coverage_table(&vsam_spread, &label)?
    );
    if !vsam_curve.is_empty() {
        println!(
            "VSAM exploration curve, seeds {label}\n\n{}",
            vsam_exp::curve_table(&vsam_curve)?
        );
    }
    println!(
        "VSAM paper, seed {} (the figures)\n\n{}",
        c.seed,
        vsam_exp::table(&vsam.numbers)
    );
    let nxt_settings = nxt_exp::NxtSettings::paper();
    let qa_qb = nxt_exp::qa_vs_qb(&nxt);
    let census = nxt_exp::sonar_census(&nxt);
    let diagnosis = nxt_exp::diagnose(&nxt);
    println!(
        "NXT study ({runs} runs per controller, seeds {}..{}, 800 iterations; {})\n\n{}",
        c.seed,
        c.seed.wrapping_add(runs as u64 - 1),
        nxt_exp::settings_line(&nxt_settings),
        nxt_exp::table(&rows)
    );
    if let Some(w) = &qa_qb {
        println!(
            "Qa against Qb, Welch's t-test: t = {:.2}, df = {:.1}, p = {:.3}",
            w.t, w.df, w.p
        );
    }
    // The other findings' pairs, each test uncorrected for the others.
    let findings: Vec<_> = nxt_exp::FINDING_PAIRS
        .iter()
        .filter_map(|&(a, b)| nxt_exp::welch_between(&nxt, a, b).map(|w| (a, b, w)))
        .collect();
    for (a, b, w) in &findings {
        println!(
            "{} against {}, Welch's t-test: t = {:.2}, df = {:.1}, p = {:.4}",
            a.name(),
            b.name(),
            w.t,
            w.df,
            w.p
        );
    }
    println!(
        "sonar: {} of {} readings at 230 cm or more ({} without echo)\n\nfinal codebooks (mean lowest - mean highest weight over the runs):\n\n{}",
        census.at_least_230,
        census.readings,
        census.no_echo,
        nxt_exp::diagnosis_table(&diagnosis)
    );
    println!(
        "Ko et al. ({})\n\n{}\nprotocol curve\n\n{}",
        if c.quick { "quick" } else { "full" },
        ko_exp::table(&ko),
        ko_exp::curve_table(&ko)
    );
    println!("figures under {}", root.display());
    if let Some(path) = &c.json {
        let nxt_json: serde_json::Map<String, serde_json::Value> = rows
            .iter()
            .map(|(k, r)| {
                (
                    k.name().to_string(),
                    serde_json::json!({
                        "n": r.totals.n, "mean": r.totals.mean, "sd": r.totals.sd,
                        "median": r.totals.median, "min": r.totals.min, "max": r.totals.max,
                        "mean_per_iter": r.mean_per_iter, "ci95": r.totals.ci95,
                        "published_mean": k.published().mean,
                        "codebook": diagnosis.iter().find(|(c, _)| c == k).map(|(_, d)| d),
                    }),
                )
            })
            .collect();
        // The first six keys of "ko": exploring starts at --seed, as before the paper's
        // protocol was added (for readers of older files); the rest is the study.
        let k = ko
            .protocols
            .iter()
            .zip(&ko.outcomes)
            .find(|(p, _)| p.protocol == qlearn_svm::KoProtocol::ExploringStarts)
            .map(|(_, o)| ko_exp::KoNumbers::of(&o.result))
            .ok_or("the Ko study has no exploring-starts run")?;
        let mut ko_json = ko_exp::json(&ko);
        if let Some(obj) = ko_json.as_object_mut() {
            for (key, v) in [
                ("visited_agreement", k.visited_agreement),
                ("heldout_agreement", k.heldout_agreement),
                ("svm_success_rate", k.svm_success_rate),
                ("tabular_success_rate", k.tabular_success_rate),
                ("svm_mean_path", k.svm_mean_path),
                ("shortest_mean_path", k.shortest_mean_path),
            ] {
                obj.insert(key.into(), serde_json::json!(v));
            }
        }
        cli::write_json(
            path,
            &serde_json::json!({
                "vsam": vsam.numbers,
                "vsam_seeds": vsam_seeds,
                "vsam_per_seed": vsam_numbers,
                "vsam_spread": vsam_spread,
                "vsam_exploration_curve": vsam_curve,
                "nxt": nxt_json,
                "nxt_study": {
                    "seeds": [c.seed, c.seed.wrapping_add(runs as u64 - 1)],
                    "settings": nxt_settings,
                    "qa_vs_qb_welch": qa_qb,
                    "findings_welch": findings
                        .iter()
                        .map(|(a, b, w)| serde_json::json!({
                            "a": a.name(), "b": b.name(), "t": w.t, "df": w.df, "p": w.p,
                        }))
                        .collect::<Vec<_>>(),
                    "sonar_census": census,
                },
                "ko": ko_json,
                "figures": files,
            }),
        )?;
    }
    Ok(())
}

/// The exploration lengths of the VSAM exploration curve (the paper's 600, then more).
const VSAM_CURVE: [u64; 4] = [600, 1_200, 3_000, 6_000];

/// Creates a directory and hands it back.
trait TapCreate: Sized {
    fn tap_create(self) -> std::io::Result<Self>;
}

impl TapCreate for std::path::PathBuf {
    fn tap_create(self) -> std::io::Result<Self> {
        std::fs::create_dir_all(&self)?;
        Ok(self)
    }
}

fn main() -> ExitCode {
    somrl_examples::cli::exit_code("reproduce", run(&Args::parse()))
}
