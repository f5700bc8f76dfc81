//! The Ko et al. experiment: Q-learning in the Ko world until the goal is reached, then the SVM
//! generalization and its measures.

use crate::error::{Error, Result};
use crate::{Generalizer, LabelRule, Selection, SensorClassifier, SvmParams, TrainingSet};
use qlearn::{
    Adaptive, Agent, EpisodeEnd, EpsilonGreedy, QLearning, QTable, Rewards, StepSize, run_episode,
};
use rand::SeedableRng;
use rand::{Rng, RngExt};
use robot_model::{KoConfig, KoObservation, KoWorld, Pose};
use somrl_traits::{
    ActionId, ActionValues, AdaptiveQuantizer, Constant, Environment, InvalidParameter, Quantizer,
    StateId, param,
};
use std::collections::{HashMap, VecDeque};
use std::f64::consts::{FRAC_PI_2, PI};

/// States discovered on the way: each grid cell gets a state the first time the robot is in it
/// (Ko et al.: "When the mobile robot explore environment, it can find new state").
#[derive(Debug, Clone, Default)]
pub struct CellDiscovery {
    state_of: HashMap<usize, usize>,
    cells: Vec<StateId>,
    visits: Vec<u64>,
}

impl CellDiscovery {
    /// The cell of each discovered state, in order of discovery.
    pub fn cells(&self) -> &[StateId] {
        &self.cells
    }

    /// How many observations fell in each discovered state while learning (the start of each
    /// episode and the landing of each step), in order of discovery.
    pub fn visits(&self) -> &[u64] {
        &self.visits
    }

    /// The state of a cell, if it was discovered.
    pub fn state(&self, cell: StateId) -> Option<StateId> {
        self.state_of.get(&cell.index()).map(|s| StateId::new(*s))
    }
}

impl Quantizer<KoObservation> for CellDiscovery {
    type Error = Error;
    fn n_states(&self) -> usize {
        self.cells.len()
    }
    fn quantize(&self, x: &KoObservation) -> Result<StateId> {
        self.state(x.cell).ok_or(Error::UnknownState {
            cell: x.cell.index(),
        })
    }
}

impl AdaptiveQuantizer<KoObservation> for CellDiscovery {
    fn adapt(&mut self, x: &KoObservation, _step: u64) -> Result<StateId> {
        let next = self.cells.len();
        let s = *self.state_of.entry(x.cell.index()).or_insert(next);
        if s == next {
            self.cells.push(x.cell);
            self.visits.push(0);
        }
        self.visits[s] = self.visits[s].saturating_add(1);
        Ok(StateId::new(s))
    }
}

/// Where the learning episodes start and when the SVMs are fitted.
///
/// The paper says only "after one episode that is achieved the goal, Q values are generalized by
/// using SVM", and its robot starts where it is put; it does not say how many episodes come
/// before the fitting. Both readings are offered so that they can be compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KoProtocol {
    /// The paper's, read literally: every episode from the world's start, the SVMs fitted as soon
    /// as one episode has reached the goal (`random_starts` off, `episodes_after_goal` 0).
    Paper,
    /// Exploring starts: each episode from a random free pose, and 1,000 more episodes after the
    /// first that reaches the goal before the fitting (`random_starts` on,
    /// `episodes_after_goal` 1,000), so that the discovered states cover the arena and the table
    /// has seen each cell from everywhere around it. Not the paper's protocol.
    ExploringStarts,
}

