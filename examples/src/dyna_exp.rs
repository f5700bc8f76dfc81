//! Planning inside the loop on Sutton and Barto's Dyna maze: Figure 8.2 (steps per episode with
//! 0, 5 and 50 planning steps) and Example 8.4 (prioritized sweeping against Dyna-Q on mazes of
//! growing resolution), with vsam's planners run between real steps.

use crate::stats::Summary;
use qlearn::{
    Agent, EpsilonGreedyRandomTies, GridWorld, Planner, QLearning, QTable, StepSize, Tabular,
    Trainer, UpdateRule,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use serde::Serialize;
use somrl_traits::{Constant, Environment, Policy, Transition};
use vsam::{DynaQPlanner, PrioritizedSweepingPlanner};

/// The book's parameters of the Dyna maze (Example 8.1).
pub const GAMMA: f64 = 0.95;
/// The step size of Example 8.1.
pub const ALPHA: f64 = 0.1;
/// The exploration of Example 8.1.
pub const EPSILON: f64 = 0.1;

/// The seed of run `run` of setting `tag` from the user's `seed`: every run its own stream, the
/// same for the same arguments.
pub fn run_seed(seed: u64, tag: u64, run: u64) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (tag << 32) ^ run
}

/// Figure 8.2's numbers for one number of planning steps.
#[derive(Debug, Clone, Serialize)]
pub struct Curve {
    /// Planning updates per real step.
    pub planning: usize,
    /// Steps of each episode, one list per run.
    pub lengths: Vec<Vec<u64>>,
    /// Mean and 95% interval over the runs, per episode.
    pub per_episode: Vec<Summary>,
    /// The fraction of the runs whose greedy path is a shortest one after each episode.
    pub greedy_shortest: Vec<f64>,
}

/// One run of Dyna-Q on the Dyna maze with `planning` planning updates per real step, through
/// qlearn's `Trainer` and vsam's `DynaQPlanner`: the steps of each of `episodes` episodes (at
/// most `max_steps` each), and whether the greedy path is a shortest one after each.
pub fn dyna_q_run(
    planning: usize,
    episodes: usize,
    max_steps: u64,
    seed: u64,
) -> Result<Run, Box<dyn std::error::Error>> {
    let mut env = GridWorld::dyna_maze();
    let (ns, na) = (env.n_states(), env.n_actions());
    let mut agent = Agent::builder()
        .fixed(Tabular::new(ns))
        .policy(EpsilonGreedyRandomTies::new(Constant::new(EPSILON)?)?)
        .step_size(StepSize::global(Constant::new(ALPHA)?)?)
        .gamma(GAMMA)
        .table(QTable::builder().n_states(ns).n_actions(na).build()?)
        .build()?;
    let mut planner = DynaQPlanner::builder(ns, na)
        .alpha(ALPHA)
        .gamma(GAMMA)
        .planning(planning)
        .build()?;
    // One episode a call (the same steps as one call for all episodes: the trainer runs its
    // episodes one after the other on the same generator), to look at the greedy path between.
    let trainer = Trainer::builder()
        .episodes(1)
        .max_steps(max_steps)
        .build()?;
    let mut rng = StdRng::seed_from_u64(seed);
    let shortest = env.shortest_path_steps();
    let (mut lengths, mut greedy) = (Vec::new(), Vec::new());
    for _ in 0..episodes {
        let report =
            trainer.train_planned(&mut env, &mut agent, &mut planner, &mut (), &mut rng)?;
        lengths.extend(report.lengths);
        greedy.push(env.greedy_steps(agent.table())? == shortest);
    }
    Ok(Run { lengths, greedy })
}

/// One run of [`dyna_q_run`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Run {
    /// The steps of each episode.
    pub lengths: Vec<u64>,
    /// After each episode, whether the greedy policy (ties to the lowest index) takes a
    /// shortest path (14 steps).
    pub greedy: Vec<bool>,
}

