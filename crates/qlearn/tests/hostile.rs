//! Issue 15's reproducers for qlearn, as a hostile user would try them: each gave inf/NaN, a
//! wrong answer, a panic, an abort or a hang before its fix, and gives a typed error (or the
//! right answer) now.

use qlearn::{
    Agent, Bins, DoubleQLearning, Encoder, EpsilonProportional, ExpectedSarsa, Fixed, Greedy,
    GridWorld, QLearning, QLearningForm, QTable, Sarsa, StepSize, Tabular, UpdateRule,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, AnySchedule, Constant, Policy, StateId, Transition};

fn rng() -> StdRng {
    StdRng::seed_from_u64(0)
}

fn self_loop(reward: f64) -> Transition {
    Transition::new(
        StateId::new(0),
        ActionId::new(0),
        reward,
        StateId::new(0),
        false,
    )
}

fn is_overflow(e: &qlearn::Error) -> bool {
    matches!(e, qlearn::Error::Overflow { .. })
}

/// Applies `t` with alpha 1, gamma 1 until the rule refuses; every value stays finite and the
/// refusal leaves the table as it was.
fn overflow_is_refused<U: UpdateRule>(mut rule: U, t: &Transition) {
    let mut q = QTable::new(1, 2, 0.0).unwrap();
    let mut r = rng();
    let mut refused = false;
    for _ in 0..64 {
        let before = q.clone();
        match rule.update(&mut q, t, Some(ActionId::new(0)), 1.0, 1.0, 0, &mut r) {
            Ok(td) => assert!(td.is_finite()),
            Err(e) => {
                assert!(is_overflow(&e), "{e}");
                assert!(e.to_string().contains("unchanged"), "{e}");
                assert_eq!(q, before, "a refused update changed the table");
                refused = true;
            }
        }
        assert!(q.values().iter().all(|v| v.is_finite()), "{:?}", q.values());
    }
    assert!(refused, "reward f64::MAX with gamma 1 must overflow");
}

#[test]
fn every_rule_refuses_an_update_that_overflows_and_keeps_the_table() {
    let t = self_loop(f64::MAX);
    overflow_is_refused(QLearning::new(QLearningForm::Incremental), &t);
    overflow_is_refused(QLearning::new(QLearningForm::Convex), &t);
    overflow_is_refused(Sarsa, &t);
    overflow_is_refused(ExpectedSarsa::new(Constant::new(0.5).unwrap()).unwrap(), &t);
    let q = QTable::new(1, 2, 0.0).unwrap();
    overflow_is_refused(DoubleQLearning::for_table(&q), &t);
    overflow_is_refused(QLearning::default(), &self_loop(1e308));
}

#[test]
fn a_td_error_beyond_f64_is_refused() {
    // Q = -f64::MAX, target f64::MAX: the TD error is 2 f64::MAX.
    let mut q = QTable::new(1, 1, 0.0).unwrap();
    q.set(StateId::new(0), ActionId::new(0), -f64::MAX).unwrap();
    let before = q.clone();
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        f64::MAX,
        StateId::new(0),
        true,
    );
    let e = QLearning::default()
        .update(&mut q, &t, None, 0.5, 0.9, 0, &mut rng())
        .unwrap_err();
    assert!(e.to_string().contains("TD error"), "{e}");
    assert_eq!(q, before);
}

#[test]
fn expected_sarsa_takes_the_mean_of_values_whose_sum_overflows() {
    // Before the fix the mean of [MAX, MAX] was inf and the update stored inf.
    let mut q = QTable::new(2, 2, 0.0).unwrap();
    for a in 0..2 {
        q.set(StateId::new(1), ActionId::new(a), f64::MAX).unwrap();
    }
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        0.0,
        StateId::new(1),
        false,
    );
    ExpectedSarsa::new(Constant::new(1.0).unwrap())
        .unwrap()
        .update(&mut q, &t, None, 1.0, 0.5, 0, &mut rng())
        .unwrap();
    assert_eq!(
        q.get(StateId::new(0), ActionId::new(0)).unwrap(),
        0.5 * f64::MAX
    );
}

