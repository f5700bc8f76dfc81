//! Beyond the NXT study: the questions it leaves open, as experiments on the faithful NXT world
//! (900 deg/s motors, sonar echo lost beyond 35 degrees of incidence: [`NxtSettings::paper`]).
//!
//! - The pollution question: why the motor speeds in the SOM input spoil QSOMa, and why QTa is
//!   poor. The motor components' weight and the SOM's learning-rate schedule are varied, and the
//!   map is measured every 100 iterations ([`Probe`]).
//! - The scalability question: the robot with 1, 3 and 5 sonars fanned [`FAN_SPACING_DEG`] apart,
//!   tabular Q with bins against QSOMb and QTb with 36 and 100 units.
//!
//! Every experiment is a table of rows ([`OpenController`]: anything that runs in an
//! [`OpenWorld`] and hands back an [`OpenRun`]) by settings, each cell run over many seeds;
//! another controller (a goal-directed agent, a continuous-action agent) joins as a new row.

use crate::nxt_exp::{NxtSettings, run_agent};
use crate::stats::Summary;
use qlearn::{Bins, Encoder, Product};
use robot_model::{NxtConfig, NxtObservation};
use serde::Serialize;
use som_core::{AnyNeighborhood, Gaussian, InputGroups, Lattice, Neighborhood, Som, Touzet};
use somrl_traits::{AnySchedule, Constant, InverseTime, Quantizer, Schedule, StateId};

/// The angle between neighbouring sonars of a fan, degrees: 3 sonars face 0 and +-30 degrees,
/// 5 face 0, +-30 and +-60 (`NxtConfig::with_sonar_fan`).
pub const FAN_SPACING_DEG: f64 = 30.0;

/// The world of an experiment's cell: the study's settings and the number of sonars. The reward
/// is the paper's and reads the forward sonar only, so totals compare across fans; the side
/// sonars are inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OpenWorld {
    /// The simulation's choices (the reproduction's defaults: [`NxtSettings::paper`]).
    pub settings: NxtSettings,
    /// Sonars: 1 (the paper's), 3 or 5 (odd, at most 9).
    pub sonars: usize,
}

impl OpenWorld {
    /// The reproduction's world with `sonars` sonars.
    pub fn with_sonars(sonars: usize) -> Self {
        Self {
            settings: NxtSettings::paper(),
            sonars,
        }
    }

    /// The world's configuration for `iterations` iterations.
    pub fn config(&self, iterations: u64) -> Result<NxtConfig, robot_model::Error> {
        self.settings
            .config(iterations)?
            .with_sonar_fan(self.sonars, FAN_SPACING_DEG.to_radians())
    }
}

/// What a run hands back.
#[derive(Debug, Clone, Serialize)]
pub struct OpenRun {
    /// The total reward.
    pub total: f64,
    /// States the controller has.
    pub n_states: usize,
    /// States that occurred at least once in the run.
    pub states_used: usize,
    /// The map's measures over training (SOM controllers that probe; empty otherwise).
    pub probes: Vec<Probe>,
}

/// A row of an experiment: a controller that runs in an [`OpenWorld`].
pub trait OpenController {
    /// The row's name in tables and figures.
    fn name(&self) -> String;
    /// One run of `iterations` iterations from `seed`.
    fn run(
        &self,
        world: &OpenWorld,
        iterations: u64,
        seed: u64,
    ) -> Result<OpenRun, Box<dyn std::error::Error>>;
}

/// An encoder that counts the states it hands out.
struct Counted<E> {
    inner: E,
    seen: Vec<bool>,
    count: usize,
}

impl<E> Counted<E> {
    fn new(inner: E) -> Self {
        Self {
            inner,
            seen: Vec::new(),
            count: 0,
        }
    }
}

impl<X, E: Encoder<X>> Encoder<X> for Counted<E> {
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }
    fn encode(&mut self, x: &X, step: u64) -> qlearn::Result<StateId> {
        let s = self.inner.encode(x, step)?;
        let i = s.index();
        if i >= self.seen.len() {
            self.seen.resize(i + 1, false);
        }
        self.count += usize::from(!self.seen[i]);
        self.seen[i] = true;
        Ok(s)
    }
    fn quantize(&self, x: &X) -> qlearn::Result<StateId> {
        self.inner.quantize(x)
    }
}

/// The sonar bins of a tabular row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SonarBins {
    /// Qb's nine: 0-11, 12-23, ..., 84-95, 96+ cm.
    Nine,
    /// Qa's three: 0-19, 20-39, 40+ cm.
    Three,
}

impl SonarBins {
    fn bins(self) -> Result<Bins, qlearn::Error> {
        match self {
            SonarBins::Nine => Bins::uniform(12.0, 12.0, 8),
            SonarBins::Three => Bins::new(vec![20.0, 40.0]),
        }
    }
    fn count(self) -> usize {
        match self {
            SonarBins::Nine => 9,
            SonarBins::Three => 3,
        }
    }
}

/// Tabular Q-learning over bumpers x bins of every sonar: 4 x bins^sonars states (with nine
/// bins and one sonar, exactly Qb).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Tabular {
    /// The bins of each sonar.
    pub bins: SonarBins,
}

struct FanBins(Product);

