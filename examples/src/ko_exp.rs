//! Ko et al. in the Ko world: the qlearn-svm experiment under both protocols, over seeds, plus
//! what its figures need.

use crate::stats::Summary;
use qlearn_svm::{KoExperiment, KoProtocol, KoResult, run_ko, run_ko_checkpoints};
use rand::{RngExt, SeedableRng};
use robot_model::{KoConfig, KoWorld, Pose};
use serde::Serialize;
use somrl_traits::{ActionValues, Environment};

/// The protocols, the paper's first.
pub const PROTOCOLS: [KoProtocol; 2] = [KoProtocol::Paper, KoProtocol::ExploringStarts];

/// The protocol curve's points: episodes run after the first that reached the goal before the
/// SVMs are fitted (0 is the paper's protocol, 1,000 the exploring starts' default).
pub const CURVE_AFTER_GOAL: [u64; 6] = [0, 10, 30, 100, 300, 1_000];

/// The quick curve's points.
pub const QUICK_CURVE_AFTER_GOAL: [u64; 3] = [0, 30, 150];

/// The protocol's name in tables and the JSON.
pub fn protocol_name(p: KoProtocol) -> &'static str {
    match p {
        KoProtocol::Paper => "paper",
        KoProtocol::ExploringStarts => "exploring_starts",
    }
}

/// One run's outcome: the measures and what the figures need.
pub struct KoOutcome {
    /// The measures and models.
    pub result: KoResult,
    /// The SVM policy's path from the world's start.
    pub svm_path: Vec<Pose>,
    /// The tabular policy's path from the same start.
    pub tabular_path: Vec<Pose>,
    /// Sensor readings at random poses (IR right, front, left, temperature, touch) and whether
    /// the classifier calls them good.
    pub readings: Vec<(Vec<f64>, bool)>,
}

/// One run's numbers, for the tables and the JSON (the fields of [`KoResult`] of the same
/// names; `None` where a measure has no cases, e.g. no unvisited cells).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct KoNumbers {
    /// Agreement with the greedy Q actions on visited states.
    pub visited_agreement: f64,
    /// The same on held-out states (5-fold cross-validation).
    pub heldout_agreement: f64,
    /// Success rate of the SVM policy from random continuous starts.
    pub svm_success_rate: f64,
    /// Success rate of the tabular greedy policy from the same starts.
    pub tabular_success_rate: f64,
    /// Mean path of the SVM policy's successes, steps (NaN, `null` in JSON, if none).
    pub svm_mean_path: f64,
    /// Mean shortest path from the same starts, steps.
    pub shortest_mean_path: f64,
    /// Mean path of the tabular policy's successes, steps (NaN, `null` in JSON, if none).
    pub tabular_mean_path: f64,
    /// States discovered.
    pub states: usize,
    /// The episode that first reached the goal.
    pub first_goal_episode: u64,
    /// Learning episodes in all.
    pub episodes: u64,
    /// The sensor classifier's accuracy on its training readings.
    pub classifier_accuracy: f64,
    /// Whether the SVM policy reaches the goal from the world's start.
    pub start_svm_success: bool,
    /// Whether the tabular policy reaches the goal from the world's start.
    pub start_tabular_success: bool,
    /// Free cells (the body fits at the centre, outside the goal).
    pub free_cells: usize,
    /// Free cells never visited while learning.
    pub unvisited_cells: usize,
    /// Success of the SVM policy from the centres of the visited free cells.
    pub visited_cell_success_rate: Option<f64>,
    /// Success of the SVM policy from the centres of the unvisited free cells.
    pub unvisited_cell_success_rate: Option<f64>,
    /// The SVMs' action at a visited free cell's centre is optimal.
    pub visited_optimal_agreement: Option<f64>,
    /// The same at the unvisited free cells.
    pub unvisited_optimal_agreement: Option<f64>,
    /// The table's greedy action at a visited free cell is optimal.
    pub tabular_optimal_agreement: Option<f64>,
}

