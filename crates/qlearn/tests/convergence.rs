//! Learning reaches the right answers: Q* by value iteration, Sutton and Barto's cliff walking.

use qlearn::{
    Agent, Chain, DoubleQLearning, EpsilonGreedy, ExpectedSarsa, Fixed, GridWorld, QLearning,
    QLearningForm, QTable, Rewards, Sarsa, StepSize, Tabular, UpdateRule, run_episode,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, Constant, StateId, Transition};

/// Q* of a deterministic gridworld by value iteration, computed here from its model.
fn value_iteration(g: &GridWorld, gamma: f64) -> Vec<f64> {
    let (n, a) = (g.n_states(), 4);
    let mut q = vec![0.0; n * a];
    loop {
        let mut delta: f64 = 0.0;
        for s in 0..n {
            for act in 0..a {
                let (s2, r, done) = g.model(StateId::new(s), ActionId::new(act)).unwrap();
                let v2 = if done {
                    0.0
                } else {
                    (0..a)
                        .map(|b| q[s2.index() * a + b])
                        .fold(f64::MIN, f64::max)
                };
                let new = r + gamma * v2;
                delta = delta.max((new - q[s * a + act]).abs());
                q[s * a + act] = new;
            }
        }
        if delta < 1e-13 {
            return q;
        }
    }
}

fn maze() -> GridWorld {
    GridWorld::new(4, 4)
        .unwrap()
        .with_wall(1, 1)
        .unwrap()
        .with_wall(2, 1)
        .unwrap()
        .with_wall(1, 3)
        .unwrap()
        .with_goal(3, 3, 10.0)
        .unwrap()
}

/// The largest |Q - Q*| over the maze's reachable pairs after 4000 episodes of `rule` with an
/// epsilon-greedy behaviour.
fn error_to_q_star<U: UpdateRule>(rule: U, epsilon: f64) -> f64 {
    let g = maze();
    let gamma = 0.9;
    let q_star = value_iteration(&g, gamma);
    let mut agent = Agent::new(
        Fixed(Tabular::new(g.n_states())),
        EpsilonGreedy::new(Constant::new(epsilon).unwrap()).unwrap(),
        rule,
        StepSize::Global(Constant::new(0.5).unwrap()),
        gamma,
        QTable::new(g.n_states(), 4, 0.0).unwrap(),
    )
    .unwrap();
    let mut env = g.clone();
    let mut rng = StdRng::seed_from_u64(11);
    for _ in 0..4000 {
        run_episode(&mut env, &mut agent, 200, Rewards::Total, &mut rng).unwrap();
    }
    // Walls and the goal are never a state the agent is in: compare the reachable states.
    let mut worst: f64 = 0.0;
    for s in 0..g.n_states() {
        if matches!(g.cell(StateId::new(s)), Some(qlearn::Cell::Free)) {
            for a in 0..4 {
                let v = agent
                    .table()
                    .get(StateId::new(s), ActionId::new(a))
                    .unwrap();
                worst = worst.max((v - q_star[s * 4 + a]).abs());
            }
        }
    }
    worst
}

#[test]
fn q_learning_converges_to_the_value_iteration_q_star() {
    // Off-policy: a uniformly random behaviour visits every pair; Q-learning still learns Q*.
    let worst = error_to_q_star(QLearning::default(), 1.0);
    assert!(worst < 1e-6, "max |Q - Q*| = {worst:e}");
}

#[test]
fn watkins_q_lambda_converges_to_the_value_iteration_q_star() {
    // Off-policy too: its traces are cut after each exploratory action (half of them here).
    let rule = qlearn::WatkinsQLambda::builder()
        .lambda(0.9)
        .build()
        .unwrap();
    let worst = error_to_q_star(rule, 0.5);
    assert!(worst < 1e-6, "max |Q - Q*| = {worst:e}");
}

#[test]
fn both_papers_forms_of_q_learning_are_the_same_rule() {
    let mut rng = StdRng::seed_from_u64(3);
    let mut a = QTable::new(3, 2, 0.5).unwrap();
    let mut b = a.clone();
    let mut vsam = QLearning::new(QLearningForm::Incremental);
    let mut nxt = QLearning::new(QLearningForm::Convex);
    for i in 0..1000u64 {
        let t = Transition::new(
            StateId::new((i % 3) as usize),
            ActionId::new((i % 2) as usize),
            ((i * 7) % 5) as f64 / 4.0,
            StateId::new(((i + 1) % 3) as usize),
            i % 17 == 0,
        );
        let alpha = 1.0 / (1.0 + i as f64 / 100.0);
        vsam.update(&mut a, &t, None, alpha, 0.5, i, &mut rng)
            .unwrap();
        nxt.update(&mut b, &t, None, alpha, 0.5, i, &mut rng)
            .unwrap();
    }
    assert!(a.max_abs_diff(&b).unwrap() < 1e-12);
}

