//! The Ko et al. experiment: Q-learning in the Ko world until the goal is reached, then the SVM
//! generalization and its measures.

use crate::error::{Error, Result};
use crate::{Generalizer, LabelRule, SensorClassifier, SvmParams, cross_validate};
use qlearn::{
    Adaptive, Agent, EpisodeEnd, EpsilonGreedy, QLearning, QTable, StepSize, run_episode,
};
use rand::SeedableRng;
use rand::{Rng, RngExt};
use robot_model::{KoConfig, KoObservation, KoWorld, Pose};
use somrl_traits::{
    ActionId, ActionValues, AdaptiveQuantizer, Constant, Environment, Quantizer, StateId,
};
use std::collections::{HashMap, VecDeque};
use std::f64::consts::{FRAC_PI_2, PI};

/// States discovered on the way: each grid cell gets a state the first time the robot is in it
/// (Ko et al.: "When the mobile robot explore environment, it can find new state").
#[derive(Debug, Clone, Default)]
pub struct CellDiscovery {
    state_of: HashMap<usize, usize>,
    cells: Vec<StateId>,
}

impl CellDiscovery {
    /// The cell of each discovered state, in order of discovery.
    pub fn cells(&self) -> &[StateId] {
        &self.cells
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
        }
        Ok(StateId::new(s))
    }
}

/// The experiment's settings. Defaults: Q-learning with alpha 0.2, gamma 0.95, epsilon-greedy 0.1,
/// Q starting at 0; episodes start at random free poses (exploring starts, so that the discovered
/// states cover the arena and the table sees the cells from everywhere in them; the paper does
/// not say where its episodes start) until one reaches the
/// goal, then 1,000 more; labels by [`LabelRule::Greedy`]; an RBF SVM with C = 100, gamma = 20 on the
/// standardized (x, y) of the cell centres; 5-fold cross-validation; 100 random start poses for
/// the policy measures, each allowed 200 steps.
#[derive(Debug, Clone)]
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
    /// Episodes after the first that reaches the goal.
    pub episodes_after_goal: u64,
    /// Give up if no episode reached the goal after this many.
    pub max_episodes: u64,
    /// How labels come from Q.
    pub rule: LabelRule,
    /// The SVMs' parameters.
    pub params: SvmParams,
    /// Folds of the held-out agreement.
    pub folds: usize,
    /// Random start poses for the policy measures.
    pub starts: usize,
    /// Steps allowed from each start.
    pub max_steps: u64,
}

impl KoExperiment {
    /// The defaults described on the type.
    pub fn paper() -> Result<Self> {
        Ok(Self {
            world: KoConfig::paper()?,
            alpha: 0.2,
            gamma: 0.95,
            epsilon: 0.1,
            random_starts: true,
            grid_starts: false,
            episodes_after_goal: 1_000,
            max_episodes: 5_000,
            rule: LabelRule::Greedy,
            params: SvmParams::new(100.0, crate::Kernel::Rbf { gamma: 20.0 })?,
            folds: 5,
            starts: 100,
            max_steps: 200,
        })
    }
}

/// What the experiment measured.
#[derive(Debug, Clone)]
pub struct KoResult {
    /// The learned table over the discovered states.
    pub table: QTable,
    /// The cell of each discovered state.
    pub cells: Vec<StateId>,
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
    /// Mean steps of the SVM policy's successful runs.
    pub svm_mean_path: f64,
    /// Mean steps of the tabular policy's successful runs.
    pub tabular_mean_path: f64,
    /// Mean shortest path (breadth-first over the world's moves) from the same starts.
    pub shortest_mean_path: f64,
    /// Fraction of the classifier's training readings it classifies right.
    pub classifier_accuracy: f64,
    /// The random start poses used.
    pub start_poses: Vec<Pose>,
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
    Err(Error::InvalidParameter {
        name: "world",
        value: 0.0,
        expected: "an arena with free room for the robot",
    })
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
    Err(Error::InvalidParameter {
        name: "world",
        value: 0.0,
        expected: "an arena with a free cell for the robot",
    })
}