impl KoNumbers {
    /// The numbers of a result.
    pub fn of(r: &KoResult) -> Self {
        Self {
            visited_agreement: r.visited_agreement,
            heldout_agreement: r.heldout_agreement,
            svm_success_rate: r.svm_success_rate,
            tabular_success_rate: r.tabular_success_rate,
            svm_mean_path: r.svm_mean_path,
            shortest_mean_path: r.shortest_mean_path,
            tabular_mean_path: r.tabular_mean_path,
            states: r.cells.len(),
            first_goal_episode: r.first_goal_episode,
            episodes: r.episodes,
            classifier_accuracy: r.classifier_accuracy,
            start_svm_success: r.start_svm_steps.is_some(),
            start_tabular_success: r.start_tabular_steps.is_some(),
            free_cells: r.free_cells,
            unvisited_cells: r.unvisited_cells,
            visited_cell_success_rate: r.visited_cell_success_rate,
            unvisited_cell_success_rate: r.unvisited_cell_success_rate,
            visited_optimal_agreement: r.visited_optimal_agreement,
            unvisited_optimal_agreement: r.unvisited_optimal_agreement,
            tabular_optimal_agreement: r.tabular_optimal_agreement,
        }
    }

    /// The summarized measures: name, value (`None` where it has no cases).
    fn measures(&self) -> [(&'static str, Option<f64>); 15] {
        let finite = |v: f64| v.is_finite().then_some(v);
        [
            ("states", Some(self.states as f64)),
            ("first_goal_episode", Some(self.first_goal_episode as f64)),
            ("visited_agreement", Some(self.visited_agreement)),
            ("heldout_agreement", Some(self.heldout_agreement)),
            ("svm_success_rate", Some(self.svm_success_rate)),
            ("tabular_success_rate", Some(self.tabular_success_rate)),
            (
                "start_svm_success",
                Some(f64::from(u8::from(self.start_svm_success))),
            ),
            ("svm_mean_path", finite(self.svm_mean_path)),
            ("shortest_mean_path", finite(self.shortest_mean_path)),
            ("unvisited_cells", Some(self.unvisited_cells as f64)),
            (
                "unvisited_cell_success_rate",
                self.unvisited_cell_success_rate,
            ),
            (
                "unvisited_optimal_agreement",
                self.unvisited_optimal_agreement,
            ),
            ("visited_cell_success_rate", self.visited_cell_success_rate),
            ("visited_optimal_agreement", self.visited_optimal_agreement),
            ("tabular_optimal_agreement", self.tabular_optimal_agreement),
        ]
    }
}

/// Summaries over seeds of each measure of [`KoNumbers`] that had cases (name, summary).
pub fn summarize(runs: &[KoNumbers]) -> Vec<(&'static str, Summary)> {
    let Some(first) = runs.first() else {
        return Vec::new();
    };
    (0..first.measures().len())
        .filter_map(|i| {
            let values: Vec<f64> = runs.iter().filter_map(|n| n.measures()[i].1).collect();
            (!values.is_empty()).then(|| (first.measures()[i].0, Summary::of(&values)))
        })
        .collect()
}

/// The experiment's settings under `protocol`: the paper's, or fewer start poses and episodes
/// with `quick`.
pub fn settings(
    protocol: KoProtocol,
    quick: bool,
) -> Result<KoExperiment, Box<dyn std::error::Error>> {
    let mut exp = KoExperiment::with_protocol(protocol)?;
    if quick {
        exp.starts = 30;
        exp.episodes_after_goal = exp.episodes_after_goal.min(150);
    }
    Ok(exp)
}

/// Runs one protocol at one seed, with what the figures need.
pub fn run(exp: &KoExperiment, seed: u64) -> Result<KoOutcome, Box<dyn std::error::Error>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let result = run_ko(exp, &mut rng)?;
    outcome(exp, result, seed)
}

