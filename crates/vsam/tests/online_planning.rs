//! Planning between real steps: vsam's planners in qlearn's agent and trainer, against the
//! book's algorithms written out and against the offline planners.

use qlearn::{
    Agent, EpsilonGreedyRandomTies, GridWorld, Planner, QLearning, QTable, StepSize, Tabular,
    Trainer,
};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use somrl_traits::{ActionId, Constant, Environment, Policy, StateId, Transition};
use vsam::{
    DynaQPlanner, DynaSampling, PrioritizedSweepingPlanner, StateActionMap, TransitionModel,
    Unvisited, ValueIteration,
};

type MazeAgent =
    Agent<qlearn::Fixed<Tabular>, EpsilonGreedyRandomTies<Constant>, QLearning, Constant>;

fn agent(env: &GridWorld, alpha: f64) -> MazeAgent {
    Agent::builder()
        .fixed(Tabular::new(env.n_states()))
        .policy(EpsilonGreedyRandomTies::new(Constant::new(0.1).unwrap()).unwrap())
        .update_rule(QLearning::default())
        .step_size(StepSize::global(Constant::new(alpha).unwrap()).unwrap())
        .gamma(0.95)
        .table(
            QTable::builder()
                .n_states(env.n_states())
                .n_actions(4)
                .build()
                .unwrap(),
        )
        .build()
        .unwrap()
}

/// `episodes` episodes of at most `max_steps` steps with `planner`, from `seed`.
fn train<P: Planner>(
    env: &mut GridWorld,
    agent: &mut MazeAgent,
    planner: &mut P,
    episodes: usize,
    max_steps: u64,
    seed: u64,
) -> qlearn::TrainingReport {
    Trainer::builder()
        .episodes(episodes)
        .max_steps(max_steps)
        .build()
        .unwrap()
        .train_planned(
            env,
            agent,
            planner,
            &mut (),
            &mut StdRng::seed_from_u64(seed),
        )
        .unwrap()
}

#[test]
fn no_planning_is_the_agent_alone_bit_for_bit() {
    let env = GridWorld::dyna_maze();
    let trainer = Trainer::builder()
        .episodes(8)
        .max_steps(5_000)
        .build()
        .unwrap();
    let (mut a, mut b, mut c) = (agent(&env, 0.1), agent(&env, 0.1), agent(&env, 0.1));
    let mut planner = DynaQPlanner::builder(54, 4).planning(0).build().unwrap();
    let ra = trainer
        .train(
            &mut env.clone(),
            &mut a,
            &mut (),
            &mut StdRng::seed_from_u64(4),
        )
        .unwrap();
    let rb = trainer
        .train_planned(
            &mut env.clone(),
            &mut b,
            &mut planner,
            &mut (),
            &mut StdRng::seed_from_u64(4),
        )
        .unwrap();
    let rc = trainer
        .train_planned(
            &mut env.clone(),
            &mut c,
            &mut (),
            &mut (),
            &mut StdRng::seed_from_u64(4),
        )
        .unwrap();
    assert_eq!((&ra, &ra), (&rb, &rc));
    assert_eq!(a.table().values(), b.table().values());
    assert_eq!(a.table().values(), c.table().values());
    // The planner recorded every real step.
    assert_eq!(planner.model().n_records(), ra.lengths.iter().sum::<u64>());
    assert_eq!(planner.updates(), 0);
}

