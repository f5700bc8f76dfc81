//! The VSAM paper end to end: images, SOM, exploration into the state-action map, offline
//! Q-learning, and the greedy policy on the simulated robot.

use crate::stats::Summary;
use qlearn::{QTable, StepSize};
use rand::{Rng, RngExt, SeedableRng};
use robot_model::{Pose, VsamConfig, VsamObservation, VsamWorld};
use serde::Serialize;
use som_core::{Dataset, Lattice, Linear, Som};
use somrl_traits::{ActionId, Environment, Quantizer, StateId};
use std::collections::HashSet;
use vsam::{
    RecordedGreedy, ReplayQLearning, ReplayReward, StateActionMap, Table1, TransitionModel,
    Unvisited, record_random_observed,
};

/// How the SOM's training images are collected. The paper: "201 piece of image data set
/// collected by random movements in the environment".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ImageCollection {
    /// One random walk, an image after every `every` random actions. `every = 1` is the old
    /// collection (an image after each action: consecutive images nearly repeat, and a random
    /// walk spends about a third of its time pressed against the wall); `every = 10` is the
    /// reproduction's choice (the robot still moves at random, but images are ten actions apart).
    Walk {
        /// Random actions between two images (>= 1).
        every: u64,
    },
    /// Each image at an independent uniformly random pose (no movement at all).
    RandomPoses,
}

/// How the greedy policy breaks ties between equally valued recorded actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum TieBreak {
    /// Uniformly at random ([`vsam::RecordedGreedy`]): the reproduction's choice.
    Random,
    /// The lowest action index (the old rule, kept for comparison): with most learned Q-values
    /// exactly 0, it alternates a1 and a4 in front of a wall.
    Lowest,
}

/// The experiment's settings; [`VsamSettings::paper`] has the paper's numbers where it gives
/// them and documented choices where it does not.
#[derive(Debug, Clone, Serialize)]
pub struct VsamSettings {
    /// Images collected by random movement for the SOM (paper: 201).
    pub images: usize,
    /// SOM rows x columns (paper: Table 1 names units up to (8, 9): 10 x 10).
    pub som: (usize, usize),
    /// alpha0 of eq. 4 (not given; chosen 0.9).
    pub alpha0: f64,
    /// d0 of eq. 5, the initial neighbourhood radius (not given; chosen 3).
    pub d0: f64,
    /// SOM training steps T (paper: 200).
    pub som_steps: u64,
    /// Random exploration actions (paper: 600).
    pub exploration: u64,
    /// Discount of the offline Q-learning (not given; chosen 0.9).
    pub gamma: f64,
    /// Offline Q-learning updates (not given; chosen 200,000, the values have settled by then).
    pub replay_updates: u64,
    /// How the training images are collected (see [`ImageCollection`]).
    pub image_collection: ImageCollection,
    /// The reward of each offline update (paper: the node's reward slot, r of s').
    pub reward: ReplayReward,
    /// The greedy policy's tie-breaking (paper: "an action of which Q value is maximum").
    pub ties: TieBreak,
    /// Evaluation: starts x steps per start, for both the greedy and the random policy.
    pub eval_starts: usize,
    /// Steps per evaluation start.
    pub eval_steps: u64,
}

impl VsamSettings {
    /// The full experiment.
    pub fn paper() -> Self {
        Self {
            images: 201,
            som: (10, 10),
            alpha0: 0.9,
            d0: 3.0,
            som_steps: 200,
            exploration: 600,
            gamma: 0.9,
            replay_updates: 200_000,
            image_collection: ImageCollection::Walk { every: 10 },
            reward: ReplayReward::NodeSlot,
            ties: TieBreak::Random,
            eval_starts: 20,
            eval_steps: 100,
        }
    }

    /// The experiment as it was before issue 16 (images after every action of the walk,
    /// per-transition mean rewards, ties to the lowest action index), for comparison.
    pub fn before_issue_16() -> Self {
        Self {
            image_collection: ImageCollection::Walk { every: 1 },
            reward: ReplayReward::Transition,
            ties: TieBreak::Lowest,
            ..Self::paper()
        }
    }

    /// A smaller evaluation and replay, for CI.
    pub fn quick() -> Self {
        Self {
            replay_updates: 50_000,
            eval_starts: 5,
            ..Self::paper()
        }
    }
}

