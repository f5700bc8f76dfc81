//! FrozenLake and Taxi against Gymnasium's own tables, entry for entry and bit for bit.
//!
//! The reference is `tests/data/gymnasium_worlds.json`, written by
//! `benches/compare/gymnasium_reference.py` from Gymnasium 1.4.0's `env.unwrapped.P` and
//! `initial_state_distrib`.

use qlearn::{FiniteMdp, FrozenLake, Taxi};
use serde_json::Value;
use somrl_traits::{ActionId, Environment, StateId};

const REFERENCE: &str = include_str!("data/gymnasium_worlds.json");

fn reference(name: &str) -> Value {
    let all: Value = serde_json::from_str(REFERENCE).unwrap();
    assert_eq!(all["gymnasium"], "1.4.0", "the docs cite Gymnasium 1.4.0");
    all["worlds"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == name)
        .unwrap_or_else(|| panic!("{name} is not in the reference"))
        .clone()
}

/// The first difference between our model and Gymnasium's, comparing every (state, action)'s
/// outcomes in order and the start distribution, bit for bit.
fn first_difference(name: &str, ours: &FiniteMdp, n_actions: usize) -> Option<String> {
    let w = reference(name);
    if (w["n_states"].as_u64(), w["n_actions"].as_u64())
        != (Some(ours.n_states() as u64), Some(n_actions as u64))
    {
        return Some(format!("{name}: shape"));
    }
    for (s, actions) in w["P"].as_array().unwrap().iter().enumerate() {
        for (a, list) in actions.as_array().unwrap().iter().enumerate() {
            let theirs = list.as_array().unwrap();
            let o = ours.outcomes(StateId::new(s), ActionId::new(a)).unwrap();
            if o.len() != theirs.len() {
                return Some(format!("{name}: P[{s}][{a}] has {} entries", theirs.len()));
            }
            for (o, t) in o.iter().zip(theirs) {
                let p = t[0].as_f64().unwrap();
                let next = t[1].as_u64().unwrap() as usize;
                let r = t[2].as_f64().unwrap();
                let term = t[3].as_bool().unwrap();
                if (
                    o.probability.to_bits(),
                    o.next.index(),
                    o.reward.to_bits(),
                    o.terminal,
                ) != (p.to_bits(), next, r.to_bits(), term)
                {
                    return Some(format!("{name}: P[{s}][{a}]: ours {o:?}, Gymnasium's {t}"));
                }
            }
        }
    }
    let isd: Vec<u64> = w["initial_state_distrib"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().to_bits())
        .collect();
    let ours_isd: Vec<u64> = ours
        .start_distribution()
        .iter()
        .map(|x| x.to_bits())
        .collect();
    (ours_isd != isd).then(|| format!("{name}: initial_state_distrib"))
}

/// The model goes through the builder's checks unchanged (the presets skip them).
fn assert_valid(m: &FiniteMdp, n_actions: usize) {
    let mut b = FiniteMdp::builder()
        .n_states(m.n_states())
        .n_actions(n_actions)
        .start_distribution(m.start_distribution().to_vec());
    for s in 0..m.n_states() {
        for a in 0..n_actions {
            for o in m.outcomes(StateId::new(s), ActionId::new(a)).unwrap() {
                b = b.outcome(StateId::new(s), ActionId::new(a), *o);
            }
        }
    }
    assert_eq!(&b.build().unwrap(), m);
}

#[test]
fn frozen_lake_is_gymnasiums_entry_for_entry() {
    for (name, lake) in [
        ("frozen_lake_4x4_slippery", FrozenLake::four_by_four(true)),
        ("frozen_lake_4x4", FrozenLake::four_by_four(false)),
        ("frozen_lake_8x8_slippery", FrozenLake::eight_by_eight(true)),
        ("frozen_lake_8x8", FrozenLake::eight_by_eight(false)),
    ] {
        assert_eq!(lake.n_actions(), 4);
        assert_eq!(first_difference(name, lake.model(), 4), None);
        assert_valid(lake.model(), 4);
    }
    // The registered time limits the docs give.
    assert_eq!(reference("frozen_lake_4x4")["max_episode_steps"], 100);
    assert_eq!(reference("frozen_lake_8x8")["max_episode_steps"], 200);
}