/// What the figures need of a result: the paths from the world's start and 400 sensor readings
/// at random poses (drawn from `seed`).
pub fn outcome(
    exp: &KoExperiment,
    result: KoResult,
    seed: u64,
) -> Result<KoOutcome, Box<dyn std::error::Error>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let cfg: &KoConfig = &exp.world;
    let mut world = KoWorld::new(cfg.clone())?;
    let mut quiet = rand::rngs::StdRng::seed_from_u64(0);
    let mut path = |svm: bool| -> Result<Vec<Pose>, Box<dyn std::error::Error>> {
        let mut obs = world.reset_at(cfg.start)?;
        let mut poses = vec![obs.pose];
        for _ in 0..exp.max_steps {
            let a = if svm {
                let f = qlearn_svm::ko::features(cfg, obs.pose.x(), obs.pose.y());
                result.generalizer.greedy(f.as_slice())?
            } else {
                let Some(s) = result.cells.iter().position(|c| *c == obs.cell) else {
                    break;
                };
                result.table.greedy(&somrl_traits::StateId::new(s))?
            };
            let step = world.step(a, &mut quiet)?;
            poses.push(step.observation.pose);
            if step.terminated {
                break;
            }
            obs = step.observation;
        }
        Ok(poses)
    };
    let svm_path = path(true)?;
    let tabular_path = path(false)?;
    let mut readings = Vec::new();
    while readings.len() < 400 {
        let (x, y) = (
            rng.random::<f64>() * cfg.arena.width(),
            rng.random::<f64>() * cfg.arena.height(),
        );
        let pose = Pose::new(x, y, rng.random::<f64>() * std::f64::consts::TAU)?;
        let Ok(o) = world.reset_at(pose) else {
            continue;
        };
        let r = vec![
            o.ir[0],
            o.ir[1],
            o.ir[2],
            o.temperature,
            f64::from(u8::from(o.touch)),
        ];
        let good = result.classifier.is_good(&r)?;
        readings.push((r, good));
    }
    Ok(KoOutcome {
        result,
        svm_path,
        tabular_path,
        readings,
    })
}

/// One protocol over seeds: the numbers at each point of the curve, per seed.
pub struct ProtocolRuns {
    /// The protocol.
    pub protocol: KoProtocol,
    /// Episodes after the first success at each curve point.
    pub after_goal: Vec<u64>,
    /// `numbers[i][j]`: curve point `i`, seed `j`.
    pub numbers: Vec<Vec<KoNumbers>>,
    /// The headline curve point (the protocol's `episodes_after_goal`).
    pub headline: usize,
}

impl ProtocolRuns {
    /// The headline numbers, per seed.
    pub fn headline(&self) -> &[KoNumbers] {
        &self.numbers[self.headline]
    }
}

/// The Ko study: both protocols over `seeds`, each measured along the curve; and the full
/// outcome of each protocol at `figure_seed` (which must be one of `seeds`) for the figures.
pub struct KoStudy {
    /// The seeds.
    pub seeds: Vec<u64>,
    /// Per protocol, the paper's first.
    pub protocols: Vec<ProtocolRuns>,
    /// Per protocol, the outcome at the figure seed.
    pub outcomes: Vec<KoOutcome>,
    /// The figure seed.
    pub figure_seed: u64,
}

/// Runs the study: seeds 1-10 (1-3 with `quick`), both protocols, the curve points of
/// [`CURVE_AFTER_GOAL`] ([`QUICK_CURVE_AFTER_GOAL`] with `quick`). Each point is what
/// [`run`] gives with that `episodes_after_goal` (one learning run per seed and protocol,
/// measured at each point: [`run_ko_checkpoints`]). `progress` is called after each run.
pub fn study(
    quick: bool,
    figure_seed: u64,
    mut progress: impl FnMut(),
) -> Result<KoStudy, Box<dyn std::error::Error>> {
    let seeds: Vec<u64> = if quick {
        (1..=3).collect()
    } else {
        (1..=10).collect()
    };
    let curve: &[u64] = if quick {
        &QUICK_CURVE_AFTER_GOAL
    } else {
        &CURVE_AFTER_GOAL
    };
    let (mut protocols, mut outcomes) = (Vec::new(), Vec::new());
    for p in PROTOCOLS {
        let exp = settings(p, quick)?;
        let mut points = curve.to_vec();
        if !points.contains(&exp.episodes_after_goal) {
            points.push(exp.episodes_after_goal);
        }
        let headline = points
            .iter()
            .position(|k| *k == exp.episodes_after_goal)
            .unwrap_or(0);
        let mut numbers = vec![Vec::new(); points.len()];
        for &seed in &seeds {
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            let results = run_ko_checkpoints(&exp, &points, &mut rng)?;
            for (i, r) in results.into_iter().enumerate() {
                numbers[i].push(KoNumbers::of(&r));
                if seed == figure_seed && i == headline {
                    outcomes.push(outcome(&exp, r, seed)?);
                }
            }
            progress();
        }
        if outcomes.len() < protocols.len() + 1 {
            outcomes.push(run(&exp, figure_seed)?);
        }
        protocols.push(ProtocolRuns {
            protocol: p,
            after_goal: points,
            numbers,
            headline,
        });
    }
    Ok(KoStudy {
        seeds,
        protocols,
        outcomes,
        figure_seed,
    })
}

