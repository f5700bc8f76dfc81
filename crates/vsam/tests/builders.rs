//! The planners' builders (checked at `build`, the same results as the positional forms), the
//! shared parameter errors, the pessimistic default for unrecorded pairs, the recorded greedy
//! policy and the up-front checks of the exploration.

use qlearn::{GridWorld, QTable, StepSize, Tabular};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, ActionValues, Constant, StateId, Transition};
use vsam::{
    DynaQ, Error, ExplicitModel, Outcome, PrioritizedSweeping, RecordedGreedy, ReplayQLearning,
    ReplayReward, StateActionMap, Unvisited, ValueIteration, dyna_q, greedy_recorded,
    prioritized_sweeping, record_random, replay_q_learning_rewarded, value_iteration,
};

fn named(e: Result<impl std::fmt::Debug, Error>, name: &str) {
    match e {
        Err(Error::InvalidParameter(p)) => assert_eq!(p.name, name, "{p}"),
        other => panic!("expected InvalidParameter naming {name}, got {other:?}"),
    }
}

#[test]
fn every_builder_checks_its_parameters_at_build_time() {
    named(ValueIteration::builder().gamma(1.0).build(), "gamma");
    named(ValueIteration::builder().gamma(f64::NAN).build(), "gamma");
    named(
        ValueIteration::builder().tolerance(0.0).build(),
        "tolerance",
    );
    named(
        ValueIteration::builder()
            .unvisited(Unvisited::Fixed(f64::INFINITY))
            .build(),
        "unvisited",
    );
    named(PrioritizedSweeping::builder().gamma(-0.1).build(), "gamma");
    named(
        PrioritizedSweeping::builder().theta(f64::NAN).build(),
        "theta",
    );
    named(ReplayQLearning::builder().gamma(1.5).build(), "gamma");
    named(
        ReplayQLearning::builder().tolerance(-1.0).build(),
        "tolerance",
    );
    named(
        ReplayQLearning::builder()
            .unvisited(Unvisited::Fixed(f64::NAN))
            .build(),
        "unvisited",
    );
    // A step size outside (0, 1] is found from the schedule's bounds, before any update.
    let two = StepSize::Global(Constant::new(2.0).unwrap());
    named(
        ReplayQLearning::builder().step_size(two.clone()).build(),
        "step_size",
    );
    // A step size that is 0 everywhere; one that decays to 0 (LinearDecay 1 -> 0) passes the
    // build, as qlearn's agent lets it, and is refused at the update where it reaches 0.
    let zero = StepSize::Global(Constant::new(0.0).unwrap());
    named(
        ReplayQLearning::builder().step_size(zero).build(),
        "step_size",
    );
    named(
        ReplayQLearning::builder()
            .step_size(StepSize::<Constant>::VisitCount { exponent: 1.5 })
            .build(),
        "exponent",
    );
    let half = StepSize::Global(Constant::new(0.5).unwrap());
    named(DynaQ::builder(half.clone()).gamma(1.0).build(), "gamma");
    named(DynaQ::builder(half).max_steps(0).build(), "max_steps");
    named(DynaQ::builder(two).build(), "step_size");
    // The positional wrappers go through the same checks.
    let m = chain();
    named(
        value_iteration(&m, 1.0, 1e-9, 10, Unvisited::Ignore),
        "gamma",
    );
    named(
        prioritized_sweeping(&m, 0.9, 0.0, 10, Unvisited::Ignore),
        "theta",
    );
}

#[test]
fn input_values_that_are_not_finite_are_the_shared_non_finite_error() {
    let mut m = ExplicitModel::new(1, 1).unwrap();
    let o = Outcome::new(StateId::new(0), 1.0, f64::NAN, true);
    match m.set(StateId::new(0), ActionId::new(0), vec![o]) {
        Err(Error::NonFinite(e)) => {
            assert_eq!(e.what, "reward");
            assert_eq!(e.to_string(), "reward is NaN: expected a finite number");
        }
        other => panic!("{other:?}"),
    }
    let mut map = StateActionMap::new(1, 1).unwrap();
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        f64::INFINITY,
        StateId::new(0),
        true,
    );
    assert!(matches!(map.record(&t), Err(Error::NonFinite(e)) if e.what == "reward"));
    // `?` from the shared types into this crate's error.
    fn check(gamma: f64) -> Result<f64, Error> {
        Ok(somrl_traits::param::discount("gamma", gamma)?)
    }
    assert!(matches!(check(1.0), Err(Error::InvalidParameter(_))));
}