/// The experiment's settings. Common to both protocols ([`KoProtocol`]): Q-learning with alpha
/// 0.2, gamma 0.95, epsilon-greedy 0.1, Q starting at 0, episodes of at most 200 steps; labels by
/// [`LabelRule::Greedy`]; an RBF SVM with C = 100, gamma = 20 on the standardized (x, y) of the cell
/// centres ([`features`]); 5-fold cross-validation; 100 random start poses for the
/// policy measures, each allowed 200 steps.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct KoExperiment {
    /// The world.
    pub world: KoConfig,
    /// Q-learning step size.
    pub alpha: f64,
    /// Discount.
    pub gamma: f64,
    /// Exploration.
    pub epsilon: f64,
    /// Start each learning episode at a random place (else at the world's start).
    pub random_starts: bool,
    /// With `random_starts`: at the centre of a random free cell (else anywhere free).
    pub grid_starts: bool,
    /// Episodes after the first that reaches the goal, before the SVMs are fitted.
    pub episodes_after_goal: u64,
    /// Give up if the goal and `episodes_after_goal` more are not done after this many episodes
    /// (at most [`KoExperiment::MAX_EPISODES`]).
    pub max_episodes: u64,
    /// How labels come from Q.
    pub rule: LabelRule,
    /// The SVMs' parameters.
    pub params: SvmParams,
    /// Folds of the held-out agreement.
    pub folds: usize,
    /// Random start poses for the policy measures (1 to [`KoExperiment::MAX_STARTS`]).
    pub starts: usize,
    /// Steps allowed in each learning episode and from each start (1 to
    /// [`KoExperiment::MAX_STEPS`]).
    pub max_steps: u64,
}

impl KoExperiment {
    /// The most learning episodes a run may be given.
    pub const MAX_EPISODES: u64 = 10_000_000;
    /// The most random start poses of the policy measures.
    pub const MAX_STARTS: usize = 1_000_000;
    /// The most steps of an episode or a policy run.
    pub const MAX_STEPS: u64 = 1_000_000;
    /// The most checkpoints of [`run_ko_checkpoints`].
    pub const MAX_CHECKPOINTS: usize = 1_000;
    /// The most grid cells of a world the experiment measures (2^16; the paper's has 100): the
    /// measures build a model of every cell's moves, iterate values over it and run the SVM
    /// policy from every free cell, so their cost grows with the cells (a world of
    /// `KoWorld::MAX_CELLS` would have asked for about 96 GiB).
    pub const MAX_MEASURED_CELLS: usize = 1 << 16;

    /// The paper's protocol ([`KoProtocol::Paper`]) with the settings described on the type.
    ///
    /// # Errors
    ///
    /// Never with the built-in values; the error type is that of [`KoConfig::paper`].
    pub fn paper() -> Result<Self> {
        Self::with_protocol(KoProtocol::Paper)
    }

    /// Exploring starts ([`KoProtocol::ExploringStarts`]) with the settings described on the
    /// type: the settings of the experiment before the paper's protocol was offered.
    ///
    /// # Errors
    ///
    /// As [`KoExperiment::paper`].
    pub fn exploring_starts() -> Result<Self> {
        Self::with_protocol(KoProtocol::ExploringStarts)
    }

    /// The settings described on the type under `protocol`.
    ///
    /// # Errors
    ///
    /// As [`KoExperiment::paper`].
    pub fn with_protocol(protocol: KoProtocol) -> Result<Self> {
        let (random_starts, episodes_after_goal) = match protocol {
            KoProtocol::Paper => (false, 0),
            KoProtocol::ExploringStarts => (true, 1_000),
        };
        Ok(Self {
            world: KoConfig::paper()?,
            alpha: 0.2,
            gamma: 0.95,
            epsilon: 0.1,
            random_starts,
            grid_starts: false,
            episodes_after_goal,
            max_episodes: 5_000,
            rule: LabelRule::Greedy,
            params: SvmParams::new(100.0, crate::Kernel::Rbf { gamma: 20.0 })?,
            folds: 5,
            starts: 100,
            max_steps: 200,
        })
    }

    /// Checks the counts that bound a run's cost (the learning parameters are checked by the
    /// learner, the SVM parameters by the SVMs).
    fn validate(&self) -> Result<()> {
        let (episodes, after, starts, steps) = (
            self.max_episodes,
            self.episodes_after_goal,
            self.starts,
            self.max_steps,
        );
        param::check(
            "max_episodes",
            episodes as f64,
            (1..=Self::MAX_EPISODES).contains(&episodes),
            "1 to 10,000,000 episodes",
        )?;
        param::check(
            "episodes_after_goal",
            after as f64,
            after < episodes,
            "fewer episodes than max_episodes",
        )?;
        param::check(
            "starts",
            starts as f64,
            (1..=Self::MAX_STARTS).contains(&starts),
            "1 to 1,000,000 start poses",
        )?;
        param::check(
            "max_steps",
            steps as f64,
            (1..=Self::MAX_STEPS).contains(&steps),
            "1 to 1,000,000 steps",
        )?;
        Ok(())
    }
}