/// The SOM as a quantizer of the robot's observations (its image features).
pub struct SomStates<'a>(pub &'a Som<f32>);

impl Quantizer<VsamObservation> for SomStates<'_> {
    type Error = som_core::Error;
    fn n_states(&self) -> usize {
        self.0.n_units()
    }
    fn quantize(&self, x: &VsamObservation) -> Result<StateId, som_core::Error> {
        self.0.best_matching_unit(&x.features).map(StateId::new)
    }
}

/// The numbers the paper reports, ours, and the measures of the evaluation (one seed).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct VsamNumbers {
    /// SOM units that win at least one image (paper: 70).
    pub units_mapped: usize,
    /// (mapped unit, action) pairs seen in the exploration (paper: 317).
    pub pairs_seen: usize,
    /// 6 x units mapped (paper: 420).
    pub pairs_possible: usize,
    /// Mean Euclidean distance between neighbouring units' weights (paper: 1.4).
    pub mean_neighbor_distance: f64,
    /// Training images taken while a tactile sensor touched the wall.
    pub images_touching: usize,
    /// Training images with no black cell (the line out of view).
    pub images_blank: usize,
    /// Training images taken touching the wall that are blank: the tactile pair reaches 15 cm
    /// beyond the body, and pressed against the wall the camera's view can lie above the line.
    pub images_touching_blank: usize,
    /// Distinct training images (after preprocessing).
    pub images_distinct: usize,
    /// Exploration steps that ended touching the wall, fraction.
    pub explore_touching: f64,
    /// Exploration steps whose image won a unit that no training image won, fraction (those
    /// transitions are recorded but not counted in the pairs seen).
    pub explore_unmapped: f64,
    /// Mapped units the exploration arrived in at least once.
    pub mapped_units_reached: usize,
    /// Mapped units the exploration left fewer than 6 times (they cannot show all six actions).
    pub mapped_units_left_under_6: usize,
    /// Share of the exploration's steps from mapped units taken from the 10 most visited units.
    pub top10_units_share: f64,
    /// Recorded (state, action) pairs whose learned Q-value is exactly 0, fraction: ties that
    /// the greedy policy must break.
    pub q_zero_fraction: f64,
    /// Wall touches per 1,000 steps of the greedy policy.
    pub greedy_touches_per_1000: f64,
    /// Wall touches per 1,000 steps of the random policy, same starts and steps.
    pub random_touches_per_1000: f64,
    /// Distance the greedy robot's centre travels per 1,000 steps, cm (oscillating in front of
    /// a wall scores high here: see the cells and reversals).
    pub greedy_distance_per_1000: f64,
    /// The same for the random robot, cm.
    pub random_distance_per_1000: f64,
    /// Distinct 10 cm x 10 cm floor cells the greedy robot's centre visits in one start
    /// (mean over starts; the start's cell counts).
    pub greedy_cells_per_start: f64,
    /// The same for the random robot.
    pub random_cells_per_start: f64,
    /// Direction reversals per 1,000 greedy steps: an action whose motor commands are the
    /// negation of the previous action's (a1 after a4, a2 after a3, a5 after a6, and back).
    pub greedy_reversals_per_1000: f64,
    /// The same for the random policy (1/6 of its steps, about 167, by chance).
    pub random_reversals_per_1000: f64,
}

/// Everything the experiment produced.
pub struct VsamOutcome {
    /// The numbers.
    pub numbers: VsamNumbers,
    /// The trained SOM.
    pub som: Som<f32>,
    /// Its mapped units.
    pub mapped: Vec<usize>,
    /// The images it was trained on, 108 values each (for the hit map).
    pub images: Vec<f32>,
    /// The state-action map.
    pub map: StateActionMap,
    /// The offline-learned values.
    pub table: QTable,
    /// Pairs seen (of mapped units) after each exploration step.
    pub coverage: Vec<usize>,
    /// The greedy robot's paths from the first [`PATHS_DRAWN`] evaluation starts (each begins
    /// with the start pose).
    pub greedy_paths: Vec<Vec<Pose>>,
    /// The random robot's paths from the same starts.
    pub random_paths: Vec<Vec<Pose>>,
    /// Table 1 over every mapped unit.
    pub table1: Table1,
}

