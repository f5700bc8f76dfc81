//! Ko et al. in the Ko world: the qlearn-svm experiment plus what its figures need.

use qlearn_svm::{KoExperiment, KoResult, run_ko};
use rand::{RngExt, SeedableRng};
use robot_model::{KoConfig, KoWorld, Pose};
use serde::Serialize;
use somrl_traits::{ActionValues, Environment};

/// The experiment's outcome.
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

/// The numbers for the summary and the JSON.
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
    /// Mean path of the SVM policy's successes, steps.
    pub svm_mean_path: f64,
    /// Mean shortest path from the same starts, steps.
    pub shortest_mean_path: f64,
    /// Mean path of the tabular policy's successes, steps.
    pub tabular_mean_path: f64,
    /// States discovered.
    pub states: usize,
    /// The episode that first reached the goal.
    pub first_goal_episode: u64,
    /// The sensor classifier's accuracy on its training readings.
    pub classifier_accuracy: f64,
}

impl KoOutcome {
    /// The numbers.
    pub fn numbers(&self) -> KoNumbers {
        let r = &self.result;
        KoNumbers {
            visited_agreement: r.visited_agreement,
            heldout_agreement: r.heldout_agreement,
            svm_success_rate: r.svm_success_rate,
            tabular_success_rate: r.tabular_success_rate,
            svm_mean_path: r.svm_mean_path,
            shortest_mean_path: r.shortest_mean_path,
            tabular_mean_path: r.tabular_mean_path,
            states: r.cells.len(),
            first_goal_episode: r.first_goal_episode,
            classifier_accuracy: r.classifier_accuracy,
        }
    }
}

/// The experiment's settings: the paper's, or fewer start poses with `quick`.
pub fn settings(quick: bool) -> Result<KoExperiment, Box<dyn std::error::Error>> {
    let mut exp = KoExperiment::paper()?;
    if quick {
        exp.starts = 30;
        exp.episodes_after_goal = 150;
    }
    Ok(exp)
}

/// Runs it.
pub fn run(exp: &KoExperiment, seed: u64) -> Result<KoOutcome, Box<dyn std::error::Error>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let result = run_ko(exp, &mut rng)?;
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
        let (x, y) = (rng.random::<f64>() * 200.0, rng.random::<f64>() * 200.0);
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

/// Our numbers, as a Markdown table (the paper reports no numbers, only figures).
pub fn table(n: &KoNumbers) -> String {
    format!(
        "| quantity | ours |\n|---|---|\n\
         | states discovered | {} |\n\
         | first episode to reach the goal | {} |\n\
         | SVM agrees with greedy Q, visited states | {:.1}% |\n\
         | SVM agrees with greedy Q, held-out states (5-fold CV) | {:.1}% |\n\
         | success from random continuous starts: SVM policy | {:.1}% |\n\
         | success from random continuous starts: tabular policy | {:.1}% |\n\
         | mean path: SVM / tabular / shortest (steps) | {:.1} / {:.1} / {:.1} |\n\
         | sensor classifier accuracy (training readings) | {:.1}% |\n",
        n.states,
        n.first_goal_episode,
        100.0 * n.visited_agreement,
        100.0 * n.heldout_agreement,
        100.0 * n.svm_success_rate,
        100.0 * n.tabular_success_rate,
        n.svm_mean_path,
        n.tabular_mean_path,
        n.shortest_mean_path,
        100.0 * n.classifier_accuracy
    )
}