/// What the experiment measured.
///
/// "Free" cells are those whose centre the robot's body fits in, outside the goal; "unvisited"
/// ones were never discovered while learning, so no Q-value exists there and only the SVMs can
/// act. The optimal actions of a cell are those of highest value in the cell-centre model: value
/// iteration with the experiment's gamma over the world's moves from each free cell's centre,
/// the landing pose standing for its cell (ties within 1e-9 all count).
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct KoResult {
    /// The learned table over the discovered states.
    pub table: QTable,
    /// The cell of each discovered state.
    pub cells: Vec<StateId>,
    /// The observations of each discovered state while learning ([`CellDiscovery::visits`]).
    pub visits: Vec<u64>,
    /// The SVM generalization.
    pub generalizer: Generalizer,
    /// The good/bad classifier of the sensor readings (IR x3, temperature, touch).
    pub classifier: SensorClassifier,
    /// The episode (1-based) that first reached the goal.
    pub first_goal_episode: u64,
    /// Learning episodes in all.
    pub episodes: u64,
    /// Fraction of discovered states where the SVMs' best action is a +1 (greedy) action.
    pub visited_agreement: f64,
    /// The same on held-out states, by cross-validation.
    pub heldout_agreement: f64,
    /// Fraction of the random starts from which the SVM policy reaches the goal.
    pub svm_success_rate: f64,
    /// The same for the tabular greedy policy (a start in a never-discovered cell fails).
    pub tabular_success_rate: f64,
    /// Mean steps of the SVM policy's successful runs (NaN if none succeeded).
    pub svm_mean_path: f64,
    /// Mean steps of the tabular policy's successful runs (NaN if none succeeded).
    pub tabular_mean_path: f64,
    /// Mean shortest path (breadth-first over the world's moves) from the same starts.
    pub shortest_mean_path: f64,
    /// Fraction of the classifier's training readings it classifies right.
    pub classifier_accuracy: f64,
    /// The random start poses used.
    pub start_poses: Vec<Pose>,
    /// Steps of the SVM policy from the world's start, if it reached the goal.
    pub start_svm_steps: Option<u64>,
    /// Steps of the tabular greedy policy from the world's start, if it reached the goal.
    pub start_tabular_steps: Option<u64>,
    /// Free cells.
    pub free_cells: usize,
    /// Free cells never visited while learning.
    pub unvisited_cells: usize,
    /// Fraction of the visited free cells from whose centre the SVM policy reaches the goal.
    pub visited_cell_success_rate: Option<f64>,
    /// Fraction of the unvisited free cells from whose centre the SVM policy reaches the goal
    /// (`None` when every free cell was visited).
    pub unvisited_cell_success_rate: Option<f64>,
    /// Fraction of the visited free cells where the SVMs' best action at the centre is optimal.
    pub visited_optimal_agreement: Option<f64>,
    /// The same on the unvisited free cells (`None` when every free cell was visited).
    pub unvisited_optimal_agreement: Option<f64>,
    /// Fraction of the visited free cells where the table's greedy action is optimal.
    pub tabular_optimal_agreement: Option<f64>,
}

/// The (x, y) of a pose scaled to [0, 1] by the arena's size: the generalizer's features.
pub fn features(config: &KoConfig, x: f64, y: f64) -> Vec<f64> {
    vec![x / config.arena.width(), y / config.arena.height()]
}