/// 0 -> 1 -> 2 (terminal, reward 1), one action.
fn chain() -> ExplicitModel {
    let mut m = ExplicitModel::new(3, 1).unwrap();
    for s in 0..3 {
        let o = Outcome::new(
            StateId::new((s + 1).min(2)),
            1.0,
            if s == 2 { 1.0 } else { 0.0 },
            s == 2,
        );
        m.set(StateId::new(s), ActionId::new(0), vec![o]).unwrap();
    }
    m
}

/// A 3-state, 4-action map where every recorded action of state 0 touches the wall (-1):
/// actions 0 and 1 were tried from state 0, 2 and 3 never; state 1's action 2 was tried
/// (-1, back to 0); state 2 was reached (from state 0) and never left.
fn walled() -> StateActionMap {
    let mut map = StateActionMap::new(3, 4).unwrap();
    let t =
        |s, a, r, n| Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(n), false);
    for tr in [
        t(0, 0, -1.0, 1),
        t(0, 1, -1.0, 2),
        t(0, 1, -1.0, 0),
        t(1, 2, -1.0, 0),
    ] {
        map.record(&tr).unwrap();
    }
    map
}

/// Whether greedy on the table picks a recorded action in every state that has one.
fn greedy_is_recorded(q: &QTable, map: &StateActionMap) -> bool {
    use vsam::TransitionModel;
    (0..3).map(StateId::new).all(|s| {
        let a = q.greedy(&s).unwrap();
        let any = (0..4).any(|a| map.is_known(s, ActionId::new(a)));
        !any || map.is_known(s, a)
    })
}

#[test]
fn after_planning_with_the_default_greedy_on_the_table_picks_a_recorded_action() {
    let map = walled();
    assert_eq!(Unvisited::default(), Unvisited::Pessimistic);
    let vi = ValueIteration::builder().build().unwrap();
    let ps = PrioritizedSweeping::builder().build().unwrap();
    let rq = ReplayQLearning::builder()
        .max_updates(20_000)
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    let tables = [
        vi.run(&map).unwrap().0,
        ps.run(&map).unwrap().0,
        rq.run(&map, &mut rng).unwrap().0,
        ReplayQLearning::builder()
            .reward(ReplayReward::NodeSlot)
            .max_updates(20_000)
            .build()
            .unwrap()
            .run(&map, &mut rng)
            .unwrap()
            .0,
    ];
    for q in &tables {
        assert!(greedy_is_recorded(q, &map), "{:?}", q.values());
        // r_min = -1, gamma 0.9: lb = -10, the unrecorded pairs are worth 2 lb - 1.
        let floor = 2.0 * (-1.0 / (1.0 - 0.9)) - 1.0;
        assert_eq!(q.get(StateId::new(0), ActionId::new(3)).unwrap(), floor);
    }
    // With Ignore, the untried actions' placeholder 0 beats the recorded -1s: the failure the
    // default avoids.
    let ignore = ValueIteration::builder()
        .unvisited(Unvisited::Ignore)
        .build()
        .unwrap();
    let q = ignore.run(&map).unwrap().0;
    assert!(!greedy_is_recorded(&q, &map));
    // The recorded values are Ignore's, bit for bit.
    use vsam::TransitionModel;
    for p in 0..12 {
        let (s, a) = (StateId::new(p / 4), ActionId::new(p % 4));
        if map.is_known(s, a) {
            assert_eq!(q.get(s, a).unwrap(), tables[0].get(s, a).unwrap());
        }
    }
}

#[test]
fn the_pessimistic_value_that_overflows_is_a_typed_error() {
    let mut m = ExplicitModel::new(1, 2).unwrap();
    let o = Outcome::new(StateId::new(0), 1.0, -f64::MAX / 2.0, true);
    m.set(StateId::new(0), ActionId::new(0), vec![o]).unwrap();
    let vi = ValueIteration::builder().build().unwrap();
    assert!(matches!(vi.run(&m), Err(Error::NonFinite(_))));
    // Ignore needs no such value.
    let q = value_iteration(&m, 0.9, 1e-9, 10, Unvisited::Ignore)
        .unwrap()
        .0;
    assert_eq!(q.values(), &[-f64::MAX / 2.0, 0.0]);
}