impl Quantizer<NxtObservation> for FanBins {
    type Error = qlearn::Error;
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn quantize(&self, o: &NxtObservation) -> qlearn::Result<StateId> {
        let b = |i: usize| f64::from(u8::from(o.bumpers[i]));
        let mut v = vec![b(0), b(1), f64::from(o.sonar)];
        v.extend(o.side_sonars().iter().map(|&d| f64::from(d)));
        self.0.quantize(&v)
    }
}

impl OpenController for Tabular {
    fn name(&self) -> String {
        format!("Q, {} bins", self.bins.count())
    }
    fn run(
        &self,
        world: &OpenWorld,
        iterations: u64,
        seed: u64,
    ) -> Result<OpenRun, Box<dyn std::error::Error>> {
        let bumper = Bins::binary(0.5)?;
        let mut parts = vec![bumper.clone(), bumper];
        for _ in 0..world.sonars {
            parts.push(self.bins.bins()?);
        }
        let enc = Counted::new(qlearn::Fixed(FanBins(Product::new(parts)?)));
        let lr: AnySchedule = InverseTime::new(1.0, 100.0)?.into();
        let run = run_agent(enc, lr.clone(), lr, world.config(iterations)?, seed)?;
        Ok(OpenRun {
            total: run.total,
            n_states: run.encoder.n_states(),
            states_used: run.encoder.count,
            probes: Vec::new(),
        })
    }
}

/// The SOM rule of a row: Smith's (QSOM) or Touzet's (QT).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Rule {
    /// Gaussian neighbourhood, radius 3 lr.
    Smith,
    /// 0.9 at the winner, 0.4 at its Manhattan neighbours.
    Touzet,
}

/// The SOM's learning-rate schedule (the Q-learning rate and epsilon stay the study's: QSOM
/// 1/(1 + t/100), QT 0.9, so that only the map changes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum SomSchedule {
    /// The study's: QSOM lr = 1/(1 + t/100), radius 3 lr; QT a constant 0.9 / 0.4.
    Paper,
    /// lr = 1/(1 + t/tau): QSOM's Gaussian with radius 3 lr; QT's rates 0.9 / 0.4 times it.
    InverseTime(f64),
}

/// Touzet's rates times a decaying schedule (not in the study: the alternative for QT).
#[derive(Debug, Clone)]
struct DecayingTouzet {
    rates: Touzet,
    decay: InverseTime,
}

impl Neighborhood for DecayingTouzet {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let h = self.rates.kernel(step);
        let s = self.decay.value(step);
        move |d2| h(d2) * s
    }
    fn support(&self, step: u64) -> Option<f64> {
        self.rates.support(step)
    }
}

/// Q-learning over the winning unit of an online SOM, as the study's QSOM and QT, with the
/// motor components' weight and the SOM's schedule as parameters, and the map probed every
/// `probe_every` iterations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SomRow {
    /// Smith's or Touzet's rule.
    pub rule: Rule,
    /// Lattice rows x columns (the study's 6 x 6).
    pub lattice: (usize, usize),
    /// The motor components' weight, times the study's scaling 100/1800 (`None`: no motor
    /// components, the (b) variants; `Some(1.0)`: QSOMa / QTa).
    pub motor_weight: Option<f64>,
    /// The SOM's learning-rate schedule.
    pub schedule: SomSchedule,
    /// Iterations between probes of the map (0: none), each over the last so many inputs.
    pub probe_every: u64,
    /// The Q-learning side's schedules.
    pub q_schedule: QSchedule,
}

/// The Q-learning side's step size and exploration (epsilon = a quarter of a schedule, the
/// random action drawn in proportion to the Q-values, as in the study).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum QSchedule {
    /// The study's: the step size and epsilon/4 both the controller's learning rate (QSOM
    /// 1/(1 + t/100); QT 0.9, so QT explores with epsilon 0.225 for all 800 iterations).
    Paper,
    /// Both 1/(1 + t/tau).
    InverseTime(f64),
    /// The study's step size, epsilon/4 = 1/(1 + t/tau): only the exploration changes.
    Exploration(f64),
}

impl SomRow {
    /// The study's controller of `rule` with (`Some(weight)`) or without motor components, on a
    /// 6 x 6 map, probed every 100 iterations.
    pub fn study(rule: Rule, motor_weight: Option<f64>) -> Self {
        Self {
            rule,
            lattice: (6, 6),
            motor_weight,
            schedule: SomSchedule::Paper,
            probe_every: 100,
            q_schedule: QSchedule::Paper,
        }
    }

    /// The schedule's name.
    pub fn schedule_name(&self) -> String {
        match (self.rule, self.schedule) {
            (Rule::Smith, SomSchedule::Paper) => "1/(1+t/100)".into(),
            (Rule::Touzet, SomSchedule::Paper) => "constant 0.9/0.4".into(),
            (Rule::Smith, SomSchedule::InverseTime(tau)) => format!("1/(1+t/{tau})"),
            (Rule::Touzet, SomSchedule::InverseTime(tau)) => format!("0.9/0.4 x 1/(1+t/{tau})"),
        }
    }

    /// The Q-learning side's schedules' name.
    pub fn q_schedule_name(&self) -> String {
        match self.q_schedule {
            QSchedule::Paper => "Q lr and epsilon x4: the study's".into(),
            QSchedule::InverseTime(tau) => format!("Q lr and epsilon x4 1/(1+t/{tau})"),
            QSchedule::Exploration(tau) => format!("epsilon x4 1/(1+t/{tau})"),
        }
    }

