//! Invariants over random inputs.

use proptest::prelude::*;
use qlearn::{
    DoubleQLearning, ExpectedSarsa, Greedy, QLearning, QLearningForm, QTable, Sarsa, UpdateRule,
};
use rand::SeedableRng;
use somrl_traits::{ActionId, Constant, Policy, StateId, Transition};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// |Q| never exceeds max(|init|, R_max / (1 - gamma)), whatever the transitions.
    #[test]
    fn q_stays_within_its_bound(init in -5.0f64..5.0, gamma in 0.0f64..0.95,
                                rule in 0usize..4, alpha in 0.01f64..1.0,
                                steps in prop::collection::vec((0usize..5, 0usize..3, -3.0f64..3.0, 0usize..5, any::<bool>()), 1..300)) {
        let mut q = QTable::new(5, 3, init).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        let r_max = 3.0f64;
        let bound = init.abs().max(r_max / (1.0 - gamma)) + 1e-9;
        let mut double = DoubleQLearning::for_table(&q);
        for (i, (s, a, r, s2, done)) in steps.into_iter().enumerate() {
            let t = Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(s2), done);
            let next = Some(ActionId::new((s + a) % 3));
            match rule {
                0 => QLearning::new(QLearningForm::Incremental).update(&mut q, &t, None, alpha, gamma, i as u64, &mut rng),
                1 => Sarsa.update(&mut q, &t, next, alpha, gamma, i as u64, &mut rng),
                2 => ExpectedSarsa::new(Constant::new(0.3).unwrap()).unwrap().update(&mut q, &t, None, alpha, gamma, i as u64, &mut rng),
                _ => double.update(&mut q, &t, None, alpha, gamma, i as u64, &mut rng),
            }.unwrap();
            for v in q.values().iter().chain(double.second().values()) {
                prop_assert!(v.abs() <= bound, "|{v}| > {bound}");
            }
        }
    }

    /// Greedy returns an argmax, the lowest one on ties.
    #[test]
    fn greedy_returns_the_first_argmax(values in prop::collection::vec(-3i32..3, 1..12)) {
        let values: Vec<f64> = values.into_iter().map(f64::from).collect();
        let mut rng = rand::rngs::StdRng::seed_from_u64(0);
        let a = Greedy.choose(&values, 0, &mut rng).unwrap().index();
        let max = values.iter().cloned().fold(f64::MIN, f64::max);
        prop_assert_eq!(values[a], max);
        prop_assert!(values[..a].iter().all(|v| *v < max));
    }
}