/// Runs in all of [`study`] (for a progress bar).
pub fn study_runs(quick: bool) -> usize {
    PROTOCOLS.len() * if quick { 3 } else { 10 }
}

/// `mean [lo, hi]` of a summary (95% interval of the mean, Student's t), times `scale`, with
/// `digits`; with `scale` 100 (a percentage) the interval is clipped to [0, 100].
fn interval(s: &Summary, scale: f64, digits: usize) -> String {
    if s.n < 2 {
        return format!("{:.digits$} (n = 1)", scale * s.mean);
    }
    let (mut lo, mut hi) = (scale * (s.mean - s.ci95), scale * (s.mean + s.ci95));
    if scale == 100.0 {
        (lo, hi) = (lo.max(0.0), hi.min(100.0));
    }
    format!("{:.digits$} [{lo:.digits$}, {hi:.digits$}]", scale * s.mean)
}

/// The headline table: per protocol (the paper's first), mean and 95% interval over the seeds.
pub fn table(study: &KoStudy) -> String {
    let rows: [(&str, &str, f64, usize); 15] = [
        ("states", "states discovered", 1.0, 1),
        (
            "first_goal_episode",
            "first episode to reach the goal",
            1.0,
            1,
        ),
        (
            "unvisited_cells",
            "free cells never visited (of free)",
            1.0,
            1,
        ),
        (
            "visited_agreement",
            "SVM agrees with greedy Q, visited states (%)",
            100.0,
            1,
        ),
        (
            "heldout_agreement",
            "SVM agrees with greedy Q, held-out states, 5-fold CV (%)",
            100.0,
            1,
        ),
        (
            "svm_success_rate",
            "success from random continuous starts: SVM policy (%)",
            100.0,
            1,
        ),
        (
            "tabular_success_rate",
            "success from random continuous starts: tabular policy (%)",
            100.0,
            1,
        ),
        (
            "start_svm_success",
            "SVM policy reaches the goal from the world's start (%)",
            100.0,
            0,
        ),
        (
            "svm_mean_path",
            "mean path of the SVM's successes (steps)",
            1.0,
            1,
        ),
        (
            "shortest_mean_path",
            "mean shortest path from the same starts (steps)",
            1.0,
            1,
        ),
        (
            "unvisited_cell_success_rate",
            "success from unvisited cells' centres: SVM (%)",
            100.0,
            1,
        ),
        (
            "unvisited_optimal_agreement",
            "SVM action optimal, unvisited cells (%)",
            100.0,
            1,
        ),
        (
            "visited_cell_success_rate",
            "success from visited cells' centres: SVM (%)",
            100.0,
            1,
        ),
        (
            "visited_optimal_agreement",
            "SVM action optimal, visited cells (%)",
            100.0,
            1,
        ),
        (
            "tabular_optimal_agreement",
            "greedy Q action optimal, visited cells (%)",
            100.0,
            1,
        ),
    ];
    let seeds = match (study.seeds.first(), study.seeds.last()) {
        (Some(a), Some(b)) => format!("seeds {a}-{b}"),
        _ => "no seeds".into(),
    };
    let summaries: Vec<Vec<(&str, Summary)>> = study
        .protocols
        .iter()
        .map(|p| summarize(p.headline()))
        .collect();
    let mut out = format!(
        "mean [95% interval] over {seeds}\n\n| quantity | paper protocol | exploring starts |\n|---|---|---|\n"
    );
    for (key, label, scale, digits) in rows {
        out.push_str(&format!("| {label} |"));
        for s in &summaries {
            match s.iter().find(|(k, _)| *k == key) {
                Some((_, sum)) if sum.n == study.seeds.len() => {
                    out.push_str(&format!(" {} |", interval(sum, scale, digits)));
                }
                Some((_, sum)) => {
                    out.push_str(&format!(
                        " {} ({} of {} seeds) |",
                        interval(sum, scale, digits),
                        sum.n,
                        study.seeds.len()
                    ));
                }
                None => out.push_str(" none |"),
            }
        }
        out.push('\n');
    }
    if let Some(p) = study.protocols.first()
        && let Some(n) = p.headline().first()
    {
        out.push_str(&format!("\nfree cells: {}\n", n.free_cells));
    }
    out
}