    fn run_with<N: Neighborhood + Clone>(
        &self,
        neighborhood: N,
        world: &OpenWorld,
        iterations: u64,
        seed: u64,
    ) -> Result<OpenRun, Box<dyn std::error::Error>> {
        let sonars = world.sonars;
        let with_motors = self.motor_weight.is_some();
        let mut sizes = vec![("sonar", sonars), ("bumpers", 2)];
        if with_motors {
            sizes.push(("motors", 2));
        }
        let groups = InputGroups::new(&sizes)?;
        let som = Som::<f64, N>::new(
            Lattice::rectangular(self.lattice.0, self.lattice.1)?,
            groups.dim(),
            neighborhood,
        )?;
        let enc = Counted::new(ProbedSom {
            previous: som.clone(),
            som,
            groups,
            motor_weight: self.motor_weight,
            encoding: world.settings.encoding,
            every: self.probe_every,
            window: Vec::new(),
            actions: Vec::new(),
            probes: Vec::new(),
            encoded: 0,
        });
        let paper: AnySchedule = match self.rule {
            Rule::Smith => InverseTime::new(1.0, 100.0)?.into(),
            Rule::Touzet => Constant::new(0.9)?.into(),
        };
        let (lr, explore): (AnySchedule, AnySchedule) = match self.q_schedule {
            QSchedule::Paper => (paper.clone(), paper),
            QSchedule::InverseTime(tau) => {
                let s: AnySchedule = InverseTime::new(1.0, tau)?.into();
                (s.clone(), s)
            }
            QSchedule::Exploration(tau) => (paper, InverseTime::new(1.0, tau)?.into()),
        };
        let run = run_agent(enc, lr, explore, world.config(iterations)?, seed)?;
        Ok(OpenRun {
            total: run.total,
            n_states: run.encoder.n_states(),
            states_used: run.encoder.count,
            probes: run.encoder.inner.probes,
        })
    }
}

impl OpenController for SomRow {
    fn name(&self) -> String {
        let base = match (self.rule, self.motor_weight) {
            (Rule::Smith, Some(_)) => "QSOMa",
            (Rule::Smith, None) => "QSOMb",
            (Rule::Touzet, Some(_)) => "QTa",
            (Rule::Touzet, None) => "QTb",
        };
        let mut name = format!("{base} {}", self.lattice.0 * self.lattice.1);
        if let Some(w) = self.motor_weight {
            name.push_str(&format!(", motors x{w}"));
        }
        if self.schedule != SomSchedule::Paper {
            name.push_str(&format!(", SOM lr {}", self.schedule_name()));
        }
        if self.q_schedule != QSchedule::Paper {
            name.push_str(&format!(", {}", self.q_schedule_name()));
        }
        name
    }

    fn run(
        &self,
        world: &OpenWorld,
        iterations: u64,
        seed: u64,
    ) -> Result<OpenRun, Box<dyn std::error::Error>> {
        match (self.rule, self.schedule) {
            (Rule::Smith, s) => {
                let tau = match s {
                    SomSchedule::Paper => 100.0,
                    SomSchedule::InverseTime(tau) => tau,
                };
                let lr: AnySchedule = InverseTime::new(1.0, tau)?.into();
                let n: AnyNeighborhood = Gaussian::new(lr.clone(), lr.scaled(3.0)?).into();
                self.run_with(n, world, iterations, seed)
            }
            (Rule::Touzet, SomSchedule::Paper) => {
                let n: AnyNeighborhood = Touzet::default().into();
                self.run_with(n, world, iterations, seed)
            }
            (Rule::Touzet, SomSchedule::InverseTime(tau)) => {
                let n = DecayingTouzet {
                    rates: Touzet::default(),
                    decay: InverseTime::new(1.0, tau)?,
                };
                self.run_with(n, world, iterations, seed)
            }
        }
    }
}

/// The map's measures at one point of training, over the inputs of the iterations since the
/// last probe (the window). Groups are sonar (the forward and any side sonars), bumpers,
/// motors (0 where a row has no motor components).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// Iterations done.
    pub step: u64,
    /// Each group's share of the codebook's variance across the 36 units
    /// ([`Som::group_spread`], [`InputGroups::variance_shares`]).
    pub variance_share: [f64; 3],
    /// Each group's quantization error over the window, in the scaled units (percent of full
    /// scale; the motors' times their weight) ([`Som::group_quantization_error`]).
    pub quantization_error: [f64; 3],
    /// Units that won an input of the window.
    pub units_used: usize,
    /// Of those, how many differ from their nearest used unit mostly in each group
    /// ([`Som::separating_groups`]): the states spent on sonar, bumper and motor distinctions.
    pub separated_by: [usize; 3],
    /// The distinct winners among the window's inputs that follow each action (forward, left
    /// back, right back; 0 for an action not taken in the window): the states the map gives
    /// the sonar and bumper situations met after one action.
    pub units_per_action: [usize; 3],
    /// The share of the window's inputs whose winner differs from their winner under the map
    /// of the previous probe (`None` at the first probe): how far the states' meaning drifts
    /// under the Q-values attached to them.
    pub churn: Option<f64>,
}