#[test]
fn an_agent_fed_huge_rewards_errs_and_keeps_its_table_and_counts() {
    let mut agent = Agent::new(
        Fixed(Tabular::new(1)),
        Greedy,
        QLearning::default(),
        StepSize::<AnySchedule>::visit_count(1.0).unwrap(),
        1.0,
        QTable::new(1, 1, 0.0).unwrap(),
    )
    .unwrap();
    let mut r = rng();
    let s = StateId::new(0);
    agent.start(&s, &mut r).unwrap();
    agent.step(f64::MAX, &s, false, false, &mut r).unwrap();
    let (table, visits) = (
        agent.table().clone(),
        agent.visits(s, ActionId::new(0)).unwrap(),
    );
    let e = agent.step(f64::MAX, &s, false, false, &mut r).unwrap_err();
    assert!(is_overflow(&e), "{e}");
    assert_eq!(agent.table(), &table);
    assert_eq!(agent.visits(s, ActionId::new(0)).unwrap(), visits);
    assert_eq!(agent.steps(), 1);
    // The agent is still where it was and learns from an ordinary reward.
    agent.step(-f64::MAX, &s, false, false, &mut r).unwrap();
    assert!(agent.table().values().iter().all(|v| v.is_finite()));
}

#[test]
fn double_q_learning_acts_on_tables_whose_sum_overflows() {
    // A + B was inf, and every policy refused the row ("action value is inf").
    let mut a = QTable::new(1, 3, 0.0).unwrap();
    a.set(StateId::new(0), ActionId::new(1), f64::MAX).unwrap();
    let mut rule = DoubleQLearning::for_table(&a);
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(1),
        f64::MAX,
        StateId::new(0),
        true,
    );
    let mut r = rng();
    // Terminal updates toward f64::MAX until B holds it too (the coin picks the table).
    while rule
        .second()
        .get(StateId::new(0), ActionId::new(1))
        .unwrap()
        < f64::MAX
    {
        rule.update(&mut a, &t, None, 1.0, 0.9, 0, &mut r).unwrap();
    }
    let mut scratch = vec![0.0; 3];
    let values = rule.action_values(&a, 0, &mut scratch).to_vec();
    assert_eq!(values, vec![0.0, f64::MAX, 0.0]);
    assert_eq!(Greedy.choose(&values, 0, &mut r).unwrap(), ActionId::new(1));
}

#[test]
fn softmax_weighs_values_whose_difference_overflows() {
    // [MAX, -MAX] at tau = MAX: p(1) = exp(-2) / (1 + exp(-2)) = 0.119; the difference
    // -MAX - MAX overflowed to -inf and action 1 was never chosen.
    let p = qlearn::Softmax::new(Constant::new(f64::MAX).unwrap()).unwrap();
    let mut r = rng();
    let ones = (0..10_000)
        .filter(|_| p.choose(&[f64::MAX, -f64::MAX], 0, &mut r).unwrap().index() == 1)
        .count();
    assert!((1000..1400).contains(&ones), "{ones}");
}

#[test]
fn epsilon_proportional_keeps_its_proportions_when_the_sum_overflows() {
    // Before the fix the sum was inf and the last action came up every time.
    let p = EpsilonProportional::new(Constant::new(1.0).unwrap()).unwrap();
    let mut r = rng();
    let values = [f64::MAX, f64::MAX, 0.0, f64::MAX / 2.0];
    let mut counts = [0usize; 4];
    for _ in 0..5000 {
        counts[p.choose(&values, 0, &mut r).unwrap().index()] += 1;
    }
    // Expected 2000, 2000, 0, 1000.
    assert!((1800..2200).contains(&counts[0]), "{counts:?}");
    assert!((1800..2200).contains(&counts[1]), "{counts:?}");
    assert_eq!(counts[2], 0, "{counts:?}");
    assert!((850..1150).contains(&counts[3]), "{counts:?}");
}

fn counting_agent(n_states: usize, n_actions: usize) -> Agent<Fixed<Tabular>, Greedy> {
    Agent::new(
        Fixed(Tabular::new(n_states)),
        Greedy,
        QLearning::default(),
        StepSize::visit_count(1.0).unwrap(),
        0.9,
        QTable::new(n_states, n_actions, 0.0).unwrap(),
    )
    .unwrap()
}