fn random_start<R: Rng + ?Sized>(config: &KoConfig, rng: &mut R) -> Result<Pose> {
    for _ in 0..10_000 {
        let (x, y) = (
            rng.random::<f64>() * config.arena.width(),
            rng.random::<f64>() * config.arena.height(),
        );
        let p = Pose::new(x, y, 0.0)?;
        if config.arena.circle_fits(&p.position(), config.radius)
            && !config.goal.contains(&p.position())
        {
            return Ok(p);
        }
    }
    Err(Error::from(InvalidParameter::new(
        "world",
        0.0,
        "an arena with free room for the robot",
    )))
}

/// The centre of a random cell where the body fits (outside the goal): the learning episodes'
/// exploring starts, on the grid the robot moves on, so that each cell's moves are the same
/// every time it is visited.
fn random_cell_centre<R: Rng + ?Sized>(world: &KoWorld, rng: &mut R) -> Result<Pose> {
    let cfg = world.config();
    for _ in 0..10_000 {
        let cell = StateId::new(rng.random_range(0..world.n_cells()));
        let c = world.cell_centre(cell);
        if cfg.arena.circle_fits(&c, cfg.radius) && !cfg.goal.contains(&c) {
            return Ok(Pose::new(c.x, c.y, 0.0)?);
        }
    }
    Err(Error::from(InvalidParameter::new(
        "world",
        0.0,
        "an arena with a free cell for the robot",
    )))
}

/// Runs a policy from `start` until the goal or `max_steps`; returns the steps if it succeeded.
/// `act` must depend on the position alone (both policies here do): the world's moves do too,
/// so a run back at a position it was in loops forever and is stopped there as a failure (the
/// same answer as running out the steps, without the cost).
fn run_policy(
    world: &mut KoWorld,
    start: Pose,
    max_steps: u64,
    mut act: impl FnMut(&KoObservation) -> Option<ActionId>,
) -> Result<Option<u64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0); // the world draws nothing
    let mut obs = world.reset_at(start)?;
    let mut been = std::collections::HashSet::new();
    for step in 1..=max_steps {
        if !been.insert((obs.pose.x().to_bits(), obs.pose.y().to_bits())) {
            return Ok(None);
        }
        let Some(a) = act(&obs) else {
            return Ok(None);
        };
        let s = world.step(a, &mut rng)?;
        if s.terminated {
            return Ok(Some(step));
        }
        obs = s.observation;
    }
    Ok(None)
}

/// The fewest steps from `start` to the goal, by breadth-first search over the world's moves.
fn shortest_path(world: &mut KoWorld, start: Pose, max_steps: u64) -> Result<Option<u64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    let key = |p: &Pose| ((p.x() * 1e6).round() as i64, (p.y() * 1e6).round() as i64);
    let mut seen = HashMap::new();
    let mut queue = VecDeque::new();
    seen.insert(key(&start), 0u64);
    queue.push_back((start, 0u64));
    while let Some((p, d)) = queue.pop_front() {
        if d >= max_steps {
            continue;
        }
        for a in 0..4 {
            world.reset_at(p)?;
            let s = world.step(ActionId::new(a), &mut rng)?;
            if s.terminated {
                return Ok(Some(d + 1));
            }
            let q = s.observation.pose;
            if let std::collections::hash_map::Entry::Vacant(e) = seen.entry(key(&q)) {
                e.insert(d + 1);
                queue.push_back((q, d + 1));
            }
        }
    }
    Ok(None)
}

/// The learner of the Ko experiment.
type KoAgent = Agent<Adaptive<CellDiscovery>, EpsilonGreedy<Constant>, QLearning, Constant>;

/// The learning so far: the world, the agent, the episodes run and the first to reach the goal.
struct Learning {
    world: KoWorld,
    agent: KoAgent,
    episodes: u64,
    first_goal: Option<u64>,
}

