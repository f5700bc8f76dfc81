//! Every public constructor and planner with arbitrary parameters: `Ok` or a typed `Err` naming
//! the problem, never a panic. Sizes are drawn log-uniform over the whole range of `usize`.

mod common;

use common::log_uniform;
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

/// Pairs that a map may be asked to allocate in a test: few, or so many (2^46 x 24 bytes and
/// more, beyond any address space in use) that the reservation must fail. Between the two a
/// map is legitimately large and the test does not build it.
fn testable(states: usize, actions: usize) -> bool {
    match states.checked_mul(actions) {
        None | Some(0) => true,
        Some(n) => n <= 1 << 12 && states <= 1 << 12 || n >= 1 << 46,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn models_and_planners(states in log_uniform(), actions in log_uniform(),
                           p in any_f64(), r in any_f64(), gamma in any_f64(), tol in any_f64(),
                           fixed in any_f64()) {
        if !testable(states, actions) {
            return Ok(());
        }
        match StateActionMap::new(states, actions) {
            Ok(m) => {
                prop_assert!(states.checked_mul(actions).is_some_and(|n| n > 0 && n <= 1 << 12));
                prop_assert_eq!(m.pairs_seen(), 0);
            }
            Err(e) => prop_assert!(e.to_string().contains("at least one state"), "{}", e),
        }
        let Ok(mut m) = ExplicitModel::new(states, actions) else { return Ok(()); };
        let o = Outcome::new(StateId::new(0), p, r, false);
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

    /// Any transition into a map of any size: recorded when in range, else a typed error
    /// naming the index, and the map unchanged.
    #[test]
    fn records_at_any_index(states in 1usize..64, actions in 1usize..8,
                            s in log_uniform(), a in log_uniform(), s2 in log_uniform(),
                            r in any_f64()) {
        let mut map = StateActionMap::new(states, actions).unwrap();
        let before = map.clone();
        let t = somrl_traits::Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(s2), false);
        match map.record(&t) {
            Ok(()) => prop_assert!(s < states && a < actions && s2 < states && r.is_finite()),
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.contains("out of range") || msg.contains("reward"), "{}", msg);
                prop_assert_eq!(&map, &before);
            }
        }
        use vsam::TransitionModel;
        let known = map.is_known(StateId::new(s), ActionId::new(a));
        prop_assert_eq!(known, map.n_records() == 1);
    }
}