/// Figure 8.2: `runs` runs of `episodes` episodes for each number of planning steps.
pub fn figure_8_2(
    plannings: &[usize],
    runs: usize,
    episodes: usize,
    seed: u64,
    mut tick: impl FnMut(),
) -> Result<Vec<Curve>, Box<dyn std::error::Error>> {
    let mut curves = Vec::new();
    for &n in plannings {
        let (mut lengths, mut greedy) = (Vec::new(), vec![0usize; episodes]);
        for run in 0..runs {
            let r = dyna_q_run(n, episodes, 1_000_000, run_seed(seed, n as u64, run as u64))?;
            for (count, g) in greedy.iter_mut().zip(&r.greedy) {
                *count += usize::from(*g);
            }
            lengths.push(r.lengths);
            tick();
        }
        let per_episode = (0..episodes)
            .map(|e| Summary::of(&lengths.iter().map(|l| l[e] as f64).collect::<Vec<_>>()))
            .collect();
        curves.push(Curve {
            planning: n,
            lengths,
            per_episode,
            greedy_shortest: greedy.iter().map(|g| *g as f64 / runs as f64).collect(),
        });
    }
    Ok(curves)
}

/// Which planner learns in [`updates_until_optimal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Method {
    /// Dyna-Q: a direct Q-learning update of each real step, then `n` planning updates.
    DynaQ,
    /// Prioritized sweeping as in the book's box: no direct update, at most `n` updates from the
    /// queue after each real step.
    PrioritizedSweeping,
}

/// Example 8.4's parameters: the book gives n = 5; alpha and theta it does not give.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SweepParams {
    /// Updates per real step.
    pub planning: usize,
    /// The step size of every update.
    pub alpha: f64,
    /// Prioritized sweeping's threshold.
    pub theta: f64,
    /// The most real steps of a run before it counts as not having found the path.
    pub max_real_steps: u64,
    /// The relaxed criterion: a greedy path of at most `slack x` the shortest (the book does not
    /// say how near "optimal" must be; an exactly shortest path is counted too).
    pub slack: f64,
}

/// When a run found the path: the updates of Q made until then, `None` if not within the run's
/// real steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Found {
    /// Until the greedy path was a shortest one.
    pub shortest: Option<u64>,
    /// Until it was at most `slack` times the shortest.
    pub near: Option<u64>,
}

/// The updates of Q (direct and planned) made until the greedy policy goes from the start to
/// the goal in the fewest steps, and in at most `slack` times the fewest (checked after each
/// episode), in the Dyna maze at `factor` times its resolution; `None` when `max_real_steps`
/// real steps did not find it.
pub fn updates_until_optimal(
    method: Method,
    factor: usize,
    p: SweepParams,
    seed: u64,
) -> Result<Found, Box<dyn std::error::Error>> {
    let mut env = GridWorld::dyna_maze_scaled(factor)?;
    let (ns, na) = (env.n_states(), env.n_actions());
    let mut rng = StdRng::seed_from_u64(seed);
    let mut q = QTable::new(ns, na, 0.0)?;
    let policy = EpsilonGreedyRandomTies::new(Constant::new(EPSILON)?)?;
    let mut dyna = DynaQPlanner::builder(ns, na)
        .alpha(p.alpha)
        .gamma(GAMMA)
        .planning(p.planning)
        .build()?;
    let mut sweep = PrioritizedSweepingPlanner::builder(ns, na)
        .alpha(p.alpha)
        .gamma(GAMMA)
        .theta(p.theta)
        .planning(p.planning)
        .build()?;
    let shortest = env
        .shortest_path_steps()
        .ok_or("the maze has no way to the goal")?;
    let limit = (shortest as f64 * p.slack).floor() as u64;
    let mut rule = QLearning::default();
    let (mut real, mut direct) = (0u64, 0u64);
    let mut found = Found {
        shortest: None,
        near: None,
    };
    while real < p.max_real_steps {
        let mut s = env.reset(&mut rng)?;
        loop {
            let a = policy.choose(q.row(s)?, real, &mut rng)?;
            let out = env.step(a, &mut rng)?;
            let t = Transition::new(s, a, out.reward, out.observation, out.terminated);
            match method {
                Method::DynaQ => {
                    rule.update(&mut q, &t, None, p.alpha, GAMMA, real, &mut rng)?;
                    direct += 1;
                    dyna.plan(&mut q, &t, &mut rng)?;
                }
                Method::PrioritizedSweeping => sweep.plan(&mut q, &t, &mut rng)?,
            }
            real += 1;
            s = out.observation;
            if out.terminated || real >= p.max_real_steps {
                break;
            }
        }
        let steps = env.greedy_steps(&q)?;
        let updates = direct + dyna.updates() + sweep.updates();
        if found.near.is_none() && steps.is_some_and(|n| n <= limit) {
            found.near = Some(updates);
        }
        if steps == Some(shortest) {
            found.shortest = Some(updates);
            return Ok(found);
        }
    }
    Ok(found)
}

