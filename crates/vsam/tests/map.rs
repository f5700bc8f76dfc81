//! The state-action map: coverage, the Table 1 export, bad input, serde.

use proptest::prelude::*;
use somrl_traits::{ActionId, StateId, Transition};
use vsam::{
    Error, ExplicitModel, Outcome, StateActionMap, Table1, TransitionModel, value_iteration,
};

fn t(s: usize, a: usize, r: f64, s2: usize) -> Transition {
    Transition::new(
        StateId::new(s),
        ActionId::new(a),
        r,
        StateId::new(s2),
        false,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Coverage never decreases and never exceeds the possible pairs.
    #[test]
    fn coverage_is_monotone_and_bounded(
        declared in prop::collection::vec(0usize..12, 0..12),
        records in prop::collection::vec((0usize..12, 0usize..6, -1.0f64..1.0, 0usize..12), 1..200)) {
        let mut map = StateActionMap::new(12, 6).unwrap();
        map.declare_mapped(&declared.iter().map(|s| StateId::new(*s)).collect::<Vec<_>>()).unwrap();
        let mut last_seen = 0;
        for (s, a, r, s2) in records {
            map.record(&t(s, a, r, s2)).unwrap();
            let seen = map.pairs_seen();
            prop_assert!(seen >= last_seen);
            prop_assert!(seen <= map.pairs_possible());
            prop_assert!(map.coverage() <= 1.0);
            last_seen = seen;
            // p_ij(a) of every recorded pair sums to one.
            let sum: f64 = map.outcomes(StateId::new(s), ActionId::new(a)).iter().map(|o| o.probability).sum();
            prop_assert!((sum - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn table_1_of_a_hand_built_map() {
    // Labels as the paper writes SOM units: "row,column" on a 10 x 10 map.
    let label = |s: StateId| format!("{},{}", s.index() / 10, s.index() % 10);
    let mut map = StateActionMap::new(100, 6).unwrap();
    let u = |r: usize, c: usize| r * 10 + c;
    // State (1,9): a1 -> (3,3) twice and (1,7) once; a4 -> (3,3); a5 never.
    map.record(&t(u(1, 9), 0, 0.0, u(3, 3))).unwrap();
    map.record(&t(u(1, 9), 0, 0.0, u(3, 3))).unwrap();
    map.record(&t(u(1, 9), 0, 0.0, u(1, 7))).unwrap();
    map.record(&t(u(1, 9), 3, 0.0, u(3, 3))).unwrap();
    // State (6,9) is where the wall is touched: arriving there gives -1.
    map.record(&t(u(3, 3), 1, -1.0, u(6, 9))).unwrap();
    let rows = [StateId::new(u(1, 9)), StateId::new(u(6, 9))];
    let table = Table1::from_map(&map, &rows, label);
    assert_eq!(
        table.to_markdown(),
        "| | a1 | a2 | a3 | a4 | a5 | a6 | reward |\n|---|---|---|---|---|---|---|---|\n\
         | 1,9 | 3,3 | | | 3,3 | | | |\n| 6,9 | | | | | | | -1 |\n"
    );
    assert_eq!(
        table.to_csv(),
        "state,a1,a2,a3,a4,a5,a6,reward\n\"1,9\",\"3,3\",,,\"3,3\",,,\n\"6,9\",,,,,,,-1\n"
    );
    assert_eq!(
        map.most_frequent_next(StateId::new(u(1, 9)), ActionId::new(0)),
        Some(StateId::new(u(3, 3)))
    );
    assert_eq!(map.count(StateId::new(u(1, 9)), ActionId::new(0)), 3);
    assert_eq!(
        map.mean_reward(StateId::new(u(3, 3)), ActionId::new(1)),
        Some(-1.0)
    );
}

#[test]
fn bad_transitions_models_and_discounts_are_errors() {
    let mut map = StateActionMap::new(3, 2).unwrap();
    assert!(matches!(
        map.record(&t(3, 0, 0.0, 0)),
        Err(Error::StateOutOfRange { state: 3, .. })
    ));
    assert!(matches!(
        map.record(&t(0, 2, 0.0, 0)),
        Err(Error::ActionOutOfRange { action: 2, .. })
    ));
    assert!(map.record(&t(0, 0, 0.0, 5)).is_err());
    let e = map.record(&t(0, 0, f64::NAN, 1)).unwrap_err();
    assert!(e.to_string().contains("reward is NaN"), "{e}");
    assert_eq!(map.n_records(), 0, "nothing was recorded");
    assert!(StateActionMap::new(0, 3).is_err());
    assert!(map.declare_mapped(&[StateId::new(7)]).is_err());
    let mut m = ExplicitModel::new(2, 1).unwrap();
    let o = |p: f64| Outcome::new(StateId::new(1), p, 0.0, false);
    let e = m
        .set(StateId::new(0), ActionId::new(0), vec![o(0.6), o(0.6)])
        .unwrap_err();
    assert!(e.to_string().contains("sum to 1.2"), "{e}");
    assert!(
        m.set(StateId::new(0), ActionId::new(0), vec![o(-0.5), o(1.5)])
            .is_err()
    );
    m.set(StateId::new(0), ActionId::new(0), vec![o(1.0)])
        .unwrap();
    for gamma in [1.0, -0.1, f64::NAN] {
        let e = value_iteration(&m, gamma, 1e-9, 10, vsam::Unvisited::Ignore).unwrap_err();
        assert!(e.to_string().contains("`gamma`"), "{e}");
    }
    assert!(value_iteration(&m, 0.9, 0.0, 10, vsam::Unvisited::Ignore).is_err());
    assert!(matches!(
        value_iteration(
            &ExplicitModel::new(2, 2).unwrap(),
            0.9,
            1e-9,
            10,
            vsam::Unvisited::Ignore
        ),
        Err(Error::NothingToLearn(_))
    ));
}

#[cfg(feature = "serde")]
#[test]
fn maps_round_trip_and_corrupted_ones_are_refused() {
    let mut map = StateActionMap::new(4, 2).unwrap();
    map.record(&t(0, 1, -1.0, 2)).unwrap();
    map.record(&t(0, 1, 0.5, 3)).unwrap();
    map.declare_mapped(&[StateId::new(1)]).unwrap();
    let json = serde_json::to_string(&map).unwrap();
    let back: StateActionMap = serde_json::from_str(&json).unwrap();
    assert_eq!(back, map);
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
    let bad = json.replacen("\"records\":2", "\"records\":5", 1);
    assert!(serde_json::from_str::<StateActionMap>(&bad).is_err());
    let bad = json.replacen("\"next\":3", "\"next\":30", 1);
    assert!(serde_json::from_str::<StateActionMap>(&bad).is_err());
}

#[test]
fn sampling_follows_the_estimated_probabilities() {
    use rand::SeedableRng;
    let mut map = StateActionMap::new(3, 1).unwrap();
    for (n, times) in [(0usize, 1), (1, 2), (2, 5)] {
        for _ in 0..times {
            map.record(&t(0, 0, n as f64, n)).unwrap();
        }
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(8);
    let mut counts = [0u32; 3];
    for _ in 0..80_000 {
        let o = map
            .sample(StateId::new(0), ActionId::new(0), &mut rng)
            .unwrap();
        counts[o.next.index()] += 1;
        assert_eq!(o.reward, o.next.index() as f64);
    }
    for (c, p) in counts.iter().zip([1.0 / 8.0, 2.0 / 8.0, 5.0 / 8.0]) {
        assert!((*c as f64 / 80_000.0 - p).abs() < 0.01, "{counts:?}");
    }
    assert!(
        map.sample(StateId::new(1), ActionId::new(0), &mut rng)
            .is_none()
    );
}

#[test]
fn mapped_states_are_the_visited_ones_plus_the_declared_ones() {
    let mut map = StateActionMap::new(10, 6).unwrap();
    map.record(&t(2, 0, 0.0, 5)).unwrap();
    assert_eq!(map.mapped_states(), vec![StateId::new(2), StateId::new(5)]);
    assert_eq!((map.pairs_seen(), map.pairs_possible()), (1, 12));
    map.declare_mapped(&[StateId::new(7), StateId::new(2)])
        .unwrap();
    assert_eq!(map.pairs_possible(), 18);
    assert!((map.coverage() - 1.0 / 18.0).abs() < 1e-15);
    assert!(!map.is_mapped(StateId::new(0)));
    assert_eq!(map.reward_slot(StateId::new(2)), None, "never arrived at");
}

#[cfg(feature = "serde")]
#[test]
fn explicit_models_round_trip_and_are_validated_on_load() {
    let mut m = ExplicitModel::new(2, 1).unwrap();
    m.set(
        StateId::new(0),
        ActionId::new(0),
        vec![Outcome::new(StateId::new(1), 1.0, 2.0, true)],
    )
    .unwrap();
    let json = serde_json::to_string(&m).unwrap();
    let back: ExplicitModel = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
    // Floats are saved as exact decimal strings (somrl_traits::serde_float).
    let bad = json.replace(r#""probability":"1""#, r#""probability":0.5"#);
    assert_ne!(bad, json, "{json}");
    let e = serde_json::from_str::<ExplicitModel>(&bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("sum to 0.5"), "{e}");
}
