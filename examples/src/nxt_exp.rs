//! The NXT study's six controllers on the simulated NXT robot.

use qlearn::{
    Adaptive, Agent, Bins, Encoder, EpsilonProportional, Fixed, Product, QLearning, QLearningForm,
    QTable, StepSize, run_episode,
};
use rand::SeedableRng;
use robot_model::{NxtConfig, NxtObservation, NxtWorld};
use serde::Serialize;
use som_core::{Gaussian, Lattice, Som, Touzet};
use somrl_traits::{AdaptiveQuantizer, AnySchedule, Constant, InverseTime, Quantizer, StateId};

/// The six controllers of the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Controller {
    /// Bins: bumpers x current action x sonar {0-19, 20-39, 40+}.
    Qa,
    /// Bins: bumpers x nine 12 cm sonar bins.
    Qb,
    /// Smith's SOM (Gaussian) on sonar, bumpers and motor speeds.
    QSomA,
    /// Smith's SOM on sonar and bumpers.
    QSomB,
    /// Touzet's SOM (0.9 / 0.4) on sonar, bumpers and motor speeds.
    QTa,
    /// Touzet's SOM on sonar and bumpers.
    QTb,
}

impl Controller {
    /// All six, in the paper's table order.
    pub const ALL: [Controller; 6] = [
        Controller::Qa,
        Controller::Qb,
        Controller::QSomA,
        Controller::QSomB,
        Controller::QTa,
        Controller::QTb,
    ];

    /// The paper's name.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Qa => "Qa",
            Controller::Qb => "Qb",
            Controller::QSomA => "QSOMa",
            Controller::QSomB => "QSOMb",
            Controller::QTa => "QTa",
            Controller::QTb => "QTb",
        }
    }

    /// The published row: mean, sd, median, min, max, mean per iteration, sd per iteration,
    /// and the number of runs (Qb's median exceeds its maximum in the paper, quoted as printed).
    pub fn published(self) -> Published {
        let p = |mean, sd, median, min, max, mpi, spi, runs| Published {
            mean,
            sd,
            median,
            min,
            max,
            mean_per_iter: mpi,
            sd_per_iter: spi,
            runs,
        };
        match self {
            Controller::Qa => p(607.97, 81.92, 608.75, 506.47, 723.0, 0.76, 0.1, 7),
            Controller::Qb => p(578.91, 76.95, 667.5, 528.67, 540.55, 0.72, 0.1, 3),
            Controller::QSomA => p(468.86, 39.39, 485.11, 410.2, 495.0, 0.59, 0.05, 4),
            Controller::QSomB => p(534.49, 160.41, 587.64, 354.25, 661.59, 0.67, 0.2, 3),
            Controller::QTa => p(456.19, 85.07, 442.62, 378.72, 547.22, 0.57, 0.11, 3),
            Controller::QTb => p(545.61, 57.98, 560.77, 481.55, 594.5, 0.68, 0.07, 3),
        }
    }

    fn uses_som(self) -> bool {
        !matches!(self, Controller::Qa | Controller::Qb)
    }

    fn with_motors(self) -> bool {
        matches!(self, Controller::QSomA | Controller::QTa)
    }

    fn is_touzet(self) -> bool {
        matches!(self, Controller::QTa | Controller::QTb)
    }
}

/// A row of the paper's results table.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Published {
    /// Mean total reward.
    pub mean: f64,
    /// Standard deviation.
    pub sd: f64,
    /// Median.
    pub median: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Mean per iteration.
    pub mean_per_iter: f64,
    /// Standard deviation per iteration.
    pub sd_per_iter: f64,
    /// Runs in the paper.
    pub runs: usize,
}

/// The index of the action whose motor speeds these are (0 forward, 1 left back, 2 right back),
/// with 0 before the first action.
fn current_action(o: &NxtObservation) -> f64 {
    match (o.motor_speeds[0] < 0.0, o.motor_speeds[1] < 0.0) {
        (true, _) => 1.0,
        (_, true) => 2.0,
        _ => 0.0,
    }
}

/// Qa's and Qb's discretizers over the NXT observation.
pub struct NxtBins {
    product: Product,
    with_action: bool,
}

impl NxtBins {
    /// Qa (with the current action) or Qb.
    pub fn new(with_action: bool) -> Self {
        let bumper = Bins::binary(0.5).expect("valid");
        let mut parts = vec![bumper.clone(), bumper];
        if with_action {
            parts.push(Bins::new(vec![0.5, 1.5]).expect("valid"));
            parts.push(Bins::new(vec![20.0, 40.0]).expect("valid"));
        } else {
            parts.push(Bins::uniform(12.0, 12.0, 8).expect("valid"));
        }
        Self {
            product: Product::new(parts).expect("36 states"),
            with_action,
        }
    }
}