/// The unit's label as the paper writes it: "row,column".
pub fn unit_label(cols: usize) -> impl Fn(StateId) -> String {
    move |s| format!("{},{}", s.index() / cols, s.index() % cols)
}

/// How many evaluation starts' paths are kept for the figure.
pub const PATHS_DRAWN: usize = 4;

/// The action whose motor commands negate those of each of the paper's six actions:
/// a1 (1,1) <-> a4 (-1,-1), a2 (1,0) <-> a3 (-1,0), a5 (0,-1) <-> a6 (0,1).
const OPPOSITE: [usize; 6] = [3, 2, 1, 0, 5, 4];

/// The greedy action with the old tie-break: the lowest index among the best recorded actions
/// (random if none is recorded). Kept only to measure what the random tie-break changes.
fn greedy_lowest_index<R: Rng + ?Sized>(
    q: &QTable,
    map: &StateActionMap,
    s: StateId,
    rng: &mut R,
) -> Result<ActionId, Box<dyn std::error::Error>> {
    let row = q.row(s)?;
    let best = (0..row.len())
        .filter(|a| map.is_known(s, ActionId::new(*a)))
        .max_by(|a, b| row[*a].total_cmp(&row[*b]).then(b.cmp(a)));
    Ok(ActionId::new(
        best.unwrap_or_else(|| rng.random_range(0..row.len())),
    ))
}

/// The SOM's training images, collected as `how` says, row by row (108 features each), and
/// whether each was taken touching the wall.
fn collect_images<R: Rng + ?Sized>(
    world: &mut VsamWorld,
    n: usize,
    how: ImageCollection,
    rng: &mut R,
) -> Result<(Vec<f32>, Vec<bool>), Box<dyn std::error::Error>> {
    let mut flat = Vec::with_capacity(n * 108);
    let mut touching = Vec::with_capacity(n);
    let mut obs = world.reset(rng)?;
    for _ in 0..n {
        flat.extend_from_slice(&obs.features);
        touching.push(obs.touching.iter().any(|t| *t));
        match how {
            ImageCollection::Walk { every } => {
                if !(1..=1_000).contains(&every) {
                    return Err(format!(
                        "images: an image every {every} actions; expected 1 to 1,000"
                    )
                    .into());
                }
                for _ in 0..every {
                    obs = world
                        .step(ActionId::new(rng.random_range(0..6)), rng)?
                        .observation;
                }
            }
            ImageCollection::RandomPoses => obs = world.reset(rng)?,
        }
    }
    Ok((flat, touching))
}

/// What the exploration did: touching, unmapped winners, visits per unit.
struct ExplorationLog {
    touching: u64,
    unmapped: u64,
    /// Times each unit was left (was the state of a step).
    left: Vec<u64>,
    /// Whether each unit was arrived in.
    arrived: Vec<bool>,
}

/// One evaluation episode's measures.
#[derive(Default)]
struct Tally {
    touches: u64,
    distance: f64,
    cells: u64,
    reversals: u64,
}

/// Runs one policy for `steps` steps from `pose`, adding its measures to `tally` and, if `path`
/// is given, the poses to it.
#[allow(clippy::too_many_arguments)]
fn drive<R: Rng + ?Sized>(
    world: &mut VsamWorld,
    pose: Pose,
    steps: u64,
    mut policy: impl FnMut(&VsamObservation, &mut R) -> Result<ActionId, Box<dyn std::error::Error>>,
    tally: &mut Tally,
    mut path: Option<&mut Vec<Pose>>,
    rng: &mut R,
) -> Result<(), Box<dyn std::error::Error>> {
    let cell = |p: &Pose| {
        let c = p.position();
        ((c.x / 10.0).floor() as i64, (c.y / 10.0).floor() as i64)
    };
    let mut obs = world.reset_at(pose)?;
    let mut cells = HashSet::from([cell(&pose)]);
    if let Some(p) = path.as_deref_mut() {
        p.push(pose);
    }
    let mut previous: Option<usize> = None;
    for _ in 0..steps {
        let a = policy(&obs, rng)?;
        let before = world.pose().ok_or("the world was reset")?;
        let step = world.step(a, rng)?;
        let after = world.pose().ok_or("the world was reset")?;
        tally.distance += (after.position() - before.position()).norm();
        tally.touches += u64::from(step.reward < 0.0);
        tally.reversals += u64::from(previous == Some(OPPOSITE[a.index()]));
        previous = Some(a.index());
        cells.insert(cell(&after));
        if let Some(p) = path.as_deref_mut() {
            p.push(after);
        }
        obs = step.observation;
    }
    tally.cells += cells.len() as u64;
    Ok(())
}

