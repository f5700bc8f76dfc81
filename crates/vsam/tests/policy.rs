//! The greedy policy over recorded actions and the node-slot reward of the replay.

use qlearn::{QTable, StepSize};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use somrl_traits::{ActionId, Constant, StateId, Transition};
use vsam::{
    Error, ExplicitModel, Outcome, ReplayReward, StateActionMap, Unvisited, greedy_recorded,
    replay_q_learning, replay_q_learning_rewarded,
};

/// A map of 2 states x 6 actions where `recorded` actions of state 0 lead to state 1.
fn map_with(recorded: &[usize]) -> StateActionMap {
    let mut map = StateActionMap::new(2, 6).unwrap();
    for a in recorded {
        map.record(&Transition::new(
            StateId::new(0),
            ActionId::new(*a),
            0.0,
            StateId::new(1),
            false,
        ))
        .unwrap();
    }
    map
}

fn table(row0: [f64; 6]) -> QTable {
    let mut v = row0.to_vec();
    v.extend([0.0; 6]);
    QTable::from_values(6, 0.0, v).unwrap()
}

#[test]
fn ties_among_recorded_actions_are_broken_uniformly_not_by_the_lowest_index() {
    // a0, a3, a5 tie at 0 (recorded); a1 is lower; a2 is higher but never recorded.
    let map = map_with(&[0, 1, 3, 5]);
    let q = table([0.0, -1.0, 9.0, 0.0, -0.0, 0.0]);
    let mut rng = StdRng::seed_from_u64(7);
    let mut counts = [0usize; 6];
    for _ in 0..6_000 {
        counts[greedy_recorded(&q, &map, StateId::new(0), &mut rng)
            .unwrap()
            .index()] += 1;
    }
    assert_eq!(counts[1] + counts[2] + counts[4], 0, "{counts:?}");
    // Each tied action about 2,000 times (binomial sd ~ 37; 200 is more than 5 sd).
    for a in [0, 3, 5] {
        assert!((1_800..=2_200).contains(&counts[a]), "{counts:?}");
    }
}

#[test]
fn a_unique_best_action_is_chosen_without_drawing_a_random_number() {
    let map = map_with(&[0, 1, 2, 3, 4, 5]);
    let q = table([0.0, -1.0, 1e300, 0.0, f64::MAX, 0.0]);
    let mut rng = StdRng::seed_from_u64(3);
    let a = greedy_recorded(&q, &map, StateId::new(0), &mut rng).unwrap();
    assert_eq!(a.index(), 4);
    let mut fresh = StdRng::seed_from_u64(3);
    assert_eq!(rng.random::<u64>(), fresh.random::<u64>());
}

#[test]
fn a_state_with_no_recorded_action_gets_any_action_uniformly() {
    let map = map_with(&[]);
    let q = table([5.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let mut rng = StdRng::seed_from_u64(11);
    let mut counts = [0usize; 6];
    for _ in 0..6_000 {
        counts[greedy_recorded(&q, &map, StateId::new(0), &mut rng)
            .unwrap()
            .index()] += 1;
    }
    assert!(
        counts.iter().all(|c| (800..=1_200).contains(c)),
        "{counts:?}"
    );
}

#[test]
fn the_greedy_policy_rejects_mismatched_tables_and_states_out_of_range() {
    let map = map_with(&[0, 1]);
    let mut rng = StdRng::seed_from_u64(1);
    let small = QTable::new(2, 5, 0.0).unwrap();
    assert!(matches!(
        greedy_recorded(&small, &map, StateId::new(0), &mut rng),
        Err(Error::InvalidParameter(p)) if p.name == "Q-table size"
    ));
    let q = table([0.0; 6]);
    for s in [2, usize::MAX] {
        assert!(matches!(
            greedy_recorded(&q, &map, StateId::new(s), &mut rng),
            Err(Error::StateOutOfRange { state, n_states: 2 }) if state == s
        ));
    }
}

/// State 1 is reached from 0 while touching (-1) and from 2 without (0); 3 is reached only
/// without touching.
fn two_arrivals() -> StateActionMap {
    let mut map = StateActionMap::new(4, 2).unwrap();
    let t =
        |s, a, r, n| Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(n), true);
    map.record(&t(0, 0, -1.0, 1)).unwrap();
    map.record(&t(2, 0, 0.0, 1)).unwrap();
    map.record(&t(2, 1, 0.0, 3)).unwrap();
    map
}

#[test]
fn node_slot_rewards_take_the_next_nodes_slot_whatever_the_transition() {
    let map = two_arrivals();
    let alpha = StepSize::Global(Constant::new(1.0).unwrap());
    let run = |reward| {
        replay_q_learning_rewarded(
            &map,
            0.9,
            &alpha,
            10_000,
            0.0,
            Unvisited::Ignore,
            reward,
            &mut StdRng::seed_from_u64(5),
        )
        .unwrap()
        .0
    };
    let slot = run(ReplayReward::NodeSlot);
    let per_transition = run(ReplayReward::Transition);
    // Q(0, a0) and Q(2, a0) both lead to node 1 whose slot is -1/2.
    assert_eq!(slot.values()[0], -0.5);
    assert_eq!(slot.values()[4], -0.5);
    assert_eq!(slot.values()[5], 0.0);
    assert_eq!(per_transition.values()[0], -1.0);
    assert_eq!(per_transition.values()[4], 0.0);
}

#[test]
fn the_transition_reward_option_is_replay_q_learning_bit_for_bit() {
    let map = two_arrivals();
    let alpha = StepSize::visit_count(0.8).unwrap();
    let a = replay_q_learning(
        &map,
        0.9,
        &alpha,
        5_000,
        0.0,
        Unvisited::Fixed(-0.25),
        &mut StdRng::seed_from_u64(9),
    )
    .unwrap()
    .0;
    let b = replay_q_learning_rewarded(
        &map,
        0.9,
        &alpha,
        5_000,
        0.0,
        Unvisited::Fixed(-0.25),
        ReplayReward::Transition,
        &mut StdRng::seed_from_u64(9),
    )
    .unwrap()
    .0;
    let bits = |q: &QTable| q.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn node_slot_rewards_on_a_model_without_slots_are_an_error() {
    let mut m = ExplicitModel::new(2, 1).unwrap();
    m.set(
        StateId::new(0),
        ActionId::new(0),
        vec![Outcome::new(StateId::new(1), 1.0, -1.0, true)],
    )
    .unwrap();
    let e = replay_q_learning_rewarded(
        &m,
        0.5,
        &StepSize::Global(Constant::new(1.0).unwrap()),
        100,
        0.0,
        Unvisited::Ignore,
        ReplayReward::NodeSlot,
        &mut StdRng::seed_from_u64(0),
    )
    .unwrap_err();
    assert!(e.to_string().contains("reward slot"), "{e}");
}