/// Tabular Dyna-Q as Sutton and Barto's box of section 8.2 writes it, with the draws in the
/// order the planner makes them (a state, an action taken in it, then the model's one uniform
/// draw of the outcome, which a deterministic model ignores).
fn books_dyna_q(env: &mut GridWorld, n: usize, episodes: usize, seed: u64) -> (Vec<f64>, Vec<u64>) {
    let (alpha, gamma) = (0.1, 0.95);
    let policy = EpsilonGreedyRandomTies::new(Constant::new(0.1).unwrap()).unwrap();
    let mut q = QTable::new(54, 4, 0.0).unwrap();
    let mut model: Vec<Option<(f64, StateId, bool)>> = vec![None; 54 * 4];
    let mut observed: Vec<usize> = Vec::new();
    let mut taken: Vec<Vec<usize>> = vec![Vec::new(); 54];
    let mut rng = StdRng::seed_from_u64(seed);
    let mut lengths = Vec::new();
    let mut t = 0u64;
    let update = |q: &mut QTable, s: StateId, a: ActionId, r: f64, s2: StateId, end: bool| {
        let future = if end { 0.0 } else { q.max_value(s2).unwrap() };
        let old = q.get(s, a).unwrap();
        q.set(s, a, old + alpha * (r + gamma * future - old))
            .unwrap();
    };
    for _ in 0..episodes {
        // (a) S <- current (nonterminal) state
        let mut s = env.reset(&mut rng).unwrap();
        // (b) A <- epsilon-greedy(S, Q)
        let mut a = policy.choose(q.row(s).unwrap(), t, &mut rng).unwrap();
        let mut steps = 0;
        loop {
            // (c) take A; observe R, S'
            let out = env.step(a, &mut rng).unwrap();
            let (r, s2, end) = (out.reward, out.observation, out.terminated);
            // (d) direct RL
            update(&mut q, s, a, r, s2, end);
            // (e) Model(S, A) <- R, S'
            model[s.index() * 4 + a.index()] = Some((r, s2, end));
            if taken[s.index()].is_empty() {
                observed.push(s.index());
            }
            if !taken[s.index()].contains(&a.index()) {
                taken[s.index()].push(a.index());
            }
            // (f) n times: a random observed state, a random action taken in it
            for _ in 0..n {
                let ps = observed[rng.random_range(0..observed.len())];
                let pa = taken[ps][rng.random_range(0..taken[ps].len())];
                let _outcome_draw = rng.random::<f64>();
                let (pr, ps2, pend) = model[ps * 4 + pa].unwrap();
                update(&mut q, StateId::new(ps), ActionId::new(pa), pr, ps2, pend);
            }
            t += 1;
            steps += 1;
            if end {
                break;
            }
            s = s2;
            a = policy.choose(q.row(s).unwrap(), t, &mut rng).unwrap();
        }
        lengths.push(steps);
    }
    (q.values().to_vec(), lengths)
}

#[test]
fn the_trainer_with_the_dyna_q_planner_is_the_books_tabular_dyna_q_bit_for_bit() {
    for n in [0, 5, 50] {
        let mut env = GridWorld::dyna_maze();
        let (book_q, book_lengths) = books_dyna_q(&mut env.clone(), n, 12, 21);
        let mut a = agent(&env, 0.1);
        let mut planner = DynaQPlanner::builder(54, 4)
            .alpha(0.1)
            .gamma(0.95)
            .planning(n)
            .build()
            .unwrap();
        let report = train(&mut env, &mut a, &mut planner, 12, 1_000_000, 21);
        assert_eq!(report.lengths, book_lengths, "n = {n}");
        assert_eq!(a.table().values(), book_q.as_slice(), "n = {n}");
        assert_eq!(
            planner.updates(),
            n as u64 * book_lengths.iter().sum::<u64>()
        );
    }
}

#[test]
fn more_planning_reaches_the_short_path_in_fewer_episodes() {
    // The book's Figure 8.2 in small: the second episode, over 6 runs.
    let second = |n: usize| -> u64 {
        (0..6)
            .map(|seed| {
                let mut env = GridWorld::dyna_maze();
                books_dyna_q(&mut env, n, 2, 100 + seed).1[1]
            })
            .sum()
    };
    let (none, five, fifty) = (second(0), second(5), second(50));
    assert!(fifty < five && five < none, "{fifty} {five} {none}");
    assert!(fifty / 6 < 60, "{fifty}");
}

#[test]
fn pair_sampling_draws_pairs_uniformly_and_still_learns() {
    let env = GridWorld::dyna_maze();
    let mut a = agent(&env, 0.1);
    let mut planner = DynaQPlanner::builder(54, 4)
        .planning(20)
        .sampling(DynaSampling::Pair)
        .build()
        .unwrap();
    let report = train(&mut env.clone(), &mut a, &mut planner, 30, 100_000, 2);
    assert!(*report.lengths.last().unwrap() < 40, "{:?}", report.lengths);
}