/// The curve as a table: per protocol and point, SVM success from random starts and from
/// unvisited cells, and states discovered (mean [95% interval] over the seeds).
pub fn curve_table(study: &KoStudy) -> String {
    let mut out = String::from(
        "| protocol | episodes after the first success | states | SVM success, random starts (%) | SVM success, unvisited cells (%) | tabular success (%) |\n|---|---|---|---|---|---|\n",
    );
    for p in &study.protocols {
        let mut order: Vec<usize> = (0..p.after_goal.len()).collect();
        order.sort_by_key(|i| p.after_goal[*i]);
        for i in order {
            let s = summarize(&p.numbers[i]);
            let get = |key: &str, scale: f64| {
                s.iter()
                    .find(|(k, _)| *k == key)
                    .map_or("none".into(), |(_, sum)| {
                        if sum.n == study.seeds.len() {
                            interval(sum, scale, 1)
                        } else {
                            format!("{} ({} seeds)", interval(sum, scale, 1), sum.n)
                        }
                    })
            };
            out.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} |\n",
                protocol_name(p.protocol),
                p.after_goal[i],
                get("states", 1.0),
                get("svm_success_rate", 100.0),
                get("unvisited_cell_success_rate", 100.0),
                get("tabular_success_rate", 100.0),
            ));
        }
    }
    out
}

/// The study as JSON: seeds, per protocol the per-seed headline numbers, their summaries, and
/// the curve (per point: episodes after the first success and the summaries).
pub fn json(study: &KoStudy) -> serde_json::Value {
    let summaries = |runs: &[KoNumbers]| -> serde_json::Map<String, serde_json::Value> {
        summarize(runs)
            .into_iter()
            .map(|(k, s)| (k.to_string(), serde_json::json!(s)))
            .collect()
    };
    let protocols: serde_json::Map<String, serde_json::Value> = study
        .protocols
        .iter()
        .map(|p| {
            let mut curve: Vec<(u64, &Vec<KoNumbers>)> =
                p.after_goal.iter().copied().zip(&p.numbers).collect();
            curve.sort_by_key(|(k, _)| *k);
            (
                protocol_name(p.protocol).to_string(),
                serde_json::json!({
                    "episodes_after_goal": p.after_goal[p.headline],
                    "per_seed": p.headline(),
                    "summary": summaries(p.headline()),
                    "curve": curve
                        .iter()
                        .map(|(k, runs)| serde_json::json!({
                            "episodes_after_goal": k,
                            "summary": summaries(runs),
                        }))
                        .collect::<Vec<_>>(),
                }),
            )
        })
        .collect();
    serde_json::json!({
        "seeds": study.seeds,
        "figure_seed": study.figure_seed,
        "protocols": protocols,
    })
}

/// One run's numbers as a Markdown table.
pub fn run_table(n: &KoNumbers) -> String {
    let pct = |v: Option<f64>| v.map_or("none".into(), |v| format!("{:.1}%", 100.0 * v));
    format!(
        "| quantity | ours |\n|---|---|\n\
         | states discovered | {} |\n\
         | first episode to reach the goal / episodes in all | {} / {} |\n\
         | SVM agrees with greedy Q, visited states | {:.1}% |\n\
         | SVM agrees with greedy Q, held-out states (5-fold CV) | {:.1}% |\n\
         | success from random continuous starts: SVM policy | {:.1}% |\n\
         | success from random continuous starts: tabular policy | {:.1}% |\n\
         | from the world's start: SVM / tabular reach the goal | {} / {} |\n\
         | mean path: SVM / tabular / shortest (steps) | {:.1} / {:.1} / {:.1} |\n\
         | free cells never visited (of free) | {} of {} |\n\
         | success from unvisited / visited cells' centres: SVM | {} / {} |\n\
         | SVM action optimal, unvisited / visited cells | {} / {} |\n\
         | greedy Q action optimal, visited cells | {} |\n\
         | sensor classifier accuracy (training readings) | {:.1}% |\n",
        n.states,
        n.first_goal_episode,
        n.episodes,
        100.0 * n.visited_agreement,
        100.0 * n.heldout_agreement,
        100.0 * n.svm_success_rate,
        100.0 * n.tabular_success_rate,
        n.start_svm_success,
        n.start_tabular_success,
        n.svm_mean_path,
        n.tabular_mean_path,
        n.shortest_mean_path,
        n.unvisited_cells,
        n.free_cells,
        pct(n.unvisited_cell_success_rate),
        pct(n.visited_cell_success_rate),
        pct(n.unvisited_optimal_agreement),
        pct(n.visited_optimal_agreement),
        pct(n.tabular_optimal_agreement),
        100.0 * n.classifier_accuracy
    )
}

