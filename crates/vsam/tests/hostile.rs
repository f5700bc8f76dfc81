//! Issue 15's reproducers: reward sums near `f64::MAX`, actions beyond the model, crafted
//! counts. Each failed (or returned wrong data) before the fix.

use somrl_traits::{ActionId, StateId, Transition};
use vsam::{
    Error, ExplicitModel, Outcome, StateActionMap, TransitionModel, Unvisited, value_iteration,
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

fn all_finite(map: &StateActionMap) -> bool {
    (0..map.n_states()).all(|s| {
        (0..map.n_actions()).all(|a| {
            let (s, a) = (StateId::new(s), ActionId::new(a));
            map.outcomes(s, a)
                .iter()
                .all(|o| o.reward.is_finite() && o.probability.is_finite())
                && map.mean_reward(s, a).is_none_or(f64::is_finite)
                && map.reward_slot(s).is_none_or(f64::is_finite)
        })
    })
}

#[test]
fn a_reward_sum_that_would_overflow_is_refused_and_the_map_is_unchanged() {
    // Before: reward_sum became inf and the outcome's mean reward inf (then NaN in planning).
    let mut map = StateActionMap::new(3, 1).unwrap();
    map.record(&t(0, 0, f64::MAX, 1)).unwrap();
    let before = map.clone();
    let e = map.record(&t(0, 0, f64::MAX, 1)).unwrap_err();
    assert!(
        matches!(
            e,
            Error::RewardSumOverflow {
                state: 0,
                action: 0,
                next: 1,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("overflow"), "{e}");
    assert_eq!(map, before);
    // The arrival slot of state 1 overflows through another pair: refused as well.
    let e = map.record(&t(2, 0, f64::MAX, 1)).unwrap_err();
    assert!(
        matches!(e, Error::RewardSumOverflow { state: 2, .. }),
        "{e}"
    );
    assert_eq!(map, before);
    // Opposite signs still fit.
    map.record(&t(0, 0, -f64::MAX, 1)).unwrap();
    assert_eq!(map.reward_slot(StateId::new(1)), Some(0.0));
    assert!(all_finite(&map));
}

#[test]
fn the_mean_reward_of_successors_with_huge_sums_stays_finite() {
    // Two successors of one pair, each with a finite sum of f64::MAX: their total overflows.
    let mut map = StateActionMap::new(3, 1).unwrap();
    map.record(&t(0, 0, f64::MAX, 1)).unwrap();
    map.record(&t(0, 0, f64::MAX, 2)).unwrap();
    assert_eq!(
        map.mean_reward(StateId::new(0), ActionId::new(0)),
        Some(f64::MAX)
    );
    assert!(all_finite(&map));
    // Three of them: MAX / 3 summed three times rounds past f64::MAX (found by the round-trip
    // property below); the mean lies within the successors' means and is kept there.
    let mut three = StateActionMap::new(4, 1).unwrap();
    for next in 1..4 {
        three.record(&t(0, 0, f64::MAX, next)).unwrap();
    }
    assert_eq!(
        three.mean_reward(StateId::new(0), ActionId::new(0)),
        Some(f64::MAX)
    );
    // Planning on such rewards cannot stay finite with gamma 0.9: a typed error, no NaN table.
    map.record(&t(1, 0, f64::MAX / 2.0, 0)).unwrap();
    let e = value_iteration(&map, 0.9, 1e-9, 1000, Unvisited::Ignore).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
}

#[test]
fn an_action_beyond_the_model_is_unknown_never_the_next_states_row() {
    // Before: outcomes(0, action 2) of a 2-action model read pair 2 = (state 1, action 0).
    let mut map = StateActionMap::new(2, 2).unwrap();
    map.record(&t(1, 0, -1.0, 0)).unwrap();
    let mut explicit = ExplicitModel::new(2, 2).unwrap();
    let o = Outcome::new(StateId::new(0), 1.0, -1.0, false);
    explicit
        .set(StateId::new(1), ActionId::new(0), vec![o])
        .unwrap();
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(0);
    fn check<M: TransitionModel>(m: &M, rng: &mut rand::rngs::StdRng) {
        assert!(m.is_known(StateId::new(1), ActionId::new(0)));
        for (s, a) in [
            (0, 2),
            (0, 3),
            (1, 2),
            (2, 0),
            (usize::MAX, 0),
            (0, usize::MAX),
        ] {
            let (s, a) = (StateId::new(s), ActionId::new(a));
            assert!(m.outcomes(s, a).is_empty(), "{s:?} {a:?}");
            assert!(!m.is_known(s, a));
            assert!(m.sample(s, a, rng).is_none());
        }
    }
    check(&map, &mut rng);
    check(&explicit, &mut rng);
    assert!(map.successors(StateId::new(0), ActionId::new(2)).is_empty());
    assert_eq!(map.count(StateId::new(0), ActionId::new(2)), 0);
    assert_eq!(map.mean_reward(StateId::new(0), ActionId::new(2)), None);
    assert_eq!(
        map.most_frequent_next(StateId::new(0), ActionId::new(2)),
        None
    );
    assert_eq!(map.reward_slot(StateId::new(2)), None);
    assert!(!map.is_mapped(StateId::new(usize::MAX)));
}

/// A user's model that breaks the trait's contract: a next state beyond the model.
struct Lying;
static LIE: [Outcome; 1] = [Outcome::new(StateId::new(7), 1.0, 0.0, false)];
impl TransitionModel for Lying {
    fn n_states(&self) -> usize {
        2
    }
    fn n_actions(&self) -> usize {
        1
    }
    fn outcomes(&self, _: StateId, _: ActionId) -> &[Outcome] {
        &LIE
    }
}

/// A user's model claiming sizes whose product overflows.
struct Huge;
impl TransitionModel for Huge {
    fn n_states(&self) -> usize {
        usize::MAX
    }
    fn n_actions(&self) -> usize {
        2
    }
    fn outcomes(&self, _: StateId, _: ActionId) -> &[Outcome] {
        &[]
    }
}

#[test]
fn planners_refuse_a_model_that_breaks_the_contract() {
    // Before: value iteration and prioritized sweeping indexed past the values (a panic), and
    // sizes whose product overflows panicked (debug) or wrapped (release).
    use qlearn::StepSize;
    use somrl_traits::Constant;
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(0);
    let step = StepSize::Global(Constant::new(0.5).unwrap());
    let vi = value_iteration(&Lying, 0.5, 1e-9, 10, Unvisited::Ignore).unwrap_err();
    assert!(
        matches!(
            vi,
            Error::StateOutOfRange {
                state: 7,
                n_states: 2
            }
        ),
        "{vi}"
    );
    let ps = vsam::prioritized_sweeping(&Lying, 0.5, 1e-9, 10, Unvisited::Ignore).unwrap_err();
    assert!(
        matches!(ps, Error::StateOutOfRange { state: 7, .. }),
        "{ps}"
    );
    let rq = vsam::replay_q_learning(&Lying, 0.5, &step, 10, 0.0, Unvisited::Ignore, &mut rng)
        .unwrap_err();
    assert!(
        matches!(rq, Error::StateOutOfRange { state: 7, .. }),
        "{rq}"
    );
    for e in [
        value_iteration(&Huge, 0.5, 1e-9, 10, Unvisited::Ignore).unwrap_err(),
        vsam::prioritized_sweeping(&Huge, 0.5, 1e-9, 10, Unvisited::Ignore).unwrap_err(),
        vsam::replay_q_learning(&Huge, 0.5, &step, 10, 0.0, Unvisited::Ignore, &mut rng)
            .unwrap_err(),
    ] {
        assert!(matches!(e, Error::EmptyModel { .. }), "{e}");
    }
}

#[cfg(feature = "serde")]
mod files {
    use super::*;

    fn one_pair_map() -> String {
        let mut map = StateActionMap::new(3, 1).unwrap();
        map.record(&t(0, 0, 0.5, 1)).unwrap();
        map.record(&t(0, 0, 0.5, 1)).unwrap();
        map.record(&t(0, 0, 0.5, 2)).unwrap();
        serde_json::to_string(&map).unwrap()
    }

    #[test]
    fn successor_counts_that_overflow_their_total_are_refused() {
        // Before: a panic in debug builds, probabilities of 1.8e19 in release.
        let json = one_pair_map();
        assert!(
            json.contains("\"count\":2,") && json.contains("\"count\":1,"),
            "{json}"
        );
        let crafted = json
            .replacen("\"count\":2,", &format!("\"count\":{},", u64::MAX), 1)
            .replacen("\"count\":1,", "\"count\":2,", 1);
        let e = serde_json::from_str::<StateActionMap>(&crafted)
            .unwrap_err()
            .to_string();
        assert!(e.contains("u64::MAX"), "{e}");
    }

    #[test]
    fn recording_after_a_loaded_count_of_u64_max_is_refused() {
        // Before: the count wrapped to 0 in release, giving NaN probabilities.
        let json = one_pair_map();
        let crafted = json
            .replacen("\"count\":2,", &format!("\"count\":{},", u64::MAX - 1), 1)
            .replacen("\"records\":3", &format!("\"records\":{}", u64::MAX), 1)
            .replacen(r#"[2,"1"]"#, &format!(r#"[{},"1"]"#, u64::MAX - 1), 1);
        let mut map: StateActionMap =
            serde_json::from_str(&crafted).unwrap_or_else(|e| panic!("{e}: {crafted}"));
        assert_eq!(map.n_records(), u64::MAX);
        let before = map.clone();
        let e = map.record(&t(0, 0, 0.0, 1)).unwrap_err();
        assert!(matches!(e, Error::CountOverflow { .. }), "{e}");
        assert!(e.to_string().contains("u64::MAX"), "{e}");
        assert_eq!(map, before);
        let p: f64 = map
            .outcomes(StateId::new(0), ActionId::new(0))
            .iter()
            .map(|o| o.probability)
            .sum();
        assert!((p - 1.0).abs() < 1e-12, "{p}");
    }

    #[test]
    fn parts_that_disagree_are_refused() {
        let json = one_pair_map();
        for (from, to, says) in [
            ("\"records\":3", "\"records\":4", "`records`"),
            ("\"next\":2", "\"next\":1", "listed twice"),
            (r#"[2,"1"]"#, r#"[3,"1"]"#, "arrival slot"),
            (r#"[0,"0"]"#, r#"[0,"5"]"#, "arrival slot"),
            (
                "\"visited\":[true,true,true]",
                "\"visited\":[true,false,true]",
                "`visited`",
            ),
            ("\"count\":1,", "\"count\":0,", "at least once"),
            ("\"n_states\":3", "\"n_states\":4", "`successors`"),
            (
                "\"declared\":[false,false,false]",
                "\"declared\":[false]",
                "`declared`",
            ),
        ] {
            assert!(json.contains(from), "{from} not in {json}");
            let bad = json.replacen(from, to, 1);
            let e = serde_json::from_str::<StateActionMap>(&bad)
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{from} -> {to}: {e}");
        }
        let back: StateActionMap = serde_json::from_str(&json).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), json);
    }
}

#[cfg(feature = "serde")]
mod round_trips {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        /// Every map built by `record` passes the loader's consistency checks and loads equal,
        /// rewards of any size included (the records that would overflow are refused).
        #[test]
        fn recorded_maps_load_equal(
            declared in prop::collection::vec(0usize..9, 0..4),
            records in prop::collection::vec(
                (0usize..9, 0usize..3, prop_oneof![-2.0f64..2.0, Just(f64::MAX), Just(-f64::MAX)],
                 0usize..9, any::<bool>()), 0..60)) {
            let mut map = StateActionMap::new(9, 3).unwrap();
            map.declare_mapped(&declared.iter().map(|s| StateId::new(*s)).collect::<Vec<_>>()).unwrap();
            for (s, a, r, s2, end) in records {
                let tr = Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(s2), end);
                let before = map.clone();
                if map.record(&tr).is_err() {
                    prop_assert_eq!(&map, &before);
                }
            }
            prop_assert!(all_finite(&map));
            let json = serde_json::to_string(&map).unwrap();
            let back: StateActionMap = serde_json::from_str(&json).map_err(|e| TestCaseError::fail(format!("{e}: {json}")))?;
            prop_assert_eq!(back, map);
        }
    }
}