#[test]
fn prioritized_sweeping_drains_to_the_value_iteration_of_its_model() {
    // Real steps of a random walk in the Dyna maze, given to the planner with room to finish
    // every sweep; at the end no priority exceeds theta, so the table is the fixed point of the
    // model it learned: value iteration's with untried pairs at 0 taking part in the max.
    let mut env = GridWorld::dyna_maze();
    let mut rng = StdRng::seed_from_u64(5);
    let mut q = QTable::new(54, 4, 0.0).unwrap();
    let mut planner = PrioritizedSweepingPlanner::builder(54, 4)
        .alpha(1.0)
        .gamma(0.95)
        .theta(1e-13)
        .planning(100_000)
        .build()
        .unwrap();
    let mut map = StateActionMap::new(54, 4).unwrap();
    let mut s = env.reset(&mut rng).unwrap();
    for _ in 0..3_000 {
        let a = ActionId::new(rng.random_range(0..4));
        let out = env.step(a, &mut rng).unwrap();
        let t = Transition::new(s, a, out.reward, out.observation, out.terminated);
        planner.plan(&mut q, &t, &mut rng).unwrap();
        map.record(&t).unwrap();
        s = if out.terminated {
            env.reset(&mut rng).unwrap()
        } else {
            out.observation
        };
    }
    assert_eq!(planner.queued(), 0);
    let (vi, _) = ValueIteration::builder()
        .gamma(0.95)
        .tolerance(1e-14)
        .unvisited(Unvisited::Fixed(0.0))
        .build()
        .unwrap()
        .run(&map)
        .unwrap();
    let diff = q.max_abs_diff(&vi).unwrap();
    assert!(diff < 1e-10, "{diff}");
    assert!(env.greedy_steps(&q).unwrap() == env.shortest_path_steps());
}

#[test]
fn prioritized_sweeping_spends_at_most_n_updates_a_step_and_repeats_for_a_seed() {
    let run = || {
        let env = GridWorld::dyna_maze();
        let mut a = agent(&env, 0.1);
        let mut planner = PrioritizedSweepingPlanner::builder(54, 4)
            .planning(5)
            .build()
            .unwrap();
        let report = train(&mut env.clone(), &mut a, &mut planner, 10, 100_000, 8);
        let steps: u64 = report.lengths.iter().sum();
        assert!(planner.updates() <= 5 * steps);
        assert!(planner.queued() <= 54 * 4);
        (a.into_table(), report)
    };
    let (q1, r1) = run();
    let (q2, r2) = run();
    assert_eq!(q1.values(), q2.values());
    assert_eq!(r1, r2);
}

#[test]
fn a_step_the_planner_cannot_record_is_a_planner_error_and_ends_the_episode() {
    let env = GridWorld::dyna_maze();
    let mut a = agent(&env, 0.1);
    // A model of 10 states for a world of 54.
    let mut small = DynaQPlanner::builder(10, 4).build().unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let mut world = env.clone();
    let mut x = world.reset(&mut rng).unwrap();
    a.start(&x, &mut rng).unwrap();
    let mut err = None;
    for _ in 0..200 {
        let act = a.step_planned(0.0, &x, false, false, &mut small, &mut rng);
        match act {
            Ok(Some(next)) => x = world.step(next, &mut rng).unwrap().observation,
            Ok(None) => unreachable!("no episode end"),
            Err(e) => {
                err = Some(e);
                break;
            }
        }
    }
    assert!(matches!(err, Some(qlearn::Error::Planner(_))), "{err:?}");
    // The episode is over: a step needs a new start.
    assert!(matches!(
        a.step(0.0, &x, false, false, &mut rng),
        Err(qlearn::Error::NotStarted)
    ));
    let mut sweep = PrioritizedSweepingPlanner::builder(10, 4).build().unwrap();
    let t = Transition::new(
        StateId::new(20),
        ActionId::new(0),
        0.0,
        StateId::new(11),
        false,
    );
    let mut q = QTable::new(54, 4, 0.0).unwrap();
    assert!(matches!(
        sweep.plan(&mut q, &t, &mut rng),
        Err(qlearn::Error::Planner(_))
    ));
    // A table smaller than the model is the table's error.
    let mut tiny = QTable::new(2, 4, 0.0).unwrap();
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        1.0,
        StateId::new(5),
        false,
    );
    assert!(matches!(
        DynaQPlanner::builder(10, 4)
            .planning(3)
            .build()
            .unwrap()
            .plan(&mut tiny, &t, &mut rng),
        Err(qlearn::Error::StateOutOfRange { .. })
    ));
}