struct ProbedSom<N> {
    som: Som<f64, N>,
    previous: Som<f64, N>,
    groups: InputGroups,
    motor_weight: Option<f64>,
    encoding: robot_model::MotorEncoding,
    every: u64,
    window: Vec<Vec<f64>>,
    actions: Vec<usize>,
    probes: Vec<Probe>,
    encoded: u64,
}

fn som_error(e: som_core::Error) -> qlearn::Error {
    qlearn::Error::Encoder(Box::new(e))
}

impl<N> ProbedSom<N> {
    /// The study's scaled input (`NxtObservation::scaled_as`), the motor components times their
    /// weight (1: the study's).
    fn input(&self, o: &NxtObservation) -> Vec<f64> {
        let mut v = o.scaled_as(self.motor_weight.is_some(), self.encoding);
        if let Some(w) = self.motor_weight {
            let n = v.len();
            for x in &mut v[n - 2..] {
                *x *= w;
            }
        }
        v
    }

    fn probe(&self) -> Result<Probe, som_core::Error> {
        let dim = self.groups.dim();
        let flat: Vec<f64> = self.window.iter().flatten().copied().collect();
        let data = som_core::Dataset::new(&flat, dim)?;
        let pad = |v: Vec<f64>| [v[0], v[1], v.get(2).copied().unwrap_or(0.0)];
        let winners = self.som.quantize_all(&data)?;
        let mut used: Vec<usize> = winners.clone();
        used.sort_unstable();
        used.dedup();
        let mut separated_by = [0usize; 3];
        for g in self
            .som
            .separating_groups(&used, &self.groups)?
            .into_iter()
            .flatten()
        {
            separated_by[g] += 1;
        }
        let mut units_per_action = [0usize; 3];
        for (a, n) in units_per_action.iter_mut().enumerate() {
            let mut w: Vec<usize> = winners
                .iter()
                .zip(&self.actions)
                .filter(|(_, b)| **b == a)
                .map(|(u, _)| *u)
                .collect();
            w.sort_unstable();
            w.dedup();
            *n = w.len();
        }
        let churn = if self.probes.is_empty() {
            None
        } else {
            let before = self.previous.quantize_all(&data)?;
            let moved = winners.iter().zip(&before).filter(|(a, b)| a != b).count();
            Some(moved as f64 / winners.len() as f64)
        };
        Ok(Probe {
            step: self.encoded,
            variance_share: pad(InputGroups::variance_shares(
                &self.som.group_spread(&self.groups)?,
            )),
            quantization_error: pad(self.som.group_quantization_error(&data, &self.groups)?),
            units_used: used.len(),
            separated_by,
            units_per_action,
            churn,
        })
    }
}

impl<N: Neighborhood + Clone> Encoder<NxtObservation> for ProbedSom<N> {
    fn n_states(&self) -> usize {
        self.som.n_units()
    }
    fn encode(&mut self, o: &NxtObservation, step: u64) -> qlearn::Result<StateId> {
        let v = self.input(o);
        let c = self.som.step(&v, step).map_err(som_error)?;
        if self.every > 0 {
            self.window.push(v);
            self.actions
                .push(crate::nxt_exp::current_action(o) as usize);
            self.encoded += 1;
            if self.encoded.is_multiple_of(self.every) {
                let p = self.probe().map_err(som_error)?;
                self.probes.push(p);
                self.previous = self.som.clone();
                self.window.clear();
                self.actions.clear();
            }
        }
        Ok(StateId::new(c))
    }
    fn quantize(&self, o: &NxtObservation) -> qlearn::Result<StateId> {
        self.som
            .best_matching_unit(&self.input(o))
            .map(StateId::new)
            .map_err(som_error)
    }
}

/// One cell of an experiment: a row in a world, over its runs.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// The row's name.
    pub row: String,
    /// The world.
    pub world: OpenWorld,
    /// The runs, seeds `seed`, `seed + 1`, ...
    pub runs: Vec<OpenRun>,
}

impl Cell {
    /// The summary of the runs' total rewards.
    pub fn totals(&self) -> Summary {
        Summary::of(&self.runs.iter().map(|r| r.total).collect::<Vec<_>>())
    }

    /// The summary of the runs' states used.
    pub fn states_used(&self) -> Summary {
        Summary::of(
            &self
                .runs
                .iter()
                .map(|r| r.states_used as f64)
                .collect::<Vec<_>>(),
        )
    }

    /// The summary over the runs of `f` of each run's probe `k` (`None` if a run lacks it or `f`
    /// gives nothing).
    pub fn probe(&self, k: usize, f: impl Fn(&Probe) -> Option<f64>) -> Option<Summary> {
        let v: Option<Vec<f64>> = self
            .runs
            .iter()
            .map(|r| r.probes.get(k).and_then(&f))
            .collect();
        v.filter(|v| !v.is_empty()).map(|v| Summary::of(&v))
    }

    /// The summary over the runs of `f` of each run's last probe.
    pub fn last_probe(&self, f: impl Fn(&Probe) -> Option<f64>) -> Option<Summary> {
        let k = self.runs.iter().map(|r| r.probes.len()).min()?;
        self.probe(k.checked_sub(1)?, f)
    }
}