#[test]
fn visits_out_of_range_are_errors_not_another_pairs_count() {
    let mut agent = counting_agent(2, 2);
    let mut r = rng();
    // Visit (1, 0) three times: state 1, action 0 (Greedy on a flat row).
    let s1 = StateId::new(1);
    agent.start(&s1, &mut r).unwrap();
    for _ in 0..3 {
        agent.step(0.0, &s1, false, false, &mut r).unwrap();
    }
    assert_eq!(agent.visits(s1, ActionId::new(0)).unwrap(), 3);
    // (0, 2) used to read index 0 * 2 + 2, the count of (1, 0).
    assert!(matches!(
        agent.visits(StateId::new(0), ActionId::new(2)),
        Err(qlearn::Error::ActionOutOfRange {
            action: 2,
            n_actions: 2
        })
    ));
    // usize::MAX * n_actions overflowed (a panic with overflow checks).
    assert!(matches!(
        agent.visits(StateId::new(usize::MAX), ActionId::new(0)),
        Err(qlearn::Error::StateOutOfRange { .. })
    ));
    assert!(
        agent
            .visits(StateId::new(0), ActionId::new(usize::MAX))
            .is_err()
    );
}

#[test]
fn an_encoder_with_more_states_than_a_table_can_hold_is_an_error() {
    // The table could not grow to usize::MAX states; `choose` then indexed past it (a panic).
    let mut agent = Agent::new(
        Fixed(Tabular::new(usize::MAX)),
        Greedy,
        QLearning::default(),
        StepSize::Global(Constant::new(0.5).unwrap()),
        0.9,
        QTable::new(0, 2, 0.0).unwrap(),
    )
    .unwrap();
    let e = agent.start(&StateId::new(3), &mut rng()).unwrap_err();
    assert!(matches!(e, qlearn::Error::TooManyStates), "{e}");
    assert_eq!(agent.table().n_states(), 0);

    // An encoder of the user's own that answers usize::MAX (its index + 1 overflowed).
    struct Last;
    impl Encoder<()> for Last {
        fn n_states(&self) -> usize {
            1
        }
        fn encode(&mut self, _: &(), _: u64) -> qlearn::Result<StateId> {
            Ok(StateId::new(usize::MAX))
        }
        fn quantize(&self, _: &()) -> qlearn::Result<StateId> {
            Ok(StateId::new(usize::MAX))
        }
    }
    let mut agent = Agent::new(
        Last,
        Greedy,
        DoubleQLearning::for_table(&QTable::new(1, 2, 0.0).unwrap()),
        StepSize::visit_count(1.0).unwrap(),
        0.9,
        QTable::new(1, 2, 0.0).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        agent.start(&(), &mut rng()),
        Err(qlearn::Error::TooManyStates)
    ));
    assert_eq!(agent.table().n_states(), 1);
    assert_eq!(agent.rule().second().n_states(), 1);
}

#[test]
fn tables_refuse_more_actions_than_their_maximum() {
    for n in [QTable::MAX_ACTIONS + 1, 1 << 40, usize::MAX] {
        let e = QTable::new(0, n, 0.0).unwrap_err();
        assert!(e.to_string().contains("MAX_ACTIONS = 1048576"), "{e}");
        assert!(QTable::from_values(n, 0.0, Vec::new()).is_err());
    }
    assert!(QTable::new(1, QTable::MAX_ACTIONS, 0.0).is_ok());
}

#[test]
fn bins_refuse_counts_above_their_maximum_before_allocating() {
    // Both aborted the process (capacity overflow, then out of memory).
    for count in [usize::MAX, 1 << 40, Bins::MAX_EDGES + 1] {
        let e = Bins::uniform(0.0, 1.0, count).unwrap_err();
        assert!(e.to_string().contains("MAX_EDGES = 16777216"), "{e}");
    }
    // Edges that collapse in rounding (width below the spacing of f64 at 1e16) are refused.
    assert!(matches!(
        Bins::uniform(1e16, 1.0, 4),
        Err(qlearn::Error::BadEdges { index: 1, .. })
    ));
    // Edges that overflow are refused.
    assert!(Bins::uniform(f64::MAX, f64::MAX, 2).is_err());
}

#[test]
fn a_greedy_path_that_cycles_stops_after_n_states_plus_one() {
    // All-zero Q: the greedy action is "up", off a 3 x 1 grid: the agent never moves. With
    // max_len usize::MAX this looped until memory ran out.
    let g = GridWorld::new(3, 1).unwrap().with_goal(2, 0, 1.0).unwrap();
    let q = QTable::new(3, 4, 0.0).unwrap();
    let path = g.greedy_path(&q, usize::MAX).unwrap();
    assert_eq!(path, vec![StateId::new(0); 4]);
    assert_eq!(g.greedy_path(&q, 2).unwrap().len(), 2);
}