#[test]
fn the_planners_check_their_parameters() {
    let named = |e: vsam::Error, name: &str| {
        assert!(
            matches!(&e, vsam::Error::InvalidParameter(p) if p.name == name),
            "{e}"
        );
    };
    for alpha in [0.0, -0.1, 1.5, f64::NAN] {
        named(
            DynaQPlanner::builder(4, 2)
                .alpha(alpha)
                .build()
                .unwrap_err(),
            "alpha",
        );
        named(
            PrioritizedSweepingPlanner::builder(4, 2)
                .alpha(alpha)
                .build()
                .unwrap_err(),
            "alpha",
        );
    }
    for gamma in [1.0, -0.1, f64::NAN] {
        named(
            DynaQPlanner::builder(4, 2)
                .gamma(gamma)
                .build()
                .unwrap_err(),
            "gamma",
        );
        named(
            PrioritizedSweepingPlanner::builder(4, 2)
                .gamma(gamma)
                .build()
                .unwrap_err(),
            "gamma",
        );
    }
    for theta in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        named(
            PrioritizedSweepingPlanner::builder(4, 2)
                .theta(theta)
                .build()
                .unwrap_err(),
            "theta",
        );
    }
    assert!(matches!(
        DynaQPlanner::builder(0, 2).build(),
        Err(vsam::Error::EmptyModel { .. })
    ));
    assert!(matches!(
        PrioritizedSweepingPlanner::builder(4, 0).build(),
        Err(vsam::Error::EmptyModel { .. })
    ));
    assert!(DynaQPlanner::builder(usize::MAX, 2).build().is_err());
    assert!(
        PrioritizedSweepingPlanner::builder(1 << 20, 1 << 13)
            .build()
            .is_err()
    );
}

#[test]
fn the_offline_dyna_q_table_values_untried_pairs_as_unvisited_says() {
    // -1 a step: every learned value is negative, so an untried pair left at 0 wins the greedy
    // choice (the leftover this option mends).
    let run = |unvisited: Unvisited| {
        let mut env = GridWorld::new(5, 5).unwrap().with_goal(4, 4, 0.0).unwrap();
        vsam::DynaQ::builder(StepSize::Global(Constant::new(0.5).unwrap()))
            .planning(5)
            .episodes(2)
            .max_steps(200)
            .unvisited(unvisited)
            .build()
            .unwrap()
            .run(
                &mut env,
                &Tabular::new(25),
                &qlearn::EpsilonGreedy::new(Constant::new(0.5).unwrap()).unwrap(),
                &mut StdRng::seed_from_u64(3),
            )
            .unwrap()
    };
    let tried_greedy = |o: &vsam::DynaOutcome| {
        (0..25).all(|s| {
            let s = StateId::new(s);
            let any = (0..4).any(|a| o.map.is_known(s, ActionId::new(a)));
            let g = ActionId::new(qlearn_argmax(o.table.row(s).unwrap()));
            !any || o.map.is_known(s, g)
        })
    };
    let pessimistic = run(Unvisited::Pessimistic);
    let ignore = run(Unvisited::Ignore);
    assert!(tried_greedy(&pessimistic));
    assert!(!tried_greedy(&ignore));
    // The tried pairs learned the same values either way, bit for bit.
    for p in 0..100 {
        let (s, a) = (StateId::new(p / 4), ActionId::new(p % 4));
        if pessimistic.map.is_known(s, a) {
            assert_eq!(
                pessimistic.table.get(s, a).unwrap(),
                ignore.table.get(s, a).unwrap()
            );
        } else {
            assert_eq!(ignore.table.get(s, a).unwrap(), 0.0);
        }
    }
    let fixed = run(Unvisited::Fixed(-100.0));
    for p in 0..100 {
        let (s, a) = (StateId::new(p / 4), ActionId::new(p % 4));
        if !fixed.map.is_known(s, a) {
            assert_eq!(fixed.table.get(s, a).unwrap(), -100.0);
        }
    }
}

/// The first index of the largest value (the table's greedy rule).
fn qlearn_argmax(row: &[f64]) -> usize {
    let mut best = 0;
    for (i, v) in row.iter().enumerate() {
        if *v > row[best] {
            best = i;
        }
    }
    best
}

#[test]
fn a_state_far_beyond_the_model_is_an_error_not_an_overflow() {
    // The pair's flat index was computed before the model checked the pair: a state near
    // usize::MAX overflowed (a panic in debug builds).
    let mut q = QTable::new(4, 2, 0.0).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let far = StateId::new(usize::MAX / 2 + 7);
    let t = Transition::new(far, ActionId::new(1), 1.0, StateId::new(0), false);
    let mut ps = PrioritizedSweepingPlanner::builder(4, 2).build().unwrap();
    assert!(ps.plan(&mut q, &t, &mut rng).is_err());
    let mut dyna = DynaQPlanner::builder(4, 2).build().unwrap();
    assert!(dyna.plan(&mut q, &t, &mut rng).is_err());
    assert_eq!(q, QTable::new(4, 2, 0.0).unwrap());
}