/// Runs `row` in `world` `runs` times (seeds `seed`, `seed + 1`, ...), calling `tick` after each.
pub fn run_cell(
    row: &dyn OpenController,
    world: OpenWorld,
    runs: usize,
    iterations: u64,
    seed: u64,
    tick: &mut dyn FnMut(),
) -> Result<Cell, Box<dyn std::error::Error>> {
    let runs = (0..runs as u64)
        .map(|i| {
            let r = row.run(&world, iterations, seed.wrapping_add(i));
            tick();
            r
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Cell {
        row: row.name(),
        world,
        runs,
    })
}

/// The motor components' weights of the pollution question, times the study's scaling.
pub const MOTOR_WEIGHTS: [f64; 4] = [0.0, 0.25, 0.5, 1.0];

/// The SOM schedules of the pollution question, per rule, the study's among them: QSOM's
/// 1/(1 + t/tau) at tau 10 (a map that freezes ten times sooner), 100 (the study's) and 1000
/// (one that stays plastic: lr 0.56 at iteration 800 instead of 0.11); QT's constant 0.9 / 0.4
/// (the study's), and those rates times 1/(1 + t/1000) and 1/(1 + t/100) (the non-decreasing
/// rate the paper blames, made to decrease).
pub fn pollution_schedules(rule: Rule) -> [SomSchedule; 3] {
    match rule {
        Rule::Smith => [
            SomSchedule::InverseTime(10.0),
            SomSchedule::Paper,
            SomSchedule::InverseTime(1000.0),
        ],
        Rule::Touzet => [
            SomSchedule::Paper,
            SomSchedule::InverseTime(1000.0),
            SomSchedule::InverseTime(100.0),
        ],
    }
}

/// The pollution question's rows: QSOMa and QTa at each of [`MOTOR_WEIGHTS`] with each of
/// their [`pollution_schedules`] (weight 0 is the (b) variant: its motor components stay 0),
/// then QTa with the study's map and QSOM's decaying exploration ([`QSchedule::Exploration`])
/// or step size and exploration ([`QSchedule::InverseTime`]), each at 1/(1 + t/100).
pub fn pollution_rows() -> Vec<SomRow> {
    let mut rows = Vec::new();
    for rule in [Rule::Smith, Rule::Touzet] {
        for schedule in pollution_schedules(rule) {
            for w in MOTOR_WEIGHTS {
                rows.push(SomRow {
                    schedule,
                    ..SomRow::study(rule, Some(w))
                });
            }
        }
    }
    // QT explores with a constant epsilon of 0.225 (a quarter of its constant 0.9): the same
    // map with QSOM's decaying exploration alone, and with QSOM's step size and exploration.
    for q_schedule in [QSchedule::Exploration(100.0), QSchedule::InverseTime(100.0)] {
        for w in MOTOR_WEIGHTS {
            rows.push(SomRow {
                q_schedule,
                ..SomRow::study(Rule::Touzet, Some(w))
            });
        }
    }
    rows
}

/// The sonar counts of the scalability question.
pub const SONAR_COUNTS: [usize; 3] = [1, 3, 5];

/// The scalability question's rows: tabular Q with nine and with three bins per sonar, QSOMb and
/// QTb with 36 (6 x 6) and 100 (10 x 10) units (not probed).
pub fn scaling_rows() -> Vec<Box<dyn OpenController>> {
    let mut rows: Vec<Box<dyn OpenController>> = vec![
        Box::new(Tabular {
            bins: SonarBins::Nine,
        }),
        Box::new(Tabular {
            bins: SonarBins::Three,
        }),
    ];
    for rule in [Rule::Smith, Rule::Touzet] {
        for side in [6, 10] {
            rows.push(Box::new(SomRow {
                lattice: (side, side),
                probe_every: 0,
                ..SomRow::study(rule, None)
            }));
        }
    }
    rows
}

/// Every cell of `rows` x `worlds`, row by row.
pub fn run_table(
    rows: &[&dyn OpenController],
    worlds: &[OpenWorld],
    runs: usize,
    iterations: u64,
    seed: u64,
    tick: &mut dyn FnMut(),
) -> Result<Vec<Cell>, Box<dyn std::error::Error>> {
    let mut cells = Vec::new();
    for row in rows {
        for world in worlds {
            cells.push(run_cell(*row, *world, runs, iterations, seed, tick)?);
        }
    }
    Ok(cells)
}

/// The group names of a [`Probe`]'s arrays.
pub const GROUPS: [&str; 3] = ["sonar", "bumpers", "motors"];

/// A run's mean churn over its probes (`None` without two probes).
pub fn mean_churn(run: &OpenRun) -> Option<f64> {
    let c: Vec<f64> = run.probes.iter().filter_map(|p| p.churn).collect();
    (!c.is_empty()).then(|| c.iter().sum::<f64>() / c.len() as f64)
}

/// Both questions' cells.
#[derive(Debug, Clone, Serialize)]
pub struct OpenStudy {
    /// Runs per cell.
    pub runs: usize,
    /// Iterations per run.
    pub iterations: u64,
    /// The first seed.
    pub seed: u64,
    /// The pollution question: each row of [`pollution_rows`] and its cell (one sonar).
    pub pollution: Vec<(SomRow, Cell)>,
    /// The scalability question: each row of [`scaling_rows`] at each of [`SONAR_COUNTS`].
    pub scaling: Vec<Cell>,
}

/// Runs per cell: 30, or 3 for the quick form.
pub fn study_runs(quick: bool) -> usize {
    if quick { 3 } else { 30 }
}

/// The number of runs [`study`] makes.
pub fn study_size(runs: usize) -> usize {
    runs * (pollution_rows().len() + scaling_rows().len() * SONAR_COUNTS.len())
}

/// Both questions, `runs` runs per cell from `seed`, calling `tick` after each run.
pub fn study(
    runs: usize,
    iterations: u64,
    seed: u64,
    tick: &mut dyn FnMut(),
) -> Result<OpenStudy, Box<dyn std::error::Error>> {
    let one = OpenWorld::with_sonars(1);
    let pollution = pollution_rows()
        .into_iter()
        .map(|row| Ok((row, run_cell(&row, one, runs, iterations, seed, tick)?)))
        .collect::<Result<Vec<_>, Box<dyn std::error::Error>>>()?;
    let rows = scaling_rows();
    let refs: Vec<&dyn OpenController> = rows.iter().map(|r| r.as_ref()).collect();
    let worlds: Vec<OpenWorld> = SONAR_COUNTS
        .iter()
        .map(|&n| OpenWorld::with_sonars(n))
        .collect();
    let scaling = run_table(&refs, &worlds, runs, iterations, seed, tick)?;
    Ok(OpenStudy {
        runs,
        iterations,
        seed,
        pollution,
        scaling,
    })
}

fn cell_text(s: Option<Summary>, decimals: usize) -> String {
    s.map_or_else(|| "-".into(), |s| s.mean_ci(decimals))
}

/// The head of a Markdown table: `lead`, the `n_lead` first cells ("| a | b |"), then the cells
/// `column` writes for each of `items` (`per_item` cells each, " x | y |"), and the separator
/// line under them all.
fn table_head<T>(
    lead: &str,
    n_lead: usize,
    items: &[T],
    per_item: usize,
    column: impl Fn(&T) -> String,
) -> String {
    let mut out = String::from(lead);
    for item in items {
        out.push_str(&column(item));
    }
    out.push_str("\n|");
    out.push_str(&"---|".repeat(n_lead + per_item * items.len()));
    out.push('\n');
    out
}

/// The pollution question's total rewards: a line per controller and SOM schedule, a column
/// per motor weight, mean [95% interval].
pub fn pollution_table(study: &OpenStudy) -> String {
    let mut out = table_head(
        "| controller | SOM learning rate (Q side if not the study's) |",
        2,
        &MOTOR_WEIGHTS,
        1,
        |w| format!(" motors x{w} |"),
    );
    for chunk in study.pollution.chunks(MOTOR_WEIGHTS.len()) {
        // pollution_rows: the weights vary fastest.
        let (row, _) = &chunk[0];
        let base = if row.rule == Rule::Smith {
            "QSOMa"
        } else {
            "QTa"
        };
        let q = if row.q_schedule == QSchedule::Paper {
            String::new()
        } else {
            format!("; {}", row.q_schedule_name())
        };
        out.push_str(&format!("| {base} | {}{q} |", row.schedule_name()));
        for (_, cell) in chunk {
            out.push_str(&format!(" {} |", cell.totals().mean_ci(1)));
        }
        out.push('\n');
    }
    out
}

/// The pollution question's measures of the map at the last probe (iteration 800 for the
/// study's runs), a line per setting: mean [95% interval] over the runs.
pub fn mechanism_table(study: &OpenStudy) -> String {
    let mut out = String::from(
        "| setting | total | states used (run) | sonar QE | motor QE | sonar var. share | motor var. share | units used | units after forward | sep. by sonar | sep. by bumpers | sep. by motors | churn |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (row, cell) in &study.pollution {
        let f = |g: &dyn Fn(&Probe) -> Option<f64>, d| cell_text(cell.last_probe(g), d);
        let churn: Option<Vec<f64>> = cell.runs.iter().map(mean_churn).collect();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            row.name(),
            cell.totals().mean_ci(1),
            cell.states_used().mean_ci(1),
            f(&|p| Some(p.quantization_error[0]), 2),
            f(&|p| Some(p.quantization_error[2]), 2),
            f(&|p| Some(p.variance_share[0]), 3),
            f(&|p| Some(p.variance_share[2]), 3),
            f(&|p| Some(p.units_used as f64), 1),
            f(&|p| Some(p.units_per_action[0] as f64), 1),
            f(&|p| Some(p.separated_by[0] as f64), 1),
            f(&|p| Some(p.separated_by[1] as f64), 1),
            f(&|p| Some(p.separated_by[2] as f64), 1),
            cell_text(churn.filter(|c| !c.is_empty()).map(|c| Summary::of(&c)), 3),
        ));
    }
    out
}

