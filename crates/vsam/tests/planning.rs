//! The planners against exact answers.

use qlearn::{FrozenLake, GridWorld, QTable, StepSize, Tabular};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, Constant, StateId};
use std::sync::LazyLock;
use vsam::{
    ExplicitModel, Outcome, StateActionMap, TransitionModel, Unvisited, dyna_q,
    prioritized_sweeping, record_random, replay_q_learning, value_iteration,
};

/// The 4 x 4 slippery FrozenLake of Gymnasium: qlearn's, which its tests compare with
/// Gymnasium's own table entry for entry.
static LAKE: LazyLock<FrozenLake> = LazyLock::new(|| FrozenLake::four_by_four(true));

/// P(s' | s, a) and the rewards as plain arrays: (next, probability, reward, terminal); none in
/// the holes and the goal, where no action is ever taken.
fn frozen_lake_outcomes(s: usize, a: usize) -> Vec<(usize, f64, f64, bool)> {
    let (row, col) = LAKE.coords(StateId::new(s));
    if matches!(LAKE.map()[row].as_bytes()[col], b'H' | b'G') {
        return vec![];
    }
    let outcomes = LAKE.model().outcomes(StateId::new(s), ActionId::new(a));
    outcomes
        .unwrap()
        .iter()
        .map(|o| (o.next.index(), o.probability, o.reward, o.terminal))
        .collect()
}

/// Q* by Jacobi value iteration on the plain arrays, written independently of the crate.
fn q_star(gamma: f64) -> Vec<f64> {
    let mut q = vec![0.0; 64];
    loop {
        let v: Vec<f64> = (0..16)
            .map(|s| (0..4).map(|a| q[s * 4 + a]).fold(f64::MIN, f64::max))
            .collect();
        let mut next = vec![0.0; 64];
        for s in 0..16 {
            for a in 0..4 {
                next[s * 4 + a] = frozen_lake_outcomes(s, a)
                    .iter()
                    .map(|(n, p, r, t)| p * (r + if *t { 0.0 } else { gamma * v[*n] }))
                    .sum();
            }
        }
        let delta = next
            .iter()
            .zip(&q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        q = next;
        if delta < 1e-14 {
            return q;
        }
    }
}

fn frozen_lake() -> ExplicitModel {
    let mut m = ExplicitModel::new(16, 4).unwrap();
    for s in 0..16 {
        for a in 0..4 {
            let outs: Vec<Outcome> = frozen_lake_outcomes(s, a)
                .into_iter()
                .map(|(n, p, r, t)| Outcome::new(StateId::new(n), p, r, t))
                .collect();
            if !outs.is_empty() {
                m.set(StateId::new(s), ActionId::new(a), outs).unwrap();
            }
        }
    }
    m
}

#[test]
fn value_iteration_solves_the_slippery_frozen_lake_to_1e_8() {
    let gamma = 0.99;
    let expected = q_star(gamma);
    let (q, report) =
        value_iteration(&frozen_lake(), gamma, 1e-12, 100_000, Unvisited::Ignore).unwrap();
    assert!(report.converged);
    let worst = q
        .values()
        .iter()
        .zip(&expected)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-8, "max |Q - Q*| = {worst:e}");
    // The known optimal values: V*(start) is about 0.542 for gamma 0.99.
    let v0 = q.max_value(StateId::new(0)).unwrap();
    assert!((v0 - 0.5420).abs() < 1e-3, "{v0}");
}

fn maze() -> GridWorld {
    let mut g = GridWorld::new(8, 8).unwrap();
    for y in 0..6 {
        g = g.with_wall(3, y).unwrap();
    }
    for y in 2..8 {
        g = g.with_wall(5, y).unwrap();
    }
    g.with_goal(7, 7, 10.0)
        .unwrap()
        .with_step_reward(0.0)
        .unwrap()
}

/// The exact model of a deterministic gridworld.
fn grid_model(g: &GridWorld) -> ExplicitModel {
    let mut m = ExplicitModel::new(g.n_states(), 4).unwrap();
    for s in 0..g.n_states() {
        if !matches!(g.cell(StateId::new(s)), Some(qlearn::Cell::Free)) {
            continue;
        }
        for a in 0..4 {
            let (n, r, t) = g.model(StateId::new(s), ActionId::new(a)).unwrap();
            m.set(
                StateId::new(s),
                ActionId::new(a),
                vec![Outcome::new(n, 1.0, r, t)],
            )
            .unwrap();
        }
    }
    m
}

#[test]
fn prioritized_sweeping_reaches_the_values_with_fewer_backups_than_value_iteration() {
    let m = grid_model(&maze());
    let (vi, vr) = value_iteration(&m, 0.95, 1e-10, 100_000, Unvisited::Ignore).unwrap();
    let (ps, pr) = prioritized_sweeping(&m, 0.95, 1e-12, 10_000_000, Unvisited::Ignore).unwrap();
    assert!(vr.converged && pr.converged);
    assert!(ps.max_abs_diff(&vi).unwrap() < 1e-8);
    eprintln!(
        "value iteration: {} backups in {} sweeps; prioritized sweeping: {} backups",
        vr.updates, vr.sweeps, pr.updates
    );
    assert!(
        pr.updates < vr.updates / 2,
        "{} vs {}",
        pr.updates,
        vr.updates
    );
}

