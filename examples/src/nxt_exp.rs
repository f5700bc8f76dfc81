//! The NXT study's six controllers on the simulated NXT robot.

use qlearn::{
    Adaptive, Agent, Bins, Encoder, EpsilonProportional, Fixed, Product, QLearning, QLearningForm,
    QTable, Rewards, StepSize, run_episode,
};
use rand::{Rng, SeedableRng};
use robot_model::{
    Arena, MotorEncoding, NXT_FULL_SPEED, NXT_SPECULAR_LIMIT_DEG, NxtConfig, NxtObservation,
    NxtWorld, Polygon, Ultrasonic,
};
use serde::Serialize;
use som_core::{Gaussian, Lattice, Som, Touzet};
use somrl_traits::{
    ActionId, AdaptiveQuantizer, AnySchedule, Constant, Environment, InverseTime, Quantizer,
    StateId, Step,
};

/// The simulation's choices where the paper is silent or was misread before: motor speed,
/// the sonar's specular limit, the motor encoding of the (a) SOM inputs, the course's size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NxtSettings {
    /// Motor speed at command 1, deg/s (the paper's full speed 900; the earlier runs 540).
    pub motor_speed: f64,
    /// The sonar's specular limit, degrees of incidence (`None`: an ideal cone hearing every
    /// surface).
    pub specular_limit_deg: Option<f64>,
    /// How the (a) variants' SOM input encodes the motor speeds.
    #[serde(serialize_with = "encoding_name")]
    pub encoding: MotorEncoding,
    /// The course's size as a multiple of the 240 x 180 cm course (obstacles scaled with it).
    pub arena_scale: f64,
}

fn encoding_name<S: serde::Serializer>(e: &MotorEncoding, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(motor_encoding_name(*e))
}

/// The name of a motor encoding in the tables and the JSON (`signed`, `magnitude`).
pub fn motor_encoding_name(e: MotorEncoding) -> &'static str {
    match e {
        MotorEncoding::Signed => "signed",
        MotorEncoding::Magnitude => "magnitude",
    }
}

impl NxtSettings {
    /// The reproduction's defaults: 900 deg/s, a 35 degree specular limit
    /// ([`NXT_SPECULAR_LIMIT_DEG`]), motor speeds encoded by their magnitude (the paper's QSOMa
    /// motor weights, 2% to 50%, are all positive, which signed speeds of -50..50 cannot give;
    /// see docs/reproductions/nxt.md), the 240 x 180 cm course.
    pub fn paper() -> Self {
        Self {
            motor_speed: NXT_FULL_SPEED,
            specular_limit_deg: Some(NXT_SPECULAR_LIMIT_DEG),
            encoding: MotorEncoding::Magnitude,
            arena_scale: 1.0,
        }
    }

    /// The settings of the reproduction before issue 16: 540 deg/s, an ideal sonar, signed
    /// motor speeds.
    pub fn before() -> Self {
        Self {
            motor_speed: 540.0,
            specular_limit_deg: None,
            encoding: MotorEncoding::Signed,
            ..Self::paper()
        }
    }

    /// The world's configuration for `iterations` iterations.
    pub fn config(&self, iterations: u64) -> Result<NxtConfig, robot_model::Error> {
        let base = NxtConfig::paper()?.with_motor_speed(self.motor_speed)?;
        let sonar = match self.specular_limit_deg {
            None => Ultrasonic::nxt(),
            Some(deg) => Ultrasonic::builder()
                .specular_limit(deg.to_radians())
                .build()?,
        };
        let arena = if self.arena_scale == 1.0 {
            base.arena.clone()
        } else {
            scaled_course(self.arena_scale)?
        };
        let mut config = base;
        config.iterations = iterations;
        config.sonar = sonar;
        config.arena = arena;
        Ok(config)
    }
}

/// [`NxtConfig::course`] with every length times `f` (walls and both boxes).
pub fn scaled_course(f: f64) -> Result<Arena, robot_model::Error> {
    Arena::new(240.0 * f, 180.0 * f)?
        .with_obstacle(Polygon::rectangle(
            60.0 * f,
            100.0 * f,
            100.0 * f,
            140.0 * f,
        )?)?
        .with_obstacle(Polygon::rectangle(
            155.0 * f,
            35.0 * f,
            185.0 * f,
            85.0 * f,
        )?)
}

/// The NXT world, recording every sonar reading (to count the readings without echo).
struct Recording {
    world: NxtWorld,
    sonar: Vec<u8>,
}