/// Runs the experiment; `tick` is called as it goes (for a progress bar).
pub fn run_vsam(
    settings: &VsamSettings,
    seed: u64,
    mut tick: impl FnMut(&str),
) -> Result<VsamOutcome, Box<dyn std::error::Error>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let mut world = VsamWorld::new(VsamConfig::paper()?)?;
    // 1. Images from random movement.
    tick("images");
    let (flat, touching) = collect_images(
        &mut world,
        settings.images,
        settings.image_collection,
        &mut rng,
    )?;
    let blank: Vec<bool> = flat
        .chunks(108)
        .map(|x| x.iter().all(|v| *v == 0.0))
        .collect();
    let images_touching = touching.iter().filter(|t| **t).count();
    let images_blank = blank.iter().filter(|b| **b).count();
    let images_touching_blank = touching
        .iter()
        .zip(&blank)
        .filter(|(t, b)| **t && **b)
        .count();
    let images_distinct = flat
        .chunks(108)
        .map(|x| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
        .collect::<HashSet<_>>()
        .len();
    let data = Dataset::new(&flat, 108)?;
    // 2. The SOM of eq. 2-5.
    tick("SOM");
    let (rows, cols) = settings.som;
    let mut som = Som::<f32>::new(
        Lattice::rectangular(rows, cols)?,
        108,
        Linear::vsam(settings.alpha0, settings.d0, settings.som_steps)?.into(),
    )?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, settings.som_steps)?;
    let mapped = som.mapped_units(&data)?;
    // 3. Exploration into the state-action map.
    tick("exploration");
    let mut map = StateActionMap::new(som.n_units(), 6)?;
    let mapped_ids: Vec<StateId> = mapped.iter().map(|u| StateId::new(*u)).collect();
    map.declare_mapped(&mapped_ids)?;
    let is_mapped: Vec<bool> = (0..som.n_units()).map(|u| mapped.contains(&u)).collect();
    // The paper counts pairs over the SOM's mapped units (70 x 6 = 420), so the coverage curve
    // is taken over those.
    let seen_of = |m: &StateActionMap| {
        mapped_ids
            .iter()
            .map(|s| (0..6).filter(|a| m.is_known(*s, ActionId::new(*a))).count())
            .sum::<usize>()
    };
    // Reserve for the common case only: the exploration length is the caller's.
    let mut coverage = Vec::with_capacity(settings.exploration.min(1 << 16) as usize);
    record_random_observed(
        &mut world,
        &SomStates(&som),
        &mut map,
        settings.exploration,
        &mut rng,
        |m| coverage.push(seen_of(m)),
    )?;
    // What the exploration did, read back from the map's counts.
    let mut log = ExplorationLog {
        touching: 0,
        unmapped: 0,
        left: vec![0; som.n_units()],
        arrived: vec![false; som.n_units()],
    };
    for p in 0..som.n_units() * 6 {
        let (s, a) = (StateId::new(p / 6), ActionId::new(p % 6));
        log.left[s.index()] += map.count(s, a);
        for x in map.successors(s, a) {
            log.arrived[x.next.index()] = true;
            if !is_mapped[x.next.index()] {
                log.unmapped += x.count;
            }
            // A step's reward is -1 when touching and 0 otherwise, so -sum counts the touches.
            log.touching += (-x.reward_sum).round() as u64;
        }
    }
    let pairs_seen = seen_of(&map);
    // 4. Offline Q-learning (eq. 6) on the map.
    tick("offline Q-learning");
    // Unvisited::Ignore as the paper: the greedy policy below only looks at recorded actions,
    // so the unrecorded pairs' values are never read.
    let (table, _) = ReplayQLearning::builder()
        .gamma(settings.gamma)
        .step_size(StepSize::visit_count(0.8)?)
        .max_updates(settings.replay_updates)
        .tolerance(0.0)
        .unvisited(Unvisited::Ignore)
        .reward(settings.reward)
        .build()?
        .run(&map, &mut rng)?;
    let recorded_greedy = RecordedGreedy::new(&table, &map)?;
    // 5. The greedy policy against a random one, from the same starts.
    tick("evaluation");
    let (mut greedy, mut random) = (Tally::default(), Tally::default());
    let (mut greedy_paths, mut random_paths) = (Vec::new(), Vec::new());
    // Three streams, so that the starts and the random policy's draws are the same whatever the
    // greedy policy draws (its tie-breaks): the two policies drive from the same starts, and the
    // random policy's figures do not change with the greedy policy's settings.
    let mut eval_rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_add(1));
    let mut greedy_rng = rand::rngs::StdRng::from_rng(&mut eval_rng);
    let mut random_rng = rand::rngs::StdRng::from_rng(&mut eval_rng);
    for start in 0..settings.eval_starts {
        world.reset(&mut eval_rng)?;
        let pose = world.pose().ok_or("the world was reset")?;
        let keep = start < PATHS_DRAWN;
        let mut path = Vec::new();
        drive(
            &mut world,
            pose,
            settings.eval_steps,
            |obs, r: &mut rand::rngs::StdRng| {
                let s = SomStates(&som).quantize(obs)?;
                match settings.ties {
                    TieBreak::Random => Ok(recorded_greedy.action(s, r)?),
                    TieBreak::Lowest => greedy_lowest_index(&table, &map, s, r),
                }
            },
            &mut greedy,
            keep.then_some(&mut path),
            &mut greedy_rng,
        )?;
        if keep {
            greedy_paths.push(std::mem::take(&mut path));
        }
        drive(
            &mut world,
            pose,
            settings.eval_steps,
            |_, r: &mut rand::rngs::StdRng| Ok(ActionId::new(r.random_range(0..6))),
            &mut random,
            keep.then_some(&mut path),
            &mut random_rng,
        )?;
        if keep {
            random_paths.push(path);
        }
    }
    let total = (settings.eval_starts as u64 * settings.eval_steps) as f64;
    let per_1000 = |x: f64| 1000.0 * x / total;
    let starts = settings.eval_starts as f64;
    let mut left_mapped: Vec<u64> = mapped.iter().map(|u| log.left[*u]).collect();
    left_mapped.sort_unstable_by(|a, b| b.cmp(a));
    let from_mapped: u64 = left_mapped.iter().sum();
    let explored = settings.exploration.max(1) as f64;
    let (mut recorded, mut zero) = (0usize, 0usize);
    for p in 0..som.n_units() * 6 {
        let (s, a) = (StateId::new(p / 6), ActionId::new(p % 6));
        if map.is_known(s, a) {
            recorded += 1;
            zero += usize::from(table.get(s, a)? == 0.0);
        }
    }
    let numbers = VsamNumbers {
        units_mapped: mapped.len(),
        pairs_seen,
        pairs_possible: 6 * mapped.len(),
        mean_neighbor_distance: som.mean_neighbor_distance(),
        images_touching,
        images_blank,
        images_touching_blank,
        images_distinct,
        explore_touching: log.touching as f64 / explored,
        explore_unmapped: log.unmapped as f64 / explored,
        mapped_units_reached: mapped.iter().filter(|u| log.arrived[**u]).count(),
        mapped_units_left_under_6: left_mapped.iter().filter(|n| **n < 6).count(),
        top10_units_share: left_mapped.iter().take(10).sum::<u64>() as f64
            / from_mapped.max(1) as f64,
        q_zero_fraction: zero as f64 / recorded.max(1) as f64,
        greedy_touches_per_1000: per_1000(greedy.touches as f64),
        random_touches_per_1000: per_1000(random.touches as f64),
        greedy_distance_per_1000: per_1000(greedy.distance),
        random_distance_per_1000: per_1000(random.distance),
        greedy_cells_per_start: greedy.cells as f64 / starts,
        random_cells_per_start: random.cells as f64 / starts,
        greedy_reversals_per_1000: per_1000(greedy.reversals as f64),
        random_reversals_per_1000: per_1000(random.reversals as f64),
    };
    let table1 = Table1::from_map(&map, &mapped_ids, unit_label(cols));
    Ok(VsamOutcome {
        numbers,
        images: data.as_flat().to_vec(),
        som,
        mapped,
        map,
        table,
        coverage,
        greedy_paths,
        random_paths,
        table1,
    })
}