/// The C values of the model-selection comparison ([`selection`]).
pub const SELECTION_CS: [f64; 4] = [1.0, 10.0, 100.0, 1_000.0];

/// The RBF gammas (on standardized features) of the model-selection comparison.
pub const SELECTION_GAMMAS: [f64; 5] = [0.5, 2.0, 5.0, 20.0, 50.0];

/// The criteria compared by [`selection`], by name.
pub const SELECTION_CRITERIA: [&str; 6] = [
    "label agreement",
    "greedy agreement",
    "greedy agreement, visit-weighted",
    "regret",
    "regret, visit-weighted",
    "rollout (30 training starts)",
];

/// One seed's model choices: per criterion of [`SELECTION_CRITERIA`], the chosen C and gamma
/// and the SVM policy's success from the experiment's random starts with them; first the
/// hand-picked parameters of the experiment.
#[derive(Debug, Clone, Serialize)]
pub struct SelectionRun {
    /// The seed.
    pub seed: u64,
    /// Success of the SVM policy with the experiment's own parameters.
    pub hand_picked_success: f64,
    /// Per criterion: (C, gamma, score, success of the SVM policy with them).
    pub chosen: Vec<(f64, f64, f64, f64)>,
}

/// Model selection in the Ko world: for each seed, the learning run of `exp`, then C and gamma
/// chosen over [`SELECTION_CS`] x [`SELECTION_GAMMAS`] by each criterion of
/// [`SELECTION_CRITERIA`] (5-fold cross-validation for the agreements; for the rollout, the
/// success of the generalized policy from 30 random starts drawn apart from the measured ones),
/// and the success of the chosen model's policy from the experiment's random starts (the same
/// learning run again with the chosen parameters: the measures are those of [`run_ko`]).
pub fn selection(
    exp: &KoExperiment,
    seeds: &[u64],
    mut progress: impl FnMut(),
) -> Result<Vec<SelectionRun>, Box<dyn std::error::Error>> {
    use qlearn_svm::{Generalizer, Selection, TrainingSet};
    let mut world = KoWorld::new(exp.world.clone())?;
    let mut out = Vec::new();
    for &seed in seeds {
        let base = run_ko(exp, &mut rand::rngs::StdRng::seed_from_u64(seed))?;
        let states: Vec<somrl_traits::StateId> = (0..base.cells.len())
            .map(somrl_traits::StateId::new)
            .collect();
        let feats: Vec<Vec<f64>> = base
            .cells
            .iter()
            .map(|c| {
                let p = world.cell_centre(*c);
                qlearn_svm::ko::features(&exp.world, p.x, p.y)
            })
            .collect();
        let plain = TrainingSet::from_table(&base.table, &states, &feats)?;
        let weighted = plain.clone().with_visits(&base.visits)?;
        let params = |s| {
            Generalizer::builder()
                .svm(exp.params)
                .rule(exp.rule)
                .folds(exp.folds)
                .selection(s)
                .build()
        };
        // Each criterion draws its folds from the same generator state.
        let fold_rng = || rand::rngs::StdRng::seed_from_u64(seed ^ 0x5e1e_c710);
        let starts = training_starts(&exp.world, 30, seed)?;
        let cross_validated = [
            (Selection::LabelAgreement, &plain),
            (Selection::GreedyAgreement, &plain),
            (Selection::GreedyAgreement, &weighted),
            (Selection::Regret, &plain),
            (Selection::Regret, &weighted),
        ];
        let mut choices = cross_validated
            .into_iter()
            .map(|(s, data)| {
                params(s)?.choose(data, &SELECTION_CS, &SELECTION_GAMMAS, &mut fold_rng())
            })
            .collect::<Result<Vec<_>, qlearn_svm::Error>>()?;
        choices.push(params(Selection::LabelAgreement)?.choose_by(
            &plain,
            &SELECTION_CS,
            &SELECTION_GAMMAS,
            |g| {
                Ok(rollout_success(
                    &mut world,
                    &exp.world,
                    g,
                    &starts,
                    exp.max_steps,
                ))
            },
        )?);
        let mut chosen = Vec::new();
        for choice in choices {
            let mut e = exp.clone();
            e.params = choice.params.svm();
            let r = run_ko(&e, &mut rand::rngs::StdRng::seed_from_u64(seed))?;
            let gamma = match choice.params.svm().kernel() {
                qlearn_svm::Kernel::Rbf { gamma } => gamma,
                _ => f64::NAN,
            };
            chosen.push((
                choice.params.svm().c(),
                gamma,
                choice.score,
                r.svm_success_rate,
            ));
        }
        out.push(SelectionRun {
            seed,
            hand_picked_success: base.svm_success_rate,
            chosen,
        });
        progress();
    }
    Ok(out)
}