impl Environment for Recording {
    type Observation = NxtObservation;
    type Error = robot_model::Error;
    fn n_actions(&self) -> usize {
        self.world.n_actions()
    }
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<NxtObservation, Self::Error> {
        self.world.reset(rng)
    }
    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> Result<Step<NxtObservation>, Self::Error> {
        let s = self.world.step(action, rng)?;
        self.sonar.push(s.observation.sonar);
        Ok(s)
    }
}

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
pub(crate) fn current_action(o: &NxtObservation) -> f64 {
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
    encoding: MotorEncoding,
}

impl Quantizer<NxtObservation> for NxtSom {
    type Error = som_core::Error;
    fn n_states(&self) -> usize {
        self.som.n_units()
    }
    fn quantize(&self, o: &NxtObservation) -> Result<StateId, som_core::Error> {
        self.som
            .best_matching_unit(&o.scaled_as(self.with_motors, self.encoding))
            .map(StateId::new)
    }
}

impl AdaptiveQuantizer<NxtObservation> for NxtSom {
    fn adapt(&mut self, o: &NxtObservation, step: u64) -> Result<StateId, som_core::Error> {
        self.som
            .step(&o.scaled_as(self.with_motors, self.encoding), step)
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
    /// The sonar reading after every iteration, cm (255: no echo).
    pub sonar: Vec<u8>,
}

/// What [`run_agent`] hands back: the run and the encoder as it ended.
pub(crate) struct AgentRun<E> {
    pub(crate) total: f64,
    pub(crate) rewards: Vec<f64>,
    pub(crate) sonar: Vec<u8>,
    pub(crate) encoder: E,
}

/// One run of the study's Q-learning agent (gamma 0.5, Q starting at 0.5, the step size `lr`,
/// epsilon `explore`/4 with the reward-proportional random choice; the study's `explore` is
/// `lr`) over `encoder`'s states in the world of `config`, from `seed`.
pub(crate) fn run_agent<E: Encoder<NxtObservation>>(
    encoder: E,
    lr: AnySchedule,
    explore: AnySchedule,
    config: NxtConfig,
    seed: u64,
) -> Result<AgentRun<E>, Box<dyn std::error::Error>> {
    let iterations = config.iterations;
    let n_states = encoder.n_states();
    let mut world = Recording {
        world: NxtWorld::new(config)?,
        sonar: Vec::new(),
    };
    let mut agent = Agent::builder()
        .encoder(encoder)
        .policy(EpsilonProportional::new(explore.scaled(0.25)?)?)
        .update_rule(QLearning::new(QLearningForm::Convex))
        .step_size(StepSize::global(lr)?)
        .gamma(0.5)
        .table(
            QTable::builder()
                .n_states(n_states)
                .n_actions(3)
                .initial_value(0.5)
                .build()?,
        )
        .build()?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let ep = run_episode(
        &mut world,
        &mut agent,
        iterations,
        Rewards::EveryStep,
        &mut rng,
    )?;
    Ok(AgentRun {
        total: ep.total_reward,
        rewards: ep.rewards.unwrap_or_default(),
        sonar: world.sonar,
        encoder: agent.encoder,
    })
}

/// Runs `controller` for `iterations` iterations from `seed`, with the study's parameters:
/// gamma 0.5, Q starting at 0.5, lr = 1/(1 + t/100) (QT: 0.9) for the Q-table and the SOM, SOM
/// radius 3 lr, epsilon lr/4 with the reward-proportional random choice, SOM weights starting at
/// 0, inputs scaled by 100/(max - min); the simulation's choices of [`NxtSettings::paper`].
pub fn run_controller(
    controller: Controller,
    iterations: u64,
    seed: u64,
) -> Result<NxtRun, Box<dyn std::error::Error>> {
    run_controller_with(&NxtSettings::paper(), controller, iterations, seed)
}

/// [`run_controller`] with the simulation's choices of `settings`.
pub fn run_controller_with(
    settings: &NxtSettings,
    controller: Controller,
    iterations: u64,
    seed: u64,
) -> Result<NxtRun, Box<dyn std::error::Error>> {
    let config = settings.config(iterations)?;
    let lr: AnySchedule = if controller.is_touzet() {
        Constant::new(0.9)?.into()
    } else {
        InverseTime::new(1.0, 100.0)?.into()
    };
    if !controller.uses_som() {
        let enc = Fixed(NxtBins::new(controller == Controller::Qa));
        let run = run_agent(enc, lr.clone(), lr, config, seed)?;
        return Ok(NxtRun {
            total: run.total,
            rewards: run.rewards,
            codebook: None,
            sonar: run.sonar,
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
    let enc = Adaptive(NxtSom {
        som,
        with_motors,
        encoding: settings.encoding,
    });
    let run = run_agent(enc, lr.clone(), lr, config, seed)?;
    let codebook = run
        .encoder
        .0
        .som
        .weights_flat()
        .chunks(dim)
        .map(<[f64]>::to_vec)
        .collect();
    Ok(NxtRun {
        total: run.total,
        rewards: run.rewards,
        codebook: Some(codebook),
        sonar: run.sonar,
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

/// The range of the components `cols` of a codebook over its units (min, max), in the scaled
/// units, which are percent of each sensor's full scale (sonar 0..255; motors 1800 deg/s);
/// (inf, -inf) for an empty codebook or no columns.
pub fn weight_range(codebook: &[Vec<f64>], cols: &[usize]) -> (f64, f64) {
    codebook
        .iter()
        .flat_map(|w| cols.iter().map(move |&j| w[j]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

/// The ranges of one group of weights (sonar or motors) of the final codebooks over a set of
/// runs: the paper's diagnosis ("the encoded sonar value was stuck between 90% and 94%").
#[derive(Debug, Clone, Copy, Serialize)]
pub struct WeightRanges {
    /// The mean over the runs of each codebook's lowest weight, percent.
    pub mean_min: f64,
    /// The mean over the runs of each codebook's highest weight, percent.
    pub mean_max: f64,
    /// The lowest weight of any run's codebook, percent.
    pub lowest: f64,
    /// The highest weight of any run's codebook, percent.
    pub highest: f64,
    /// Runs with a codebook.
    pub runs: usize,
}

/// The [`WeightRanges`] of components `cols` over the codebooks of `runs` (`None` when no run
/// has a codebook, i.e. Qa and Qb).
pub fn weight_ranges(runs: &[NxtRun], cols: &[usize]) -> Option<WeightRanges> {
    let ranges: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| r.codebook.as_deref().map(|cb| weight_range(cb, cols)))
        .collect();
    if ranges.is_empty() {
        return None;
    }
    let n = ranges.len() as f64;
    Some(WeightRanges {
        mean_min: ranges.iter().map(|r| r.0).sum::<f64>() / n,
        mean_max: ranges.iter().map(|r| r.1).sum::<f64>() / n,
        lowest: ranges.iter().map(|r| r.0).fold(f64::INFINITY, f64::min),
        highest: ranges.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max),
        runs: ranges.len(),
    })
}

/// The codebook diagnosis of one SOM controller: the sonar weights' ranges and, for the (a)
/// variants, the motor weights' (both motors together).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CodebookDiagnosis {
    /// The sonar component (column 0).
    pub sonar: WeightRanges,
    /// The motor components (columns 3 and 4), for QSOMa and QTa.
    pub motors: Option<WeightRanges>,
}

/// The [`CodebookDiagnosis`] of every SOM controller among `all`, in table order.
pub fn diagnose(all: &[ControllerRuns]) -> Vec<(Controller, CodebookDiagnosis)> {
    all.iter()
        .filter_map(|(c, rs)| {
            let sonar = weight_ranges(rs, &[0])?;
            let motors = if c.with_motors() {
                weight_ranges(rs, &[3, 4])
            } else {
                None
            };
            Some((*c, CodebookDiagnosis { sonar, motors }))
        })
        .collect()
}

/// How often the sonar heard no echo, over every reading of every run.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SonarCensus {
    /// Readings (one per iteration and run).
    pub readings: usize,
    /// Readings of 230 cm or more (the paper's 90% of 255 and above).
    pub at_least_230: usize,
    /// Readings of 255 (no echo).
    pub no_echo: usize,
}

/// The [`SonarCensus`] of all the runs in `all`.
pub fn sonar_census(all: &[ControllerRuns]) -> SonarCensus {
    let readings = all.iter().flat_map(|(_, rs)| rs).flat_map(|r| &r.sonar);
    let (mut n, mut far, mut none) = (0, 0, 0);
    for &d in readings {
        n += 1;
        far += usize::from(d >= 230);
        none += usize::from(d == 255);
    }
    SonarCensus {
        readings: n,
        at_least_230: far,
        no_echo: none,
    }
}

/// The diagnosis as a markdown table: for each SOM controller, the sonar and motor weights'
/// ranges (mean lowest - mean highest over the runs, and the extremes of any run), percent.
pub fn diagnosis_table(d: &[(Controller, CodebookDiagnosis)]) -> String {
    let fmt = |w: &WeightRanges| {
        format!(
            "{:.1} - {:.1} (any run: {:.1} - {:.1})",
            w.mean_min, w.mean_max, w.lowest, w.highest
        )
    };
    let mut out = String::from(
        "| | sonar weights, % of 255 | motor weights, % of 1800 deg/s |\n|---|---|---|\n",
    );
    for (c, x) in d {
        out.push_str(&format!(
            "| {} | {} | {} |\n",
            c.name(),
            fmt(&x.sonar),
            x.motors.as_ref().map_or_else(|| "-".to_string(), fmt)
        ));
    }
    out
}

/// Welch's t-test of Qa's total rewards against Qb's (`None` if either is missing or the test
/// is undefined).
pub fn qa_vs_qb(all: &[ControllerRuns]) -> Option<crate::stats::Welch> {
    welch_between(all, Controller::Qa, Controller::Qb)
}

/// The pairs behind the paper's other findings, the first expected ahead: (b) beats (a) for
/// QSOM and QT, and the tabular controllers beat the best SOM controller (QSOMb).
pub const FINDING_PAIRS: [(Controller, Controller); 4] = [
    (Controller::QSomB, Controller::QSomA),
    (Controller::QTb, Controller::QTa),
    (Controller::Qa, Controller::QSomB),
    (Controller::Qb, Controller::QSomB),
];

/// Welch's t-test of `a`'s total rewards against `b`'s (`None` if either is missing or the test
/// is undefined).
pub fn welch_between(
    all: &[ControllerRuns],
    a: Controller,
    b: Controller,
) -> Option<crate::stats::Welch> {
    let totals = |k: Controller| -> Option<Vec<f64>> {
        all.iter()
            .find(|(c, _)| *c == k)
            .map(|(_, rs)| rs.iter().map(|r| r.total).collect())
    };
    crate::stats::welch(&totals(a)?, &totals(b)?)
}

/// One line naming the simulation's choices, for the printed tables.
pub fn settings_line(s: &NxtSettings) -> String {
    format!(
        "motors {} deg/s ({} encoding), sonar {}, course x{}",
        s.motor_speed,
        motor_encoding_name(s.encoding),
        s.specular_limit_deg.map_or_else(
            || "ideal (no specular loss)".to_string(),
            |d| format!("without echo beyond {d} degrees")
        ),
        s.arena_scale
    )
}

/// A controller and its runs.
pub type ControllerRuns = (Controller, Vec<NxtRun>);

/// Every controller for `runs` runs (seeds `seed`, `seed + 1`, ...), calling `tick` after each,
/// with the choices of [`NxtSettings::paper`].
pub fn run_all(
    runs: usize,
    iterations: u64,
    seed: u64,
    tick: impl FnMut(),
) -> Result<Vec<ControllerRuns>, Box<dyn std::error::Error>> {
    run_all_with(&NxtSettings::paper(), runs, iterations, seed, tick)
}

/// [`run_all`] with the choices of `settings`.
pub fn run_all_with(
    settings: &NxtSettings,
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
                    let r = run_controller_with(settings, *c, iterations, seed.wrapping_add(i));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn runs(c: Controller, totals: &[f64]) -> ControllerRuns {
        let run = |&total: &f64| NxtRun {
            total,
            rewards: Vec::new(),
            codebook: None,
            sonar: Vec::new(),
        };
        (c, totals.iter().map(run).collect())
    }

    #[test]
    fn welch_between_tests_the_named_controllers_in_order() {
        let all = [
            runs(Controller::Qa, &[1.0, 2.0, 3.0, 4.0]),
            runs(Controller::Qb, &[2.0, 4.0, 6.0, 8.0, 10.0]),
            runs(Controller::QSomB, &[1e4, 1e4 + 1.0, 1e4 + 3.0]),
        ];
        let by_hand = crate::stats::welch(&[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(welch_between(&all, Controller::Qa, Controller::Qb), by_hand);
        assert_eq!(qa_vs_qb(&all), by_hand);
        let ab = welch_between(&all, Controller::Qa, Controller::Qb).unwrap();
        let ba = welch_between(&all, Controller::Qb, Controller::Qa).unwrap();
        assert_eq!((ba.t, ba.df, ba.p), (-ab.t, ab.df, ab.p));
        assert!(
            welch_between(&all, Controller::QSomB, Controller::Qa)
                .unwrap()
                .t
                > 1e3
        );
        // A controller that did not run: no test.
        assert_eq!(welch_between(&all, Controller::Qa, Controller::QTa), None);
    }
}
