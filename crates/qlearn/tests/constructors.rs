//! Every public constructor with arbitrary parameters: `Ok` or a typed `Err` naming the
//! problem, never a panic.

use proptest::prelude::*;
use qlearn::{
    Agent, Bins, Chain, Error, Fixed, Greedy, GridWorld, Product, QLearning, QTable, StepSize,
    Tabular,
};
use rand::SeedableRng;
use somrl_traits::Quantizer;
use somrl_traits::StateId;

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

/// Sizes log-uniform over the whole range: an exponent e in 0..=64, then a uniform value in
/// [2^(e-1), 2^e); and the edges 0, 1, 2^40 and usize::MAX themselves.
fn any_size() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1),
        Just(1 << 40),
        Just(usize::MAX),
        (0u32..=64, any::<u64>()).prop_map(|(e, r)| match e {
            0 => 0,
            e => {
                let low = 1u64 << (e - 1);
                usize::try_from(low + r % low).unwrap_or(usize::MAX)
            }
        }),
    ]
}

/// Allocations below this many elements are made; those far beyond the machine's memory (over
/// 2^43 elements, 64 TiB of `f64`) must fail cleanly; the sizes between would really take
/// gigabytes, so the test does not ask for them.
const SMALL: usize = 1 << 22;
const HUGE: usize = 1 << 43;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn tables_grids_chains(states in any_size(), actions in any_size(), init in any_f64(),
                           w in any_size(), h in any_size(), reward in any_f64(), slip in any_f64()) {
        let values = states.checked_mul(actions);
        let too_many_actions = actions > QTable::MAX_ACTIONS;
        if actions == 0 || too_many_actions || !init.is_finite()
            || values.is_none_or(|n| n <= SMALL || n > HUGE) {
            match QTable::new(states, actions, init) {
                Ok(q) => {
                    prop_assert!(actions >= 1 && !too_many_actions && init.is_finite());
                    prop_assert_eq!(Some(q.values().len()), values);
                    prop_assert_eq!(q.n_states(), states);
                }
                Err(e) => {
                    let m = e.to_string();
                    if actions == 0 {
                        prop_assert!(m.contains("zero actions"), "{}", m);
                    } else if too_many_actions {
                        prop_assert!(m.contains("QTable::MAX_ACTIONS = 1048576"), "{}", m);
                    } else if !init.is_finite() {
                        prop_assert!(m.contains("initial value"), "{}", m);
                    } else {
                        prop_assert!(m.contains("too many states"), "{}", m);
                    }
                }
            }
        }
        let cells = w.checked_mul(h);
        if cells.is_none_or(|n| n <= SMALL || n > 1 << 32) {
            match GridWorld::new(w, h) {
                Ok(g) => prop_assert_eq!(Some(g.n_states()), cells),
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.contains("width x height"), "{}", m);
                    prop_assert!(cells.is_none_or(|n| n == 0 || n > 1 << 32));
                }
            }
        }
        match Chain::new(states, reward) {
            Ok(c) => {
                prop_assert!(states >= 2 && reward.is_finite());
                if let Err(e) = c.with_slip(slip) {
                    prop_assert!(e.to_string().contains("`slip`"));
                }
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("`n`") || m.contains("goal_reward"), "{}", m);
            }
        }
        // Tabular encoders of any size, and an agent over them: a typed error, never an abort.
        let enc = Tabular::new(states);
        prop_assert_eq!(enc.n_states(), states);
        if states <= SMALL || states > HUGE {
            let mut agent = Agent::new(
                Fixed(enc),
                Greedy,
                QLearning::default(),
                StepSize::visit_count(1.0).unwrap(),
                0.9,
                QTable::new(0, 2, 0.0).unwrap(),
            ).unwrap();
            let mut rng = rand::rngs::StdRng::seed_from_u64(0);
            match agent.start(&StateId::new(0), &mut rng) {
                Ok(_) => prop_assert_eq!(agent.table().n_states(), states),
                Err(Error::TooManyStates) => prop_assert!(states > HUGE),
                Err(e) => prop_assert!(states == 0, "{}", e), // state 0 of no states
            }
        }
    }

    #[test]
    fn bins_products_step_sizes(edges in prop::collection::vec(any_f64(), 0..6), width in any_f64(),
                                first in any_f64(), count in any_size(), exponent in any_f64()) {
        match Bins::new(edges.clone()) {
            Ok(b) => {
                let p = Product::new(vec![b.clone(), b]);
                prop_assert!(p.is_ok());
            }
            Err(e) => prop_assert!(e.to_string().contains("bin edges"), "{}", e),
        }
        if count <= 1 << 16 || count > Bins::MAX_EDGES {
            match Bins::uniform(first, width, count) {
                Ok(b) => prop_assert_eq!(b.edges().len(), count),
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.contains("`width`") || m.contains("bin edges")
                        || m.contains("Bins::MAX_EDGES = 16777216"), "{}", m);
                    if count > Bins::MAX_EDGES && width > 0.0 && width.is_finite() {
                        prop_assert!(m.contains("`count`"), "{}", m);
                    }
                }
            }
        }
        if let Err(e) = StepSize::visit_count(exponent) {
            prop_assert!(e.to_string().contains("`exponent`"));
        }
    }
}