impl Quantizer<NxtObservation> for NxtBins {
    type Error = qlearn::Error;
    fn n_states(&self) -> usize {
        self.product.n_states()
    }
    fn quantize(&self, o: &NxtObservation) -> qlearn::Result<StateId> {
        let b = |i: usize| f64::from(u8::from(o.bumpers[i]));
        let v = if self.with_action {
            vec![b(0), b(1), current_action(o), f64::from(o.sonar)]
        } else {
            vec![b(0), b(1), f64::from(o.sonar)]
        };
        self.product.quantize(&v)
    }
}

/// A SOM of 36 units over the study's scaled inputs (all weights start at 0).
pub struct NxtSom {
    /// The map.
    pub som: Som<f64>,
    with_motors: bool,
}

impl Quantizer<NxtObservation> for NxtSom {
    type Error = som_core::Error;
    fn n_states(&self) -> usize {
        self.som.n_units()
    }
    fn quantize(&self, o: &NxtObservation) -> Result<StateId, som_core::Error> {
        self.som
            .best_matching_unit(&o.scaled(self.with_motors))
            .map(StateId::new)
    }
}

impl AdaptiveQuantizer<NxtObservation> for NxtSom {
    fn adapt(&mut self, o: &NxtObservation, step: u64) -> Result<StateId, som_core::Error> {
        self.som
            .step(&o.scaled(self.with_motors), step)
            .map(StateId::new)
    }
}

/// One 800-iteration run.
#[derive(Debug, Clone)]
pub struct NxtRun {
    /// The total reward.
    pub total: f64,
    /// The reward of every iteration.
    pub rewards: Vec<f64>,
    /// The SOM's codebook at the end (units x inputs, in the scaled units), for SOM controllers.
    pub codebook: Option<Vec<Vec<f64>>>,
}

fn run_agent<E: Encoder<NxtObservation>>(
    encoder: E,
    lr: AnySchedule,
    iterations: u64,
    seed: u64,
) -> Result<(f64, Vec<f64>, E), Box<dyn std::error::Error>> {
    let mut world = NxtWorld::new(NxtConfig {
        iterations,
        ..NxtConfig::paper()?
    })?;
    let mut agent = Agent::new(
        encoder,
        EpsilonProportional::new(lr.clone().scaled(0.25)?),
        QLearning::new(QLearningForm::Convex),
        StepSize::Global(lr),
        0.5,
        QTable::new(36, 3, 0.5)?,
    )?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let ep = run_episode(&mut world, &mut agent, iterations, true, &mut rng)?;
    Ok((
        ep.total_reward,
        ep.rewards.unwrap_or_default(),
        agent.encoder,
    ))
}

/// Runs `controller` for `iterations` iterations from `seed`, with the study's parameters:
/// gamma 0.5, Q starting at 0.5, lr = 1/(1 + t/100) (QT: 0.9) for the Q-table and the SOM, SOM
/// radius 3 lr, epsilon lr/4 with the reward-proportional random choice, SOM weights starting at
/// 0, inputs scaled by 100/(max - min).
pub fn run_controller(
    controller: Controller,
    iterations: u64,
    seed: u64,
) -> Result<NxtRun, Box<dyn std::error::Error>> {
    let lr: AnySchedule = if controller.is_touzet() {
        Constant::new(0.9)?.into()
    } else {
        InverseTime::new(1.0, 100.0)?.into()
    };
    if !controller.uses_som() {
        let enc = Fixed(NxtBins::new(controller == Controller::Qa));
        let (total, rewards, _) = run_agent(enc, lr, iterations, seed)?;
        return Ok(NxtRun {
            total,
            rewards,
            codebook: None,
        });
    }
    let with_motors = controller.with_motors();
    let dim = if with_motors { 5 } else { 3 };
    let neighborhood: som_core::AnyNeighborhood = if controller.is_touzet() {
        Touzet::default().into()
    } else {
        Gaussian::new(lr.clone(), lr.clone().scaled(3.0)?).into()
    };
    let som = Som::<f64>::new(Lattice::rectangular(6, 6)?, dim, neighborhood)?;
    let enc = Adaptive(NxtSom { som, with_motors });
    let (total, rewards, enc) = run_agent(enc, lr, iterations, seed)?;
    let codebook = enc
        .0
        .som
        .weights_flat()
        .chunks(dim)
        .map(<[f64]>::to_vec)
        .collect();
    Ok(NxtRun {
        total,
        rewards,
        codebook: Some(codebook),
    })
}