/// Runs the experiment at each seed and returns the numbers of each (and the outcome of the first
/// seed, for the figures); `tick` is called after each seed.
pub fn run_seeds(
    settings: &VsamSettings,
    seeds: &[u64],
    mut tick: impl FnMut(u64),
) -> Result<(Vec<VsamNumbers>, Option<VsamOutcome>), Box<dyn std::error::Error>> {
    let mut numbers = Vec::with_capacity(seeds.len());
    let mut first = None;
    for seed in seeds {
        let out = run_vsam(settings, *seed, |_| {})?;
        numbers.push(out.numbers);
        if first.is_none() {
            first = Some(out);
        }
        tick(*seed);
    }
    Ok((numbers, first))
}

/// The spread of every measure of [`VsamNumbers`] over seeds, by field name.
pub type VsamSpread = std::collections::BTreeMap<String, Summary>;

/// Summarizes each field of `numbers` (at least one) over the seeds.
pub fn spread(numbers: &[VsamNumbers]) -> Result<VsamSpread, Box<dyn std::error::Error>> {
    let rows: Vec<serde_json::Map<String, serde_json::Value>> = numbers
        .iter()
        .map(|n| match serde_json::to_value(n) {
            Ok(serde_json::Value::Object(m)) => Ok(m),
            _ => Err("VsamNumbers serializes to an object"),
        })
        .collect::<Result<_, _>>()?;
    let first = rows.first().ok_or("a spread needs at least one seed")?;
    first
        .keys()
        .map(|k| {
            let values: Vec<f64> = rows
                .iter()
                .map(|r| {
                    r.get(k)
                        .and_then(serde_json::Value::as_f64)
                        .ok_or("a number")
                })
                .collect::<Result<_, _>>()?;
            Ok((k.clone(), Summary::of(&values)))
        })
        .collect()
}

