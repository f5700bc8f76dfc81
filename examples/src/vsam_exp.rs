//! The VSAM paper end to end: images, SOM, exploration into the state-action map, offline
//! Q-learning, and the greedy policy on the simulated robot.

use qlearn::{QTable, StepSize};
use rand::{Rng, RngExt, SeedableRng};
use robot_model::{Pose, VsamConfig, VsamObservation, VsamWorld};
use serde::Serialize;
use som_core::{Dataset, Lattice, Linear, Som};
use somrl_traits::{ActionId, Environment, Quantizer, StateId};
use vsam::{
    StateActionMap, Table1, TransitionModel, Unvisited, record_random_observed, replay_q_learning,
};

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
            eval_starts: 20,
            eval_steps: 100,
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

/// The numbers the paper reports, ours.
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
    /// Wall touches per 1,000 steps of the greedy policy.
    pub greedy_touches_per_1000: f64,
    /// Wall touches per 1,000 steps of the random policy, same starts and steps.
    pub random_touches_per_1000: f64,
    /// Distance the greedy robot's centre travels per 1,000 steps, cm (a policy that avoids the
    /// wall by standing still scores low here).
    pub greedy_distance_per_1000: f64,
    /// The same for the random robot, cm.
    pub random_distance_per_1000: f64,
}

/// Everything the experiment produced.
pub struct VsamOutcome {
    /// The numbers.
    pub numbers: VsamNumbers,
    /// The trained SOM.
    pub som: Som<f32>,
    /// Its mapped units.
    pub mapped: Vec<usize>,
    /// The state-action map.
    pub map: StateActionMap,
    /// The offline-learned values.
    pub table: QTable,
    /// Pairs seen (of mapped units) after each exploration step.
    pub coverage: Vec<usize>,
    /// The greedy robot's path from the first evaluation start.
    pub greedy_path: Vec<Pose>,
    /// The random robot's path from the same start.
    pub random_path: Vec<Pose>,
    /// Table 1 over every mapped unit.
    pub table1: Table1,
}

/// The unit's label as the paper writes it: "row,column".
pub fn unit_label(cols: usize) -> impl Fn(StateId) -> String {
    move |s| format!("{},{}", s.index() / cols, s.index() % cols)
}

/// The greedy action among the actions the map knows from `s` (random if it knows none).
fn greedy_known<R: Rng + ?Sized>(
    q: &QTable,
    map: &StateActionMap,
    s: StateId,
    rng: &mut R,
) -> ActionId {
    let row = q.row(s).expect("the SOM's units are the table's states");
    let best = (0..row.len())
        .filter(|a| map.is_known(s, ActionId::new(*a)))
        .max_by(|a, b| row[*a].total_cmp(&row[*b]).then(b.cmp(a)));
    ActionId::new(best.unwrap_or_else(|| rng.random_range(0..row.len())))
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
    let mut flat = Vec::with_capacity(settings.images * 108);
    let mut obs = world.reset(&mut rng)?;
    for _ in 0..settings.images {
        flat.extend_from_slice(&obs.features);
        obs = world
            .step(ActionId::new(rng.random_range(0..6)), &mut rng)?
            .observation;
    }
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
    // The paper counts pairs over the SOM's mapped units (70 x 6 = 420), so the coverage curve
    // is taken over those.
    let seen_of = |m: &StateActionMap| {
        mapped_ids
            .iter()
            .map(|s| (0..6).filter(|a| m.is_known(*s, ActionId::new(*a))).count())
            .sum::<usize>()
    };
    let mut coverage = Vec::with_capacity(settings.exploration as usize);
    record_random_observed(
        &mut world,
        &SomStates(&som),
        &mut map,
        settings.exploration,
        &mut rng,
        |m| coverage.push(seen_of(m)),
    )?;
    let pairs_seen = seen_of(&map);
    // 4. Offline Q-learning (eq. 6) on the map.
    tick("offline Q-learning");
    let (table, _) = replay_q_learning(
        &map,
        settings.gamma,
        &StepSize::visit_count(0.8)?,
        settings.replay_updates,
        0.0,
        Unvisited::Ignore,
        &mut rng,
    )?;
    // 5. The greedy policy against a random one, from the same starts.
    tick("evaluation");
    let (mut greedy_touches, mut random_touches) = (0u64, 0u64);
    let (mut greedy_distance, mut random_distance) = (0.0f64, 0.0f64);
    let (mut greedy_path, mut random_path) = (Vec::new(), Vec::new());
    let mut eval_rng = rand::rngs::StdRng::seed_from_u64(seed.wrapping_add(1));
    for start in 0..settings.eval_starts {
        world.reset(&mut eval_rng)?;
        let pose = world.pose().expect("just reset");
        for greedy in [true, false] {
            let mut obs = world.reset_at(pose)?;
            let path = if greedy {
                &mut greedy_path
            } else {
                &mut random_path
            };
            for _ in 0..settings.eval_steps {
                let a = if greedy {
                    let s = SomStates(&som).quantize(&obs)?;
                    greedy_known(&table, &map, s, &mut eval_rng)
                } else {
                    ActionId::new(eval_rng.random_range(0..6))
                };
                let before = world.pose().expect("reset").position();
                let step = world.step(a, &mut eval_rng)?;
                let moved = (world.pose().expect("reset").position() - before).norm();
                if greedy {
                    greedy_distance += moved;
                } else {
                    random_distance += moved;
                }
                if step.reward < 0.0 {
                    if greedy {
                        greedy_touches += 1;
                    } else {
                        random_touches += 1;
                    }
                }
                if start == 0 {
                    path.push(world.pose().expect("reset"));
                }
                obs = step.observation;
            }
        }
    }
    let total = (settings.eval_starts as u64 * settings.eval_steps) as f64;
    let numbers = VsamNumbers {
        units_mapped: mapped.len(),
        pairs_seen,
        pairs_possible: 6 * mapped.len(),
        mean_neighbor_distance: som.mean_neighbor_distance(),
        greedy_touches_per_1000: 1000.0 * greedy_touches as f64 / total,
        random_touches_per_1000: 1000.0 * random_touches as f64 / total,
        greedy_distance_per_1000: 1000.0 * greedy_distance / total,
        random_distance_per_1000: 1000.0 * random_distance / total,
    };
    let table1 = Table1::from_map(&map, &mapped_ids, unit_label(cols));
    Ok(VsamOutcome {
        numbers,
        som,
        mapped,
        map,
        table,
        coverage,
        greedy_path,
        random_path,
        table1,
    })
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
         | distance travelled per 1,000 steps, greedy / random (cm) | | {:.0} / {:.0} |\n",
        n.units_mapped,
        n.pairs_seen,
        n.pairs_possible,
        n.mean_neighbor_distance,
        n.greedy_touches_per_1000,
        n.random_touches_per_1000,
        n.greedy_distance_per_1000,
        n.random_distance_per_1000
    )
}