/// Example 8.4's numbers for one method at one resolution.
#[derive(Debug, Clone, Serialize)]
pub struct SweepPoint {
    /// The method.
    pub method: Method,
    /// The resolution factor.
    pub factor: usize,
    /// Free cells (the book's "gridworld size (#states)").
    pub states: usize,
    /// Updates until found, per run.
    pub updates: Vec<Found>,
    /// Until a shortest path, over the runs that found one.
    pub shortest: Option<Summary>,
    /// Runs that did not find a shortest path.
    pub shortest_missing: usize,
    /// Until a path of at most `slack` times the shortest, over the runs that found one.
    pub near: Option<Summary>,
    /// Runs that did not find a path that short.
    pub near_missing: usize,
}

/// Example 8.4: both methods at each resolution factor, `runs` runs each.
pub fn example_8_4(
    factors: &[usize],
    runs: usize,
    p: SweepParams,
    seed: u64,
    mut tick: impl FnMut(),
) -> Result<Vec<SweepPoint>, Box<dyn std::error::Error>> {
    let mut points = Vec::new();
    for &factor in factors {
        for (tag, method) in [(100, Method::DynaQ), (200, Method::PrioritizedSweeping)] {
            let mut updates = Vec::new();
            for run in 0..runs {
                let s = run_seed(seed, tag + factor as u64, run as u64);
                updates.push(updates_until_optimal(method, factor, p, s)?);
                tick();
            }
            let of = |pick: fn(&Found) -> Option<u64>| {
                let found: Vec<f64> = updates.iter().filter_map(pick).map(|u| u as f64).collect();
                let missing = updates.len() - found.len();
                ((!found.is_empty()).then(|| Summary::of(&found)), missing)
            };
            let (shortest, shortest_missing) = of(|f| f.shortest);
            let (near, near_missing) = of(|f| f.near);
            points.push(SweepPoint {
                method,
                factor,
                states: 47 * factor * factor,
                updates,
                shortest,
                shortest_missing,
                near,
                near_missing,
            });
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planning_shortens_the_second_episode_and_runs_repeat() {
        let a = dyna_q_run(50, 3, 1_000_000, 7).unwrap();
        assert_eq!(a, dyna_q_run(50, 3, 1_000_000, 7).unwrap());
        let zero = dyna_q_run(0, 3, 1_000_000, 7).unwrap();
        assert!(a.lengths[1] < zero.lengths[1], "{a:?} {zero:?}");
        // One episode a call is the trainer's run of them all.
        let mut env = GridWorld::dyna_maze();
        let mut agent = Agent::builder()
            .fixed(Tabular::new(54))
            .policy(EpsilonGreedyRandomTies::new(Constant::new(EPSILON).unwrap()).unwrap())
            .step_size(StepSize::global(Constant::new(ALPHA).unwrap()).unwrap())
            .gamma(GAMMA)
            .table(QTable::builder().n_states(54).n_actions(4).build().unwrap())
            .build()
            .unwrap();
        let mut planner = DynaQPlanner::builder(54, 4).planning(50).build().unwrap();
        let all = Trainer::builder()
            .episodes(3)
            .max_steps(1_000_000)
            .build()
            .unwrap();
        let report = all
            .train_planned(
                &mut env,
                &mut agent,
                &mut planner,
                &mut (),
                &mut StdRng::seed_from_u64(7),
            )
            .unwrap();
        assert_eq!(report.lengths, a.lengths);
    }

    #[test]
    fn both_methods_find_the_shortest_path_of_the_book_maze() {
        let p = SweepParams {
            planning: 5,
            alpha: 0.5,
            theta: 1e-4,
            max_real_steps: 200_000,
            slack: 1.0,
        };
        let d = updates_until_optimal(Method::DynaQ, 1, p, 3).unwrap();
        let s = updates_until_optimal(Method::PrioritizedSweeping, 1, p, 3).unwrap();
        assert!(d.shortest.is_some() && s.shortest.is_some(), "{d:?} {s:?}");
        assert!(d.near <= d.shortest && s.near <= s.shortest);
    }
}
