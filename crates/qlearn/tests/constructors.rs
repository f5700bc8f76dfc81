//! Every public constructor with arbitrary parameters: `Ok` or a typed `Err` naming the
//! problem, never a panic.

use proptest::prelude::*;
use qlearn::{Bins, Chain, GridWorld, Product, QTable, StepSize};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(f64::MAX),
        -1e6f64..1e6,
        proptest::num::f64::ANY,
    ]
}

fn any_size() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1),
        Just(usize::MAX),
        Just(1 << 40),
        0usize..100
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn tables_grids_chains(states in any_size(), actions in any_size(), init in any_f64(),
                           w in any_size(), h in any_size(), reward in any_f64(), slip in any_f64()) {
        match QTable::new(states, actions, init) {
            Ok(q) => prop_assert_eq!(q.values().len(), states * actions),
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("actions") || m.contains("initial value") || m.contains("too many states"), "{}", m);
            }
        }
        if let Err(e) = GridWorld::new(w, h) {
            let m = e.to_string();
            prop_assert!(m.contains("width x height") || m.contains("too many states"), "{}", m);
        }
        match Chain::new(states, reward) {
            Ok(c) => {
                if let Err(e) = c.with_slip(slip) {
                    prop_assert!(e.to_string().contains("`slip`"));
                }
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("`n`") || m.contains("goal_reward"), "{}", m);
            }
        }
    }

    #[test]
    fn bins_products_step_sizes(edges in prop::collection::vec(any_f64(), 0..6), width in any_f64(),
                                count in 0usize..20, exponent in any_f64()) {
        match Bins::new(edges.clone()) {
            Ok(b) => {
                let p = Product::new(vec![b.clone(), b]);
                prop_assert!(p.is_ok());
            }
            Err(e) => prop_assert!(e.to_string().contains("bin edges"), "{}", e),
        }
        if let Err(e) = Bins::uniform(0.0, width, count) {
            let m = e.to_string();
            prop_assert!(m.contains("`width`") || m.contains("bin edges"), "{}", m);
        }
        if let Err(e) = StepSize::visit_count(exponent) {
            prop_assert!(e.to_string().contains("`exponent`"));
        }
    }
}