impl Learning {
    fn new(exp: &KoExperiment) -> Result<Self> {
        exp.validate()?;
        let agent = Agent::new(
            Adaptive(CellDiscovery::default()),
            EpsilonGreedy::new(Constant::new(exp.epsilon).map_err(qlearn::Error::from)?)?,
            QLearning::default(),
            StepSize::Global(Constant::new(exp.alpha).map_err(qlearn::Error::from)?),
            exp.gamma,
            QTable::new(0, 4, 0.0)?,
        )?;
        let world = KoWorld::new(exp.world.clone())?;
        if world.n_cells() > KoExperiment::MAX_MEASURED_CELLS {
            return Err(Error::from(InvalidParameter::new(
                "world cells",
                world.n_cells() as f64,
                "a world of at most 2^16 cells (KoExperiment::MAX_MEASURED_CELLS)",
            )));
        }
        Ok(Self {
            world,
            agent,
            episodes: 0,
            first_goal: None,
        })
    }

    /// Learns until the goal was reached and `after_goal` more episodes were run.
    fn until<R: Rng + ?Sized>(
        &mut self,
        exp: &KoExperiment,
        after_goal: u64,
        rng: &mut R,
    ) -> Result<()> {
        // Saturating: a target beyond u64 is beyond max_episodes too, and fails below.
        while self
            .first_goal
            .is_none_or(|g| self.episodes < g.saturating_add(after_goal))
        {
            if self.episodes >= exp.max_episodes {
                return Err(Error::from(InvalidParameter::new(
                    "max_episodes",
                    exp.max_episodes as f64,
                    "enough episodes to reach the goal and run episodes_after_goal more",
                )));
            }
            let ep = if exp.random_starts {
                let start = if exp.grid_starts {
                    random_cell_centre(&self.world, rng)?
                } else {
                    random_start(&exp.world, rng)?
                };
                self.world.reset_at(start)?;
                let mut env = Restarting {
                    world: &mut self.world,
                    start,
                };
                run_episode(
                    &mut env,
                    &mut self.agent,
                    exp.max_steps,
                    Rewards::Total,
                    rng,
                )?
            } else {
                run_episode(
                    &mut self.world,
                    &mut self.agent,
                    exp.max_steps,
                    Rewards::Total,
                    rng,
                )?
            };
            self.episodes += 1;
            if ep.end == EpisodeEnd::Terminated && self.first_goal.is_none() {
                self.first_goal = Some(self.episodes);
            }
        }
        Ok(())
    }
}

/// Runs the experiment (see [`KoExperiment`]): learning until the goal was reached and
/// `episodes_after_goal` more episodes were run, then the SVMs and the measures of [`KoResult`].
/// Everything comes from `rng`: its first draw seeds the measures' own generator (the
/// cross-validation folds and the random start poses), the learning draws the rest, so that the
/// measures at any number of episodes use the same start poses ([`run_ko_checkpoints`]).
///
/// # Errors
///
/// [`Error::InvalidParameter`] for counts out of the ranges on [`KoExperiment`]'s fields, or
/// when `max_episodes` episodes are not enough; errors of the learner, the world and the SVMs
/// (e.g. [`Error::SingleClass`] when the labels of an action are all alike).
pub fn run_ko<R: Rng + ?Sized>(exp: &KoExperiment, rng: &mut R) -> Result<KoResult> {
    let measure_seed = rng.next_u64();
    let mut learning = Learning::new(exp)?;
    learning.until(exp, exp.episodes_after_goal, rng)?;
    measure(exp, &mut learning, measure_seed, &mut None)
}