/// The exploration curve: the spread over `seeds` after each number of exploration actions.
pub fn exploration_curve(
    settings: &VsamSettings,
    seeds: &[u64],
    lengths: &[u64],
    mut tick: impl FnMut(u64, u64),
) -> Result<Vec<(u64, VsamSpread)>, Box<dyn std::error::Error>> {
    lengths
        .iter()
        .map(|n| {
            let s = VsamSettings {
                exploration: *n,
                ..settings.clone()
            };
            let (numbers, _) = run_seeds(&s, seeds, |seed| tick(*n, seed))?;
            Ok((*n, spread(&numbers)?))
        })
        .collect()
}

/// The headline table over seeds: each measure's mean and 95% interval, beside the paper's.
pub fn spread_table(sp: &VsamSpread, seeds: &str) -> Result<String, Box<dyn std::error::Error>> {
    let f = |k: &str, d: usize| -> Result<String, Box<dyn std::error::Error>> {
        Ok(sp.get(k).ok_or(format!("no field {k}"))?.mean_ci(d))
    };
    Ok(format!(
        "| quantity (mean [95% interval] over seeds {seeds}) | paper | ours |\n|---|---|---|\n\
         | SOM units mapped (winning >= 1 of the images) | 70 | {} |\n\
         | (state, action) pairs seen after the exploration | 317 | {} |\n\
         | pairs possible (6 x units mapped) | 420 | {} |\n\
         | mean distance between neighbouring units | 1.4 | {} |\n\
         | wall touches per 1,000 steps, greedy | (avoids the wall) | {} |\n\
         | wall touches per 1,000 steps, random | | {} |\n\
         | distinct 10 cm cells per 100-step start, greedy | | {} |\n\
         | distinct 10 cm cells per 100-step start, random | | {} |\n\
         | direction reversals per 1,000 steps, greedy | | {} |\n\
         | direction reversals per 1,000 steps, random | | {} |\n",
        f("units_mapped", 1)?,
        f("pairs_seen", 1)?,
        f("pairs_possible", 1)?,
        f("mean_neighbor_distance", 2)?,
        f("greedy_touches_per_1000", 1)?,
        f("random_touches_per_1000", 1)?,
        f("greedy_cells_per_start", 1)?,
        f("random_cells_per_start", 1)?,
        f("greedy_reversals_per_1000", 1)?,
        f("random_reversals_per_1000", 1)?,
    ))
}