#[test]
fn replay_q_learning_on_a_deterministic_model_converges_to_value_iteration() {
    let m = grid_model(&maze());
    let (vi, _) = value_iteration(&m, 0.9, 1e-12, 100_000, Unvisited::Ignore).unwrap();
    let mut rng = StdRng::seed_from_u64(4);
    let alpha = StepSize::Global(Constant::new(1.0).unwrap());
    let (q, report) = replay_q_learning(
        &m,
        0.9,
        &alpha,
        5_000_000,
        1e-13,
        Unvisited::Ignore,
        &mut rng,
    )
    .unwrap();
    assert!(report.converged, "{report:?}");
    assert!(q.max_abs_diff(&vi).unwrap() < 1e-9);
    // With a visit-count step size on the stochastic lake it approaches Q* too, more slowly.
    let lake = frozen_lake();
    let (lake_vi, _) = value_iteration(&lake, 0.9, 1e-12, 100_000, Unvisited::Ignore).unwrap();
    let (lq, _) = replay_q_learning(
        &lake,
        0.9,
        &StepSize::visit_count(0.7).unwrap(),
        400_000,
        0.0,
        Unvisited::Ignore,
        &mut rng,
    )
    .unwrap();
    assert!(lq.max_abs_diff(&lake_vi).unwrap() < 0.05);
}

#[test]
fn unvisited_pairs_are_ignored_or_fixed() {
    // Two states; from 0 only action 0 is known, leading to 1 (terminal, reward 1).
    let mut m = ExplicitModel::new(2, 2).unwrap();
    m.set(
        StateId::new(0),
        ActionId::new(0),
        vec![Outcome::new(StateId::new(1), 1.0, 1.0, true)],
    )
    .unwrap();
    let (q, _) = value_iteration(&m, 0.9, 1e-12, 100, Unvisited::Ignore).unwrap();
    assert_eq!(q.values(), &[1.0, 0.0, 0.0, 0.0]);
    let (q, _) = value_iteration(&m, 0.9, 1e-12, 100, Unvisited::Fixed(5.0)).unwrap();
    assert_eq!(q.values(), &[1.0, 5.0, 5.0, 5.0]);
    assert_eq!(
        q.greedy_policy()[0],
        ActionId::new(1),
        "optimism seeks the unknown"
    );
    assert!(value_iteration(&m, 0.9, 1e-12, 100, Unvisited::Fixed(f64::NAN)).is_err());
}

#[test]
fn dyna_q_learns_the_maze_faster_with_more_planning() {
    let g = maze().with_step_reward(-1.0).unwrap();
    let run = |planning: usize| {
        let mut env = g.clone();
        let mut rng = StdRng::seed_from_u64(9);
        let policy = qlearn::EpsilonGreedy::new(Constant::new(0.1).unwrap()).unwrap();
        let alpha = StepSize::Global(Constant::new(0.5).unwrap());
        dyna_q(
            &mut env,
            &Tabular::new(64),
            &policy,
            &alpha,
            0.95,
            planning,
            15,
            2_000,
            &mut rng,
        )
        .unwrap()
    };
    let none = run(0);
    let lots = run(50);
    let steps = |o: &vsam::DynaOutcome| o.episode_lengths.iter().sum::<u64>();
    assert!(
        steps(&lots) < steps(&none),
        "{} vs {}",
        steps(&lots),
        steps(&none)
    );
    assert!(lots.planning_updates >= 50 * (lots.real_steps - 1));
    assert_eq!(lots.map.n_records(), lots.real_steps);
    // The planned table's greedy path reaches the goal: 7 + 7 moves plus the detours.
    let path = g.greedy_path(&lots.table, 100).unwrap();
    assert_eq!(*path.last().unwrap(), StateId::new(63));
}

#[test]
fn a_map_recorded_from_a_deterministic_world_plans_like_its_exact_model() {
    let g = maze();
    let mut env = g.clone();
    let mut map = StateActionMap::new(64, 4).unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    record_random(&mut env, &Tabular::new(64), &mut map, 50_000, &mut rng).unwrap();
    assert_eq!(
        map.pairs_seen(),
        map.pairs_possible() - 4,
        "every pair but the goal's"
    );
    // Deterministic: each recorded pair has exactly one outcome, with probability 1.
    for s in map.mapped_states() {
        for a in 0..4 {
            let outs = map.outcomes(s, ActionId::new(a));
            assert!(outs.len() <= 1 && outs.iter().all(|o| o.probability == 1.0));
        }
    }
    let (from_map, _) = value_iteration(&map, 0.9, 1e-12, 10_000, Unvisited::Ignore).unwrap();
    let (exact, _) =
        value_iteration(&grid_model(&g), 0.9, 1e-12, 10_000, Unvisited::Ignore).unwrap();
    assert!(from_map.max_abs_diff(&exact).unwrap() < 1e-9);
    let _: QTable = from_map;
}