/// The experiment measured at several numbers of episodes after the first that reaches the
/// goal, in one learning run: entry `i` is what [`run_ko`] gives, bit for bit, with
/// `episodes_after_goal = after_goal[i]` and the same `rng` state (every measure draws from a
/// generator seeded by `rng`'s first draw, and the learning goes on with `rng`).
/// `exp.episodes_after_goal` is ignored. The cost is one learning run to the largest entry plus
/// one measure per entry.
///
/// # Errors
///
/// As [`run_ko`], and [`Error::InvalidParameter`] if an entry is not below `max_episodes` or
/// there are more than [`KoExperiment::MAX_CHECKPOINTS`] entries.
pub fn run_ko_checkpoints<R: Rng + ?Sized>(
    exp: &KoExperiment,
    after_goal: &[u64],
    rng: &mut R,
) -> Result<Vec<KoResult>> {
    if after_goal.len() > KoExperiment::MAX_CHECKPOINTS {
        return Err(Error::from(InvalidParameter::new(
            "after_goal",
            after_goal.len() as f64,
            "at most 1,000 checkpoints",
        )));
    }
    let measure_seed = rng.next_u64();
    let mut order: Vec<usize> = (0..after_goal.len()).collect();
    order.sort_by_key(|i| after_goal[*i]);
    let (mut learning, mut shortest) = (None, None);
    let mut out: Vec<Option<KoResult>> = vec![None; after_goal.len()];
    for i in order {
        let mut e = exp.clone();
        e.episodes_after_goal = after_goal[i];
        let l = match &mut learning {
            Some(l) => l,
            None => learning.insert(Learning::new(&e)?),
        };
        e.validate()?;
        l.until(&e, e.episodes_after_goal, rng)?;
        out[i] = Some(measure(&e, l, measure_seed, &mut shortest)?);
    }
    Ok(out.into_iter().flatten().collect())
}

/// A free cell's moves from its centre: per action, the reward and the landing cell (`None` at
/// the goal).
type CellMoves = [(f64, Option<usize>); 4];

/// The moves from every free cell's centre (`None` for cells that are not free).
fn cell_model(world: &mut KoWorld) -> Result<Vec<Option<CellMoves>>> {
    let mut quiet = rand::rngs::StdRng::seed_from_u64(0); // the world draws nothing
    let cfg = world.config().clone();
    let mut model = Vec::new();
    model.try_reserve_exact(world.n_cells()).map_err(|_| {
        Error::from(InvalidParameter::new(
            "world cells",
            world.n_cells() as f64,
            "a cell model that fits in memory",
        ))
    })?;
    for cell in 0..world.n_cells() {
        let c = world.cell_centre(StateId::new(cell));
        if cfg.goal.contains(&c) || world.reset_at(Pose::new(c.x, c.y, 0.0)?).is_err() {
            model.push(None);
            continue;
        }
        let mut moves = [(0.0, None); 4];
        for (a, m) in moves.iter_mut().enumerate() {
            world.reset_at(Pose::new(c.x, c.y, 0.0)?)?;
            let s = world.step(ActionId::new(a), &mut quiet)?;
            let landing = world.cell_of(&s.observation.pose.position()).index();
            *m = (s.reward, (!s.terminated).then_some(landing));
        }
        model.push(Some(moves));
    }
    Ok(model)
}

/// The optimal actions of each free cell of `model` under discount `gamma` (value iteration to
/// a change below 1e-12, at most 100,000 sweeps; ties within 1e-9).
fn optimal_actions(model: &[Option<CellMoves>], gamma: f64) -> Vec<Option<[bool; 4]>> {
    let q = |v: &[f64], moves: &CellMoves, a: usize| {
        let (r, next) = moves[a];
        r + next.map_or(0.0, |n| gamma * v[n])
    };
    let mut v = vec![0.0f64; model.len()];
    for _ in 0..100_000 {
        let mut change = 0.0f64;
        for (cell, moves) in model.iter().enumerate() {
            if let Some(m) = moves {
                let best = (0..4)
                    .map(|a| q(&v, m, a))
                    .fold(f64::NEG_INFINITY, f64::max);
                change = change.max((best - v[cell]).abs());
                v[cell] = best;
            }
        }
        if change < 1e-12 {
            break;
        }
    }
    model
        .iter()
        .map(|moves| {
            moves.as_ref().map(|m| {
                let best = (0..4)
                    .map(|a| q(&v, m, a))
                    .fold(f64::NEG_INFINITY, f64::max);
                std::array::from_fn(|a| q(&v, m, a) >= best - 1e-9)
            })
        })
        .collect()
}

/// `hits / n`, `None` for no cases.
fn fraction(hits: usize, n: usize) -> Option<f64> {
    (n > 0).then(|| hits as f64 / n as f64)
}

