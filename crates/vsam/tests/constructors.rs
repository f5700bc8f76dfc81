//! Every public constructor and planner with arbitrary parameters: `Ok` or a typed `Err` naming
//! the problem, never a panic.

use proptest::prelude::*;
use somrl_traits::{ActionId, StateId};
use vsam::{
    ExplicitModel, Outcome, StateActionMap, Unvisited, prioritized_sweeping, value_iteration,
};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-0.5),
        Just(0.0),
        Just(1.0),
        Just(2.0),
        -10.0f64..10.0
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn models_and_planners(states in prop_oneof![Just(0usize), Just(usize::MAX), 1usize..6],
                           actions in prop_oneof![Just(0usize), Just(1usize << 40), 1usize..4],
                           p in any_f64(), r in any_f64(), gamma in any_f64(), tol in any_f64(),
                           fixed in any_f64()) {
        match StateActionMap::new(states, actions) {
            Ok(m) => prop_assert_eq!(m.pairs_seen(), 0),
            Err(e) => prop_assert!(e.to_string().contains("at least one state"), "{}", e),
        }
        let Ok(mut m) = ExplicitModel::new(states, actions) else { return Ok(()); };
        let o = Outcome { next: StateId::new(0), probability: p, reward: r, terminal: false };
        if let Err(e) = m.set(StateId::new(0), ActionId::new(0), vec![o]) {
            let msg = e.to_string();
            prop_assert!(msg.contains("probabilit") || msg.contains("reward"), "{}", msg);
        }
        for result in [
            value_iteration(&m, gamma, tol, 50, Unvisited::Fixed(fixed)),
            prioritized_sweeping(&m, gamma, tol, 500, Unvisited::Fixed(fixed)),
        ] {
            match result {
                Ok((q, _)) => prop_assert!(q.values().iter().all(|v| v.is_finite())),
                Err(e) => {
                    let msg = e.to_string();
                    prop_assert!(msg.contains("`gamma`") || msg.contains("`tolerance`") || msg.contains("`theta`")
                        || msg.contains("unvisited") || msg.contains("no transitions"), "{}", msg);
                }
            }
        }
    }
}