#[cfg(feature = "serde")]
mod loaders {
    use super::*;

    #[test]
    fn a_loaded_double_q_rule_of_another_shape_is_refused_by_the_agent() {
        // Accepted before: the agent acted on A + B summed over mismatched rows (3 actions of B
        // against 2 of A), then every update failed.
        let b = QTable::new(4, 3, 0.0).unwrap();
        let json = serde_json::to_string(&DoubleQLearning::for_table(&b)).unwrap();
        let rule: DoubleQLearning = serde_json::from_str(&json).unwrap();
        let agent = Agent::new(
            Fixed(Tabular::new(4)),
            Greedy,
            rule.clone(),
            StepSize::Global(Constant::new(0.5).unwrap()),
            0.9,
            QTable::new(4, 2, 0.0).unwrap(),
        );
        assert!(matches!(agent, Err(qlearn::Error::ShapeMismatch(_))));
        // More states than the agent's table: refused as well (updates need equal shapes).
        let agent = Agent::new(
            Fixed(Tabular::new(2)),
            Greedy,
            DoubleQLearning::for_table(&QTable::new(4, 2, 0.0).unwrap()),
            StepSize::Global(Constant::new(0.5).unwrap()),
            0.9,
            QTable::new(2, 2, 0.0).unwrap(),
        );
        assert!(matches!(agent, Err(qlearn::Error::ShapeMismatch(_))));
    }

    #[test]
    fn a_table_with_huge_n_actions_and_no_values_is_refused() {
        // Accepted before; `Agent::new` then aborted on a capacity overflow.
        for n in ["1152921504606846976", "18446744073709551615", "1048577"] {
            let json = format!(r#"{{"n_actions":{n},"initial":0.0,"values":[]}}"#);
            let e = serde_json::from_str::<QTable>(&json).unwrap_err();
            assert!(e.to_string().contains("MAX_ACTIONS"), "{e}");
        }
        for bad in [
            r#"{"n_actions":0,"initial":0.0,"values":[]}"#,
            r#"{"n_actions":2,"initial":0.0,"values":[1.0]}"#,
            r#"{"n_actions":1,"initial":0.0,"values":[null]}"#,
            r#"{"n_actions":1,"initial":1e999,"values":[]}"#,
        ] {
            assert!(serde_json::from_str::<QTable>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_table_refused_an_overflowing_update_still_saves_and_loads() {
        // Before: the saved table held `null` and could not be loaded.
        let mut q = QTable::new(1, 1, 0.0).unwrap();
        let t = self_loop(f64::MAX);
        let mut r = rng();
        let refused: Vec<bool> = (0..3)
            .map(|_| {
                QLearning::default()
                    .update(&mut q, &t, None, 1.0, 1.0, 0, &mut r)
                    .is_err()
            })
            .collect();
        // The first reaches f64::MAX; the next two would pass it and are refused.
        assert_eq!(refused, [false, true, true]);
        assert_eq!(q.values(), &[f64::MAX]);
        let json = serde_json::to_string(&q).unwrap();
        let back: QTable = serde_json::from_str(&json).unwrap();
        assert_eq!(back, q);
    }

    #[test]
    fn step_sizes_and_products_are_checked_on_load() {
        for w in ["0.0", "-1.0", "2.0", "1e300", "-0.0"] {
            let json = format!(r#"{{"visit_count":{{"exponent":{w}}}}}"#);
            let e = serde_json::from_str::<StepSize>(&json).unwrap_err();
            assert!(e.to_string().contains("`exponent`"), "{e}");
        }
        let ok: StepSize = serde_json::from_str(r#"{"visit_count":{"exponent":0.75}}"#).unwrap();
        assert_eq!(ok, StepSize::visit_count(0.75).unwrap());
        let p = qlearn::Product::new(vec![Bins::binary(0.5).unwrap(); 2]).unwrap();
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<qlearn::Product>(&json).unwrap(), p);
        let lie = json.replace(r#""n_states":4"#, r#""n_states":5"#);
        assert_ne!(lie, json);
        assert!(serde_json::from_str::<qlearn::Product>(&lie).is_err());
    }
}