#[test]
fn taxi_is_gymnasiums_entry_for_entry() {
    let taxi = Taxi::new();
    assert_eq!(taxi.n_actions(), 6);
    assert_eq!(first_difference("taxi", taxi.model(), 6), None);
    assert_valid(taxi.model(), 6);
    assert_eq!(reference("taxi")["max_episode_steps"], 200);
    let rainy = Taxi::rainy(0.8).unwrap();
    assert_eq!(first_difference("taxi_rainy", rainy.model(), 6), None);
    assert_valid(rainy.model(), 6);
    // Another probability is another table.
    let wet = Taxi::rainy(0.7).unwrap();
    assert!(first_difference("taxi_rainy", wet.model(), 6).is_some());
    assert!(Taxi::rainy(1.5).is_err());
}

#[test]
fn a_model_that_differs_in_one_entry_is_caught() {
    // The comparison can fail: the lake with a success rate off by one ulp is not Gymnasium's.
    let off = FrozenLake::builder()
        .success_rate(f64::from_bits((1.0f64 / 3.0).to_bits() + 1))
        .build()
        .unwrap();
    let diff = first_difference("frozen_lake_4x4_slippery", off.model(), 4).unwrap();
    assert!(
        diff.starts_with("frozen_lake_4x4_slippery: P[0][0]"),
        "{diff}"
    );
    // And Taxi with one reward changed (a legal drop-off made illegal) is not Gymnasium's.
    let mut b = FiniteMdp::builder()
        .n_states(500)
        .n_actions(6)
        .start_distribution(Taxi::new().model().start_distribution().to_vec());
    let taxi = Taxi::new();
    let mut changed = false;
    for s in 0..500 {
        for a in 0..6 {
            let mut o = taxi
                .model()
                .outcomes(StateId::new(s), ActionId::new(a))
                .unwrap()[0];
            if o.reward == 20.0 && !changed {
                o.reward = -10.0;
                changed = true;
            }
            b = b.outcome(StateId::new(s), ActionId::new(a), o);
        }
    }
    assert!(changed);
    assert!(first_difference("taxi", &b.build().unwrap(), 6).is_some());
}

/// The optimal expected return from the start within `horizon` steps, undiscounted, by
/// backward induction on the model: V_0 = 0, V_{k+1}(s) = max_a sum_o p (r + [not terminal] V_k).
fn optimal_return(m: &FiniteMdp, n_actions: usize, horizon: usize) -> f64 {
    let mut v = vec![0.0; m.n_states()];
    for _ in 0..horizon {
        v = (0..m.n_states())
            .map(|s| {
                (0..n_actions)
                    .map(|a| {
                        m.outcomes(StateId::new(s), ActionId::new(a))
                            .unwrap()
                            .iter()
                            .map(|o| {
                                o.probability
                                    * (o.reward + if o.terminal { 0.0 } else { v[o.next.index()] })
                            })
                            .sum::<f64>()
                    })
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
    }
    m.start_distribution()
        .iter()
        .zip(&v)
        .map(|(p, v)| p * v)
        .sum()
}

#[test]
fn the_optima_are_those_gymnasium_registers() {
    // Gymnasium's envs/__init__.py beside each registration (with its time limit):
    // FrozenLake-v1 "optimum = 0.74", FrozenLake8x8-v1 "optimum = 0.91". Its Taxi-v4 says
    // "optimum = 8.46", a figure from Taxi-v2 (openai/gym pull request 345, 2017); the same
    // backward induction on Gymnasium 1.4.0's own `P` gives 7.93, as ours does.
    let lake4 = optimal_return(FrozenLake::four_by_four(true).model(), 4, 100);
    let lake8 = optimal_return(FrozenLake::eight_by_eight(true).model(), 4, 200);
    let taxi = optimal_return(Taxi::new().model(), 6, 200);
    eprintln!("optimal returns: 4x4 {lake4:.4}, 8x8 {lake8:.4}, taxi {taxi:.4}");
    assert!((lake4 - 0.74).abs() < 0.005, "{lake4}");
    assert!((lake8 - 0.91).abs() < 0.005, "{lake8}");
    assert!((taxi - 7.93).abs() < 1e-9, "{taxi}");
}