/// The SVMs, the classifier and every measure of [`KoResult`] after `learning`, drawing from a
/// generator seeded with `seed`: the start poses first, so that they and their shortest paths
/// depend on `seed` and the world alone; `shortest` keeps those paths between measures of
/// one seed (computed here if `None`).
fn measure(
    exp: &KoExperiment,
    learning: &mut Learning,
    seed: u64,
    shortest: &mut Option<Vec<Option<u64>>>,
) -> Result<KoResult> {
    let rng = &mut rand::rngs::StdRng::seed_from_u64(seed);
    let start_poses: Vec<Pose> = (0..exp.starts)
        .map(|_| random_start(&exp.world, rng))
        .collect::<Result<_>>()?;
    let Learning {
        world,
        agent,
        episodes,
        first_goal,
    } = learning;
    let (episodes, first_goal_episode) = (*episodes, first_goal.unwrap_or(0));
    let mut readings: Vec<Vec<f64>> = Vec::new();
    let mut rewards: Vec<f64> = Vec::new();
    // Sensor readings and what followed, for the good/bad classifier: one step from each
    // discovered cell's centre in each direction.
    let cells = agent.encoder.0.cells().to_vec();
    let headings = [FRAC_PI_2, 0.0, -FRAC_PI_2, PI];
    let mut quiet = rand::rngs::StdRng::seed_from_u64(0); // the world draws nothing
    for cell in &cells {
        let c = world.cell_centre(*cell);
        for (a, heading) in headings.iter().enumerate() {
            // A cell centre the body does not fit in (next to a wall) gives no reading.
            if world.reset_at(Pose::new(c.x, c.y, *heading)?).is_err() {
                continue;
            }
            let s = world.step(ActionId::new(a), &mut quiet)?;
            let o = s.observation;
            readings.push(vec![
                o.ir[0],
                o.ir[1],
                o.ir[2],
                o.temperature,
                f64::from(u8::from(o.touch)),
            ]);
            rewards.push(s.reward);
        }
    }
    let classifier = SensorClassifier::fit(&readings, &rewards, exp.world.step_reward, exp.params)?;
    let correct = readings
        .iter()
        .zip(&rewards)
        .filter(|(r, w)| {
            classifier
                .is_good(r)
                .is_ok_and(|g| g == (**w >= exp.world.step_reward))
        })
        .count();
    let classifier_accuracy = correct as f64 / readings.len() as f64;

    let table = agent.table().clone();
    let states: Vec<StateId> = (0..cells.len()).map(StateId::new).collect();
    let feats: Vec<Vec<f64>> = cells
        .iter()
        .map(|c| {
            let p = world.cell_centre(*c);
            features(&exp.world, p.x, p.y)
        })
        .collect();
    let data = TrainingSet::from_table(&table, &states, &feats)?;
    // The held-out measure is the label agreement, as before the other criteria existed.
    let params = Generalizer::builder()
        .svm(exp.params)
        .rule(exp.rule)
        .folds(exp.folds)
        .selection(Selection::LabelAgreement)
        .build()?;
    let generalizer = params.fit(&data)?;
    let visited_agreement = generalizer.training_agreement()?;
    let heldout_agreement = params.cross_validate(&data, rng)?;
    let discovery = &agent.encoder.0;
    let shortest: &[Option<u64>] = match shortest {
        Some(s) => s,
        None => shortest.insert(
            start_poses
                .iter()
                .map(|p| shortest_path(world, *p, exp.max_steps))
                .collect::<Result<_>>()?,
        ),
    };
    let (short_sum, short_n) = shortest
        .iter()
        .flatten()
        .fold((0u64, 0usize), |(s, n), d| (s + d, n + 1));
    let (mut svm_ok, mut svm_len, mut tab_ok, mut tab_len) = (0usize, 0u64, 0usize, 0u64);
    for start in &start_poses {
        if let Some(n) = run_policy(world, *start, exp.max_steps, |o| {
            svm_action(&generalizer, &exp.world, o)
        })? {
            svm_ok += 1;
            svm_len += n;
        }
        if let Some(n) = run_policy(world, *start, exp.max_steps, |o| {
            let s = discovery.state(o.cell)?;
            table.greedy(&s).ok()
        })? {
            tab_ok += 1;
            tab_len += n;
        }
    }
    let mean = |sum: u64, n: usize| {
        if n == 0 {
            f64::NAN
        } else {
            sum as f64 / n as f64
        }
    };
    // From the world's start, and from the centre of every free cell, visited or not.
    let start_svm_steps = run_policy(world, exp.world.start, exp.max_steps, |o| {
        svm_action(&generalizer, &exp.world, o)
    })?;
    let start_tabular_steps = run_policy(world, exp.world.start, exp.max_steps, |o| {
        table.greedy(&discovery.state(o.cell)?).ok()
    })?;
    let model = cell_model(world)?;
    let optimal = optimal_actions(&model, exp.gamma);
    // Per visited (index 0) and unvisited (1) free cells: cells, successes, SVM optimal.
    let (mut n, mut ok, mut svm_opt, mut tab_opt) = ([0usize; 2], [0usize; 2], [0usize; 2], 0);
    for (cell, best) in optimal.iter().enumerate() {
        let Some(best) = best else {
            continue;
        };
        let id = StateId::new(cell);
        let c = world.cell_centre(id);
        let centre = Pose::new(c.x, c.y, 0.0)?;
        let state = discovery.state(id);
        let k = usize::from(state.is_none());
        n[k] += 1;
        if run_policy(world, centre, exp.max_steps, |o| {
            svm_action(&generalizer, &exp.world, o)
        })?
        .is_some()
        {
            ok[k] += 1;
        }
        let f = features(&exp.world, c.x, c.y);
        if best[generalizer.greedy(f.as_slice())?.index()] {
            svm_opt[k] += 1;
        }
        if let Some(s) = state
            && best[table.greedy(&s)?.index()]
        {
            tab_opt += 1;
        }
    }
    Ok(KoResult {
        table,
        visits: discovery.visits().to_vec(),
        cells,
        generalizer,
        classifier,
        first_goal_episode,
        episodes,
        visited_agreement,
        heldout_agreement,
        svm_success_rate: svm_ok as f64 / exp.starts as f64,
        tabular_success_rate: tab_ok as f64 / exp.starts as f64,
        svm_mean_path: mean(svm_len, svm_ok),
        tabular_mean_path: mean(tab_len, tab_ok),
        shortest_mean_path: mean(short_sum, short_n),
        classifier_accuracy,
        start_poses,
        start_svm_steps,
        start_tabular_steps,
        free_cells: n[0] + n[1],
        unvisited_cells: n[1],
        visited_cell_success_rate: fraction(ok[0], n[0]),
        unvisited_cell_success_rate: fraction(ok[1], n[1]),
        visited_optimal_agreement: fraction(svm_opt[0], n[0]),
        unvisited_optimal_agreement: fraction(svm_opt[1], n[1]),
        tabular_optimal_agreement: fraction(tab_opt, n[0]),
    })
}

/// The SVMs' best action at the observed pose (none if the SVMs fail there).
fn svm_action(generalizer: &Generalizer, cfg: &KoConfig, o: &KoObservation) -> Option<ActionId> {
    let f = features(cfg, o.pose.x(), o.pose.y());
    generalizer.greedy(f.as_slice()).ok()
}

/// The Ko world with a fixed start pose for `reset`, for exploring starts.
struct Restarting<'a> {
    world: &'a mut KoWorld,
    start: Pose,
}

impl Environment for Restarting<'_> {
    type Observation = KoObservation;
    type Error = robot_model::Error;
    fn n_actions(&self) -> usize {
        4
    }
    fn reset<R: Rng + ?Sized>(&mut self, _rng: &mut R) -> robot_model::Result<KoObservation> {
        self.world.reset_at(self.start)
    }
    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> robot_model::Result<somrl_traits::Step<KoObservation>> {
        self.world.step(action, rng)
    }
}