/// Pearson's correlation of `x` and `y` (`None` for fewer than 3 pairs or no variance).
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    let (mx, my) = (
        x[..n].iter().sum::<f64>() / n as f64,
        y[..n].iter().sum::<f64>() / n as f64,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x[..n].iter().zip(&y[..n]) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// The measures of a run that [`correlation_table`] correlates with its total reward: at the
/// last probe, sonar QE, motor variance share, units used, units after forward, units told
/// apart by the sonar; over the run, states used and the mean churn.
fn run_measures(r: &OpenRun) -> Option<[f64; 7]> {
    let p = r.probes.last()?;
    Some([
        p.quantization_error[0],
        p.variance_share[2],
        p.units_used as f64,
        p.units_per_action[0] as f64,
        p.separated_by[0] as f64,
        r.states_used as f64,
        mean_churn(r)?,
    ])
}

/// For each rule, the correlation between a run's total reward and each of its measures, over
/// all its pollution runs (pooled: across settings, so it mixes the settings' effects) and
/// within settings (each run's values minus its cell's means: what varies from seed to seed
/// under one setting).
pub fn correlation_table(study: &OpenStudy) -> String {
    let mut out = String::from(
        "| runs | n | sonar QE | motor var. share | units used | units after forward | sep. by sonar | states used (run) | churn |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for (rule, name) in [(Rule::Smith, "QSOMa"), (Rule::Touzet, "QTa")] {
        // Per cell: (total, measures) of each run.
        let cells: Vec<Vec<(f64, [f64; 7])>> = study
            .pollution
            .iter()
            .filter(|(r, _)| r.rule == rule)
            .map(|(_, c)| {
                c.runs
                    .iter()
                    .filter_map(|r| run_measures(r).map(|m| (r.total, m)))
                    .collect()
            })
            .collect();
        for centred in [false, true] {
            let mut totals = Vec::new();
            let mut measures: Vec<Vec<f64>> = vec![Vec::new(); 7];
            for cell in cells.iter().filter(|c| !c.is_empty()) {
                let n = cell.len() as f64;
                let mt = if centred {
                    cell.iter().map(|(t, _)| t).sum::<f64>() / n
                } else {
                    0.0
                };
                for (t, m) in cell {
                    totals.push(t - mt);
                    for (k, v) in measures.iter_mut().enumerate() {
                        let mk = if centred {
                            cell.iter().map(|(_, m)| m[k]).sum::<f64>() / n
                        } else {
                            0.0
                        };
                        v.push(m[k] - mk);
                    }
                }
            }
            let cellsr: Vec<String> = measures
                .iter()
                .map(|v| pearson(&totals, v).map_or_else(|| "-".into(), |c| format!("{c:.2}")))
                .collect();
            out.push_str(&format!(
                "| {name}, {} | {} | {} |\n",
                if centred {
                    "within settings"
                } else {
                    "all settings pooled"
                },
                totals.len(),
                cellsr.join(" | ")
            ));
        }
    }
    out
}

/// The scalability question: a line per row, for each sonar count the mean total reward and
/// the mean states used (of the states the row has), mean [95% interval].
pub fn scaling_table(study: &OpenStudy) -> String {
    let mut out = table_head("| controller |", 1, &SONAR_COUNTS, 2, |n| {
        format!(" {n} sonar(s): total | states used / states |")
    });
    for chunk in study.scaling.chunks(SONAR_COUNTS.len()) {
        out.push_str(&format!("| {} |", chunk[0].row));
        for cell in chunk {
            out.push_str(&format!(
                " {} | {} / {} |",
                cell.totals().mean_ci(1),
                cell.states_used().mean_ci(1),
                cell.runs.first().map_or(0, |r| r.n_states)
            ));
        }
        out.push('\n');
    }
    out
}

/// The study's numbers as JSON: per cell the row, the world, the summaries of the totals and
/// states used, and (pollution) of every measure at every probe.
pub fn json(study: &OpenStudy) -> serde_json::Value {
    let probes = |cell: &Cell| -> Vec<serde_json::Value> {
        let k = cell.runs.iter().map(|r| r.probes.len()).min().unwrap_or(0);
        (0..k)
            .map(|i| {
                let g = |f: &dyn Fn(&Probe) -> Option<f64>| cell.probe(i, f);
                serde_json::json!({
                    "step": cell.runs[0].probes[i].step,
                    "variance_share": (0..3).map(|j| g(&|p| Some(p.variance_share[j]))).collect::<Vec<_>>(),
                    "quantization_error": (0..3).map(|j| g(&|p| Some(p.quantization_error[j]))).collect::<Vec<_>>(),
                    "units_used": g(&|p| Some(p.units_used as f64)),
                    "separated_by": (0..3).map(|j| g(&|p| Some(p.separated_by[j] as f64))).collect::<Vec<_>>(),
                    "units_per_action": (0..3).map(|j| g(&|p| Some(p.units_per_action[j] as f64))).collect::<Vec<_>>(),
                    "churn": g(&|p| p.churn),
                })
            })
            .collect()
    };
    let cell_json = |cell: &Cell| {
        serde_json::json!({
            "row": cell.row,
            "sonars": cell.world.sonars,
            "n_states": cell.runs.first().map_or(0, |r| r.n_states),
            "totals": cell.totals(),
            "states_used": cell.states_used(),
            "probes": probes(cell),
        })
    };
    serde_json::json!({
        "runs": study.runs,
        "iterations": study.iterations,
        "seeds": [study.seed, study.seed.wrapping_add(study.runs as u64 - 1)],
        "settings": NxtSettings::paper(),
        "fan_spacing_deg": FAN_SPACING_DEG,
        "groups": GROUPS,
        "pollution": study.pollution.iter().map(|(row, cell)| {
            let mut v = cell_json(cell);
            v["setting"] = serde_json::json!(row);
            v["schedule"] = serde_json::json!(row.schedule_name());
            v
        }).collect::<Vec<_>>(),
        "scaling": study.scaling.iter().map(cell_json).collect::<Vec<_>>(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nxt_exp::{Controller, run_controller};

    #[test]
    fn the_study_rows_give_the_study_controllers_totals_bit_for_bit() {
        let world = OpenWorld::with_sonars(1);
        let cases: [(&dyn OpenController, Controller); 4] = [
            (
                &Tabular {
                    bins: SonarBins::Nine,
                },
                Controller::Qb,
            ),
            (&SomRow::study(Rule::Smith, Some(1.0)), Controller::QSomA),
            (&SomRow::study(Rule::Smith, None), Controller::QSomB),
            (&SomRow::study(Rule::Touzet, Some(1.0)), Controller::QTa),
        ];
        for (row, c) in cases {
            let ours = row.run(&world, 300, 7).unwrap();
            let theirs = run_controller(c, 300, 7).unwrap();
            assert_eq!(
                ours.total.to_bits(),
                theirs.total.to_bits(),
                "{}",
                row.name()
            );
        }
        // Motor weight 0: the motor components stay 0 in input and map, so QSOMa is QSOMb.
        let zero = SomRow::study(Rule::Smith, Some(0.0))
            .run(&world, 300, 7)
            .unwrap();
        let b = run_controller(Controller::QSomB, 300, 7).unwrap();
        assert_eq!(zero.total.to_bits(), b.total.to_bits());
        assert!(zero.probes.iter().all(|p| p.variance_share[2] == 0.0));
    }

    #[test]
    fn probes_measure_the_map_every_hundred_iterations() {
        let world = OpenWorld::with_sonars(1);
        let run = SomRow::study(Rule::Smith, Some(1.0))
            .run(&world, 300, 3)
            .unwrap();
        assert_eq!(run.probes.len(), 3);
        assert_eq!(run.probes[0].churn, None);
        for p in &run.probes {
            let s: f64 = p.variance_share.iter().sum();
            assert!((s - 1.0).abs() < 1e-9 || s == 0.0, "{p:?}");
            assert!(p.units_used >= 1 && p.units_used <= 36);
            assert!(p.separated_by.iter().sum::<usize>() <= p.units_used);
            assert!(
                p.quantization_error
                    .iter()
                    .all(|e| e.is_finite() && *e >= 0.0)
            );
        }
        assert!(
            run.probes[1]
                .churn
                .is_some_and(|c| (0.0..=1.0).contains(&c))
        );
        assert!(run.states_used >= 1 && run.states_used <= 36);
    }

    #[test]
    fn a_table_head_has_its_cells_and_one_rule_cell_each() {
        let head = table_head("| row |", 1, &[1, 3], 2, |n| format!(" {n}: a | {n}: b |"));
        assert_eq!(
            head,
            "| row | 1: a | 1: b | 3: a | 3: b |\n|---|---|---|---|---|\n"
        );
        let head = table_head("| a | b |", 2, &[0.5], 1, |w| format!(" x{w} |"));
        assert_eq!(head, "| a | b | x0.5 |\n|---|---|---|\n");
    }

    #[test]
    fn a_small_study_fills_every_table_row_and_the_json() {
        let study = study(2, 200, 5, &mut || {}).unwrap();
        assert_eq!(study.pollution.len(), pollution_rows().len());
        assert_eq!(
            study.scaling.len(),
            scaling_rows().len() * SONAR_COUNTS.len()
        );
        let lines = |t: String| t.lines().count();
        // Header and rule, then a line per schedule (4 weights each), per setting, per rule and
        // pooling, per scaling row.
        assert_eq!(
            lines(pollution_table(&study)),
            2 + pollution_rows().len() / 4
        );
        assert_eq!(lines(mechanism_table(&study)), 2 + pollution_rows().len());
        assert_eq!(lines(correlation_table(&study)), 2 + 4);
        assert_eq!(lines(scaling_table(&study)), 2 + scaling_rows().len());
        let v = json(&study);
        assert_eq!(
            v["pollution"].as_array().map(Vec::len),
            Some(study.pollution.len())
        );
        assert_eq!(
            v["pollution"][0]["probes"].as_array().map(Vec::len),
            Some(2)
        );
        // The same seeds, the same numbers.
        let again = json(&super::study(2, 200, 5, &mut || {}).unwrap());
        assert_eq!(v, again);
        assert_eq!(
            pearson(&[1.0, 2.0, 3.0], &[2.0, 4.0, 6.5]).map(|r| r > 0.99),
            Some(true)
        );
        assert_eq!(pearson(&[1.0, 1.0, 1.0], &[2.0, 4.0, 6.0]), None);
    }

    #[test]
    fn a_fan_of_sonars_multiplies_the_tabular_states() {
        let tab = Tabular {
            bins: SonarBins::Three,
        };
        let one = tab.run(&OpenWorld::with_sonars(1), 50, 1).unwrap();
        let three = tab.run(&OpenWorld::with_sonars(3), 50, 1).unwrap();
        assert_eq!((one.n_states, three.n_states), (12, 108));
        let som = SomRow {
            lattice: (10, 10),
            ..SomRow::study(Rule::Touzet, None)
        }
        .run(&OpenWorld::with_sonars(5), 50, 1)
        .unwrap();
        assert_eq!(som.n_states, 100);
        assert!(som.states_used <= 51);
    }
}