#[test]
fn builders_give_the_positional_forms_results_bit_for_bit() {
    let map = walled();
    let alpha = StepSize::visit_count(0.8).unwrap();
    for reward in [ReplayReward::Transition, ReplayReward::NodeSlot] {
        let (a, ra) = replay_q_learning_rewarded(
            &map,
            0.9,
            &alpha,
            5_000,
            0.0,
            Unvisited::Ignore,
            reward,
            &mut StdRng::seed_from_u64(7),
        )
        .unwrap();
        let (b, rb) = ReplayQLearning::builder()
            .gamma(0.9)
            .step_size(alpha.clone())
            .max_updates(5_000)
            .tolerance(0.0)
            .unvisited(Unvisited::Ignore)
            .reward(reward)
            .build()
            .unwrap()
            .run(&map, &mut StdRng::seed_from_u64(7))
            .unwrap();
        assert_eq!(a, b);
        assert_eq!(ra, rb);
    }
    let env = GridWorld::new(3, 3).unwrap().with_goal(2, 2, 1.0).unwrap();
    let policy = qlearn::EpsilonGreedy::new(Constant::new(0.2).unwrap()).unwrap();
    let step = StepSize::Global(Constant::new(0.5).unwrap());
    let a = dyna_q(
        &mut env.clone(),
        &Tabular::new(9),
        &policy,
        &step,
        0.9,
        5,
        4,
        100,
        &mut StdRng::seed_from_u64(2),
    )
    .unwrap();
    let b = DynaQ::builder(step)
        .gamma(0.9)
        .planning(5)
        .episodes(4)
        .max_steps(100)
        .build()
        .unwrap()
        .run(
            &mut env.clone(),
            &Tabular::new(9),
            &policy,
            &mut StdRng::seed_from_u64(2),
        )
        .unwrap();
    assert_eq!(a.table, b.table);
    assert_eq!(a.episode_lengths, b.episode_lengths);
}

#[test]
fn the_recorded_greedy_policy_checks_sizes_once_and_matches_the_function() {
    let map = walled();
    named(
        RecordedGreedy::new(&QTable::new(3, 5, 0.0).unwrap(), &map),
        "Q-table size",
    );
    let q = ValueIteration::builder()
        .unvisited(Unvisited::Ignore)
        .build()
        .unwrap()
        .run(&map)
        .unwrap()
        .0;
    let policy = RecordedGreedy::new(&q, &map).unwrap();
    let (mut r1, mut r2) = (StdRng::seed_from_u64(5), StdRng::seed_from_u64(5));
    for i in 0..300 {
        let s = StateId::new(i % 3);
        let a = policy.action(s, &mut r1).unwrap();
        assert_eq!(a, greedy_recorded(&q, &map, s, &mut r2).unwrap());
        if s.index() < 2 {
            use vsam::TransitionModel;
            assert!(map.is_known(s, a), "even on an Ignore table");
        }
    }
    assert!(matches!(
        policy.action(StateId::new(3), &mut r1),
        Err(Error::StateOutOfRange {
            state: 3,
            n_states: 3
        })
    ));
}

#[test]
fn a_quantizer_larger_than_the_map_is_refused_before_the_first_step() {
    let mut env = GridWorld::new(5, 5).unwrap();
    let mut map = StateActionMap::new(10, 4).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let e = record_random(&mut env, &Tabular::new(25), &mut map, 600, &mut rng);
    named(e, "n_states");
    // Before: the states below 10 were recorded until the robot reached one beyond.
    assert_eq!(map.n_records(), 0);
    // A quantizer with fewer states than the map is fine.
    let mut big = StateActionMap::new(30, 4).unwrap();
    assert!(record_random(&mut env, &Tabular::new(25), &mut big, 100, &mut rng).is_ok());
}

/// A decaying step size (the NXT study's 1/(1 + t/100), whose bounds reach down to the limit 0)
/// is a valid step size for the planners, as it is for qlearn's agent.
#[test]
fn a_decaying_step_size_is_accepted_by_the_planners() {
    let lr = somrl_traits::InverseTime::new(1.0, 100.0).unwrap();
    let replay = vsam::ReplayQLearning::builder()
        .step_size(StepSize::Global(lr))
        .build();
    assert!(replay.is_ok(), "{replay:?}");
}