/// Where the coverage gap comes from, over seeds: the training images and the exploration.
pub fn coverage_table(sp: &VsamSpread, seeds: &str) -> Result<String, Box<dyn std::error::Error>> {
    let f = |k: &str, d: usize| -> Result<String, Box<dyn std::error::Error>> {
        Ok(sp.get(k).ok_or(format!("no field {k}"))?.mean_ci(d))
    };
    Ok(format!(
        "| measure (mean [95% interval] over seeds {seeds}) | value |\n|---|---|\n\
         | training images taken touching the wall | {} |\n\
         | training images blank (no black cell) | {} |\n\
         | training images touching the wall and blank | {} |\n\
         | distinct training images | {} |\n\
         | exploration steps ending touching the wall (fraction) | {} |\n\
         | exploration steps whose image wins an unmapped unit (fraction) | {} |\n\
         | mapped units the exploration reaches | {} |\n\
         | mapped units left fewer than 6 times | {} |\n\
         | share of the steps from mapped units taken from the 10 most visited | {} |\n\
         | recorded pairs whose learned Q is exactly 0 (fraction) | {} |\n",
        f("images_touching", 1)?,
        f("images_blank", 1)?,
        f("images_touching_blank", 1)?,
        f("images_distinct", 1)?,
        f("explore_touching", 3)?,
        f("explore_unmapped", 3)?,
        f("mapped_units_reached", 1)?,
        f("mapped_units_left_under_6", 1)?,
        f("top10_units_share", 3)?,
        f("q_zero_fraction", 3)?,
    ))
}

/// The exploration curve as a Markdown table: the evaluation after each number of actions.
pub fn curve_table(curve: &[(u64, VsamSpread)]) -> Result<String, Box<dyn std::error::Error>> {
    let mut t = String::from(
        "| exploration actions | pairs seen / possible | touches / 1,000, greedy | random | cells / start, greedy | random | reversals / 1,000, greedy | random |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (n, sp) in curve {
        let f = |k: &str, d: usize| -> Result<String, Box<dyn std::error::Error>> {
            Ok(sp.get(k).ok_or(format!("no field {k}"))?.mean_ci(d))
        };
        t.push_str(&format!(
            "| {n} | {} / {} | {} | {} | {} | {} | {} | {} |\n",
            f("pairs_seen", 0)?,
            f("pairs_possible", 0)?,
            f("greedy_touches_per_1000", 0)?,
            f("random_touches_per_1000", 0)?,
            f("greedy_cells_per_start", 1)?,
            f("random_cells_per_start", 1)?,
            f("greedy_reversals_per_1000", 0)?,
            f("random_reversals_per_1000", 0)?,
        ));
    }
    Ok(t)
}

/// Our numbers beside the paper's, as a Markdown table.
pub fn table(n: &VsamNumbers) -> String {
    format!(
        "| quantity | paper | ours |\n|---|---|---|\n\
         | SOM units mapped (winning >= 1 of the images) | 70 | {} |\n\
         | (state, action) pairs seen of possible after the exploration | 317 of 420 | {} of {} |\n\
         | mean distance between neighbouring units | 1.4 | {:.2} |\n\
         | wall touches per 1,000 steps, greedy policy | (avoids the wall) | {:.1} |\n\
         | wall touches per 1,000 steps, random policy | | {:.1} |\n\
         | distance travelled per 1,000 steps, greedy / random (cm) | | {:.0} / {:.0} |\n\
         | distinct 10 cm cells per 100-step start, greedy / random | | {:.1} / {:.1} |\n\
         | direction reversals per 1,000 steps, greedy / random | | {:.0} / {:.0} |\n",
        n.units_mapped,
        n.pairs_seen,
        n.pairs_possible,
        n.mean_neighbor_distance,
        n.greedy_touches_per_1000,
        n.random_touches_per_1000,
        n.greedy_distance_per_1000,
        n.random_distance_per_1000,
        n.greedy_cells_per_start,
        n.random_cells_per_start,
        n.greedy_reversals_per_1000,
        n.random_reversals_per_1000
    )
}