fn learn_cliff<U: UpdateRule>(rule: U, seed: u64) -> QTable {
    let mut env = GridWorld::cliff_walking();
    let mut agent = Agent::new(
        Fixed(Tabular::new(48)),
        EpsilonGreedy::new(Constant::new(0.1).unwrap()).unwrap(),
        rule,
        StepSize::Global(Constant::new(0.1).unwrap()),
        1.0,
        QTable::new(48, 4, 0.0).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..1000 {
        run_episode(&mut env, &mut agent, 10_000, Rewards::Total, &mut rng).unwrap();
    }
    agent.into_table()
}

#[test]
fn cliff_walking_sarsa_learns_the_safe_path_and_q_learning_the_optimal_one() {
    let env = GridWorld::cliff_walking();
    for seed in [1, 2, 3] {
        let q = env
            .greedy_path(&learn_cliff(QLearning::default(), seed), 200)
            .unwrap();
        // Optimal: up, 11 x right along the cliff edge (row 2), down into the goal.
        assert_eq!(q.len(), 14, "seed {seed}: {q:?}");
        assert!(q[1..13].iter().all(|s| env.coords(*s).1 == 2));
        let s = env.greedy_path(&learn_cliff(Sarsa, seed), 200).unwrap();
        assert_eq!(
            *s.last().unwrap(),
            StateId::new(47),
            "SARSA reaches the goal"
        );
        assert!(s.len() > 14, "seed {seed}: SARSA takes a detour");
        // The safe path leaves the row next to the cliff for the middle of the walk.
        let middle: Vec<_> = s
            .iter()
            .filter(|p| (3..9).contains(&env.coords(**p).0))
            .collect();
        assert!(
            middle.iter().all(|p| env.coords(**p).1 < 2),
            "seed {seed}: {s:?}"
        );
    }
}

#[test]
fn expected_sarsa_and_double_q_learning_solve_the_cliff_too() {
    let env = GridWorld::cliff_walking();
    let e = learn_cliff(ExpectedSarsa::new(Constant::new(0.1).unwrap()).unwrap(), 5);
    let path = env.greedy_path(&e, 200).unwrap();
    assert_eq!(*path.last().unwrap(), StateId::new(47));
    let base = QTable::new(48, 4, 0.0).unwrap();
    let d = learn_cliff(DoubleQLearning::for_table(&base), 5);
    assert!(env.greedy_path(&d, 200).is_ok());
}

#[test]
fn a_stochastic_chain_is_solved_by_expected_sarsa_with_visit_count_step_sizes() {
    let chain = Chain::new(6, 1.0).unwrap().with_slip(0.2).unwrap();
    let mut env = chain.clone();
    let mut agent = Agent::new(
        Fixed(Tabular::new(6)),
        EpsilonGreedy::new(Constant::new(0.3).unwrap()).unwrap(),
        ExpectedSarsa::new(Constant::new(0.0).unwrap()).unwrap(),
        StepSize::visit_count(0.8).unwrap(),
        0.9,
        QTable::new(6, 2, 0.0).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(9);
    for _ in 0..3000 {
        run_episode(&mut env, &mut agent, 500, Rewards::Total, &mut rng).unwrap();
    }
    // Right is better everywhere.
    for s in 0..5 {
        let row = agent.table().row(StateId::new(s)).unwrap();
        assert!(row[1] > row[0], "state {s}: {row:?}");
    }
    assert!(agent.visits(StateId::new(0), ActionId::new(1)).unwrap() > 0);
    // The model: from state 0, "right" reaches 1 with 0.8 and stays with 0.2.
    let o = chain.outcomes(StateId::new(0), ActionId::new(1)).unwrap();
    assert_eq!(o.len(), 2);
    assert!((o.iter().map(|x| x.1).sum::<f64>() - 1.0).abs() < 1e-15);
}

#[test]
fn truncation_bootstraps_and_termination_does_not() {
    let mut rng = StdRng::seed_from_u64(0);
    let mut q = QTable::new(2, 1, 0.0).unwrap();
    q.set(StateId::new(1), ActionId::new(0), 10.0).unwrap();
    let mut rule = QLearning::default();
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        1.0,
        StateId::new(1),
        false,
    );
    rule.update(&mut q, &t, None, 1.0, 0.5, 0, &mut rng)
        .unwrap();
    assert_eq!(q.get(StateId::new(0), ActionId::new(0)).unwrap(), 6.0);
    let mut t = t;
    t.terminated = true;
    rule.update(&mut q, &t, None, 1.0, 0.5, 0, &mut rng)
        .unwrap();
    assert_eq!(q.get(StateId::new(0), ActionId::new(0)).unwrap(), 1.0);

    // Through the agent: a time-limited gridworld, truncated but not terminated.
    let mut env = GridWorld::new(3, 1).unwrap().with_time_limit(1).unwrap();
    let mut agent = Agent::new(
        Fixed(Tabular::new(3)),
        qlearn::Greedy,
        QLearning::default(),
        StepSize::Global(Constant::new(1.0).unwrap()),
        0.5,
        QTable::from_values(
            4,
            0.0,
            vec![0.0, 0.0, 0.0, 0.0, 8.0, 8.0, 8.0, 8.0, 0.0, 0.0, 0.0, 0.0],
        )
        .unwrap(),
    )
    .unwrap();
    let ep = run_episode(&mut env, &mut agent, 100, Rewards::Total, &mut rng).unwrap();
    assert_eq!((ep.steps, ep.end), (1, qlearn::EpisodeEnd::Truncated));
    // Greedy picks action 0 (up): stays in state 0, so the bootstrap is from state 0 itself.
    assert_eq!(
        agent
            .table()
            .get(StateId::new(0), ActionId::new(0))
            .unwrap(),
        -1.0
    );
}