/// Runs a policy from `start` until the goal or `max_steps`; returns the steps if it succeeded.
fn run_policy(
    world: &mut KoWorld,
    start: Pose,
    max_steps: u64,
    mut act: impl FnMut(&KoObservation) -> Option<ActionId>,
) -> Result<Option<u64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0); // the world draws nothing
    let mut obs = world.reset_at(start)?;
    for step in 1..=max_steps {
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

/// Runs the experiment (see [`KoExperiment`]), drawing everything from `rng`.
pub fn run_ko<R: Rng + ?Sized>(exp: &KoExperiment, rng: &mut R) -> Result<KoResult> {
    let mut world = KoWorld::new(exp.world.clone())?;
    let mut agent = Agent::new(
        Adaptive(CellDiscovery::default()),
        EpsilonGreedy::new(Constant::new(exp.epsilon).map_err(qlearn::Error::from)?),
        QLearning::default(),
        StepSize::Global(Constant::new(exp.alpha).map_err(qlearn::Error::from)?),
        exp.gamma,
        QTable::new(0, 4, 0.0)?,
    )?;
    let mut readings: Vec<Vec<f64>> = Vec::new();
    let mut rewards: Vec<f64> = Vec::new();
    let (mut episodes, mut first_goal) = (0u64, None);
    while first_goal.is_none_or(|g| episodes < g + exp.episodes_after_goal) {
        if episodes >= exp.max_episodes {
            return Err(Error::InvalidParameter {
                name: "max_episodes",
                value: exp.max_episodes as f64,
                expected: "enough episodes for one to reach the goal",
            });
        }
        if exp.random_starts {
            let start = if exp.grid_starts {
                random_cell_centre(&world, rng)?
            } else {
                random_start(&exp.world, rng)?
            };
            world.reset_at(start)?;
            let mut env = Restarting {
                world: &mut world,
                start,
            };
            let ep = run_episode(&mut env, &mut agent, exp.max_steps, false, rng)?;
            if ep.end == EpisodeEnd::Terminated && first_goal.is_none() {
                first_goal = Some(episodes + 1);
            }
        } else {
            let ep = run_episode(&mut world, &mut agent, exp.max_steps, false, rng)?;
            if ep.end == EpisodeEnd::Terminated && first_goal.is_none() {
                first_goal = Some(episodes + 1);
            }
        }
        episodes += 1;
    }
    let first_goal_episode = first_goal.unwrap_or(0);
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
    let generalizer = Generalizer::fit(&table, &states, &feats, exp.rule, exp.params)?;
    let visited_agreement = generalizer.training_agreement()?;
    let labels: Vec<Vec<bool>> = states
        .iter()
        .map(|s| exp.rule.labels(table.row(*s)?))
        .collect::<Result<_>>()?;
    let heldout_agreement = cross_validate(&feats, &labels, exp.rule, exp.params, exp.folds, rng)?;

    let start_poses: Vec<Pose> = (0..exp.starts)
        .map(|_| random_start(&exp.world, rng))
        .collect::<Result<_>>()?;
    let discovery = &agent.encoder.0;
    let (mut svm_ok, mut svm_len, mut tab_ok, mut tab_len, mut short_sum, mut short_n) =
        (0usize, 0u64, 0usize, 0u64, 0u64, 0usize);
    for start in &start_poses {
        let cfg = &exp.world;
        if let Some(n) = run_policy(&mut world, *start, exp.max_steps, |o| {
            let f = features(cfg, o.pose.x(), o.pose.y());
            generalizer.greedy(f.as_slice()).ok()
        })? {
            svm_ok += 1;
            svm_len += n;
        }
        if let Some(n) = run_policy(&mut world, *start, exp.max_steps, |o| {
            let s = discovery.state(o.cell)?;
            table.greedy(&s).ok()
        })? {
            tab_ok += 1;
            tab_len += n;
        }
        if let Some(n) = shortest_path(&mut world, *start, exp.max_steps)? {
            short_sum += n;
            short_n += 1;
        }
    }
    let mean = |sum: u64, n: usize| {
        if n == 0 {
            f64::NAN
        } else {
            sum as f64 / n as f64
        }
    };
    Ok(KoResult {
        table,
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
    })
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