/// The spread (max - min over the 36 units) of the sonar component of a codebook, in the scaled
/// units (0-100): the paper's diagnosis of QSOMa is that it barely varies.
pub fn sonar_spread(codebook: &[Vec<f64>]) -> f64 {
    let (lo, hi) = codebook
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), w| (a.min(w[0]), b.max(w[0])));
    hi - lo
}

/// A controller and its runs.
pub type ControllerRuns = (Controller, Vec<NxtRun>);

/// Every controller for `runs` runs (seeds `seed`, `seed + 1`, ...), calling `tick` after each.
pub fn run_all(
    runs: usize,
    iterations: u64,
    seed: u64,
    mut tick: impl FnMut(),
) -> Result<Vec<ControllerRuns>, Box<dyn std::error::Error>> {
    Controller::ALL
        .iter()
        .map(|c| {
            let rs = (0..runs as u64)
                .map(|i| {
                    let r = run_controller(*c, iterations, seed.wrapping_add(i));
                    tick();
                    r
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok((*c, rs))
        })
        .collect()
}

/// One controller's row of the results table, ours: the summary of the runs' total rewards,
/// and its mean and standard deviation per iteration.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct NxtRow {
    /// The summary of the total rewards (written inline in JSON).
    #[serde(flatten)]
    pub totals: crate::stats::Summary,
    /// Mean per iteration.
    pub mean_per_iter: f64,
    /// Standard deviation per iteration.
    pub sd_per_iter: f64,
}

impl NxtRow {
    /// The row of a set of runs of `iterations` iterations.
    pub fn of(runs: &[NxtRun], iterations: u64) -> Self {
        let totals: Vec<f64> = runs.iter().map(|r| r.total).collect();
        let totals = crate::stats::Summary::of(&totals);
        let it = iterations as f64;
        Self {
            totals,
            mean_per_iter: totals.mean / it,
            sd_per_iter: totals.sd / it,
        }
    }
}

/// The paper's table with our values beside the published ones.
pub fn table(rows: &[(Controller, NxtRow)]) -> String {
    let mut out = String::from("| | ");
    out.push_str(
        &rows
            .iter()
            .map(|(c, _)| format!("{} ours (paper)", c.name()))
            .collect::<Vec<_>>()
            .join(" | "),
    );
    out.push_str(" |\n|---|");
    out.push_str(&"---|".repeat(rows.len()));
    out.push('\n');
    let line = |name: &str,
                ours: &dyn Fn(&NxtRow) -> f64,
                paper: &dyn Fn(&Published) -> f64,
                digits: usize| {
        let cells: Vec<String> = rows
            .iter()
            .map(|(c, r)| {
                format!(
                    "{:.*} ({:.*})",
                    digits,
                    ours(r),
                    digits,
                    paper(&c.published())
                )
            })
            .collect();
        format!("| {name} | {} |\n", cells.join(" | "))
    };
    out.push_str(&line("Mean", &|r| r.totals.mean, &|p| p.mean, 2));
    out.push_str(&line("Std. Dev.", &|r| r.totals.sd, &|p| p.sd, 2));
    out.push_str(&line("Median", &|r| r.totals.median, &|p| p.median, 2));
    out.push_str(&line("Minimum", &|r| r.totals.min, &|p| p.min, 2));
    out.push_str(&line("Maximum", &|r| r.totals.max, &|p| p.max, 2));
    out.push_str(&line(
        "Mean/Iter.",
        &|r| r.mean_per_iter,
        &|p| p.mean_per_iter,
        2,
    ));
    out.push_str(&line(
        "StdDv/Iter.",
        &|r| r.sd_per_iter,
        &|p| p.sd_per_iter,
        2,
    ));
    let ci: Vec<String> = rows
        .iter()
        .map(|(_, r)| format!("+-{:.2}", r.totals.ci95))
        .collect();
    out.push_str(&format!("| 95% CI of mean | {} |\n", ci.join(" | ")));
    let n: Vec<String> = rows
        .iter()
        .map(|(c, r)| format!("{} ({})", r.totals.n, c.published().runs))
        .collect();
    out.push_str(&format!("| Runs | {} |\n", n.join(" | ")));
    out
}