/// `n` random free start poses (outside the goal) drawn from `seed` with a stream of their
/// own, apart from the measured starts of [`run_ko`].
fn training_starts(
    cfg: &KoConfig,
    n: usize,
    seed: u64,
) -> Result<Vec<Pose>, Box<dyn std::error::Error>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_add(0x0007_a110_u64));
    let mut world = KoWorld::new(cfg.clone())?;
    let mut starts = Vec::new();
    for _ in 0..100_000 {
        if starts.len() == n {
            break;
        }
        let p = Pose::new(
            rng.random::<f64>() * cfg.arena.width(),
            rng.random::<f64>() * cfg.arena.height(),
            0.0,
        )?;
        if !cfg.goal.contains(&p.position()) && world.reset_at(p).is_ok() {
            starts.push(p);
        }
    }
    Ok(starts)
}

/// The fraction of `starts` from which the generalized policy reaches the goal in `max_steps`.
fn rollout_success(
    world: &mut KoWorld,
    cfg: &KoConfig,
    g: &qlearn_svm::Generalizer,
    starts: &[Pose],
    max_steps: u64,
) -> f64 {
    let mut quiet = rand::rngs::StdRng::seed_from_u64(0); // the world draws nothing
    let mut ok = 0usize;
    for start in starts {
        let Ok(mut obs) = world.reset_at(*start) else {
            continue;
        };
        for _ in 0..max_steps {
            let f = qlearn_svm::ko::features(cfg, obs.pose.x(), obs.pose.y());
            let Ok(a) = g.greedy(f.as_slice()) else { break };
            let Ok(step) = world.step(a, &mut quiet) else {
                break;
            };
            if step.terminated {
                ok += 1;
                break;
            }
            obs = step.observation;
        }
    }
    ok as f64 / starts.len().max(1) as f64
}

/// The comparison of [`selection`] as a table: per criterion the mean success of the chosen
/// models' policies over the seeds, how many seeds reached 100%, and the choices.
pub fn selection_table(runs: &[SelectionRun]) -> String {
    let n = runs.len();
    let mut out = String::from(
        "| criterion | SVM policy success, mean over seeds (%) | seeds at 100% | per seed (%) | chosen (C, gamma) |\n|---|---|---|---|---|\n",
    );
    let row = |name: &str, success: Vec<f64>, choice: String| {
        let mean = 100.0 * success.iter().sum::<f64>() / n.max(1) as f64;
        let full = success.iter().filter(|s| **s == 1.0).count();
        let per: Vec<String> = success
            .iter()
            .map(|s| format!("{:.0}", 100.0 * s))
            .collect();
        format!(
            "| {name} | {mean:.1} | {full} of {n} | {} | {choice} |\n",
            per.join(" ")
        )
    };
    out.push_str(&row(
        "hand-picked (C 100, gamma 20)",
        runs.iter().map(|r| r.hand_picked_success).collect(),
        "-".into(),
    ));
    for (i, name) in SELECTION_CRITERIA.iter().enumerate() {
        let choices: Vec<String> = runs
            .iter()
            .map(|r| format!("({}, {})", r.chosen[i].0, r.chosen[i].1))
            .collect();
        out.push_str(&row(
            name,
            runs.iter().map(|r| r.chosen[i].3).collect(),
            choices.join(" "),
        ));
    }
    out
}
