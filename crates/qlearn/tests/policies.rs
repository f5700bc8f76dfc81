//! The policies' action frequencies match their probabilities.

use qlearn::{EpsilonGreedy, EpsilonProportional, Greedy, Softmax};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{Constant, InverseTime, Policy, Scaled};

/// Pearson's chi-square statistic of observed counts against expected probabilities.
fn chi_square(counts: &[u64], probs: &[f64]) -> f64 {
    let n: u64 = counts.iter().sum();
    counts
        .iter()
        .zip(probs)
        .filter(|(_, p)| **p > 0.0)
        .map(|(c, p)| {
            let e = p * n as f64;
            (*c as f64 - e).powi(2) / e
        })
        .sum()
}

fn frequencies<P: Policy>(p: &P, values: &[f64], step: u64, n: usize, seed: u64) -> Vec<u64>
where
    P::Error: std::fmt::Debug,
{
    let mut rng = StdRng::seed_from_u64(seed);
    let mut counts = vec![0u64; values.len()];
    for _ in 0..n {
        counts[p.choose(values, step, &mut rng).unwrap().index()] += 1;
    }
    counts
}

// 99.9% quantiles of chi-square: 3 degrees of freedom 16.27, 2 degrees 13.82, 1 degree 10.83.
const CHI2_999_DF3: f64 = 16.27;
const CHI2_999_DF2: f64 = 13.82;

#[test]
fn the_nxt_rule_explores_in_proportion_to_the_q_values() {
    // The NXT study: lr = 1/(1 + t/100), epsilon = lr / 4. At t = 0 epsilon is 0.25.
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    let policy = EpsilonProportional::new(Scaled::new(lr, 0.25).unwrap()).unwrap();
    let values = [0.5, 1.5, 1.0, 1.0];
    // P(a) = (1 - eps) [a greedy] + eps Q(a) / sum Q; greedy is action 1.
    let eps = 0.25;
    let total: f64 = values.iter().sum();
    let probs: Vec<f64> = values
        .iter()
        .enumerate()
        .map(|(a, q)| eps * q / total + if a == 1 { 1.0 - eps } else { 0.0 })
        .collect();
    let counts = frequencies(&policy, &values, 0, 40_000, 17);
    let chi = chi_square(&counts, &probs);
    assert!(
        chi < CHI2_999_DF3,
        "chi-square {chi} for {counts:?} vs {probs:?}"
    );
    // Later, epsilon = 1/(1 + 700/100)/4 = 1/32.
    let counts = frequencies(&policy, &values, 700, 40_000, 18);
    let eps = 1.0 / 32.0;
    let probs: Vec<f64> = values
        .iter()
        .enumerate()
        .map(|(a, q)| eps * q / total + if a == 1 { 1.0 - eps } else { 0.0 })
        .collect();
    assert!(chi_square(&counts, &probs) < CHI2_999_DF3);
}

#[test]
fn the_nxt_rule_with_negative_or_zero_values() {
    let always = EpsilonProportional::new(Constant::new(1.0).unwrap()).unwrap();
    // Negative values count as zero: action 0 is never drawn.
    let counts = frequencies(&always, &[-1.0, 1.0, 3.0], 0, 20_000, 1);
    assert_eq!(counts[0], 0);
    assert!(chi_square(&counts, &[0.0, 0.25, 0.75]) < 10.83);
    // All zero (or negative): uniform.
    let counts = frequencies(&always, &[0.0, -2.0, 0.0], 0, 30_000, 2);
    assert!(chi_square(&counts, &[1.0 / 3.0; 3]) < CHI2_999_DF2);
}

#[test]
fn epsilon_greedy_and_softmax_frequencies() {
    let eg = EpsilonGreedy::new(Constant::new(0.3).unwrap()).unwrap();
    let counts = frequencies(&eg, &[0.0, 2.0, 1.0], 0, 30_000, 3);
    assert!(chi_square(&counts, &[0.1, 0.8, 0.1]) < CHI2_999_DF2);

    let sm = Softmax::new(Constant::new(0.5).unwrap()).unwrap();
    let values = [0.0, 0.5, 1.0];
    let z: f64 = values.iter().map(|v: &f64| (v / 0.5).exp()).sum();
    let probs: Vec<f64> = values.iter().map(|v| (v / 0.5).exp() / z).collect();
    let counts = frequencies(&sm, &values, 0, 30_000, 4);
    assert!(chi_square(&counts, &probs) < CHI2_999_DF2);
    // Huge values do not overflow.
    let counts = frequencies(&sm, &[1e300, 1e300 - 1e290], 0, 100, 5);
    assert_eq!(counts[0], 100);
}

#[test]
fn a_policy_with_epsilon_zero_is_greedy_and_draws_nothing() {
    let eg = EpsilonGreedy::new(Constant::new(0.0).unwrap()).unwrap();
    let mut a = StdRng::seed_from_u64(9);
    let mut b = StdRng::seed_from_u64(9);
    for _ in 0..10 {
        assert_eq!(eg.choose(&[1.0, 5.0], 0, &mut a).unwrap().index(), 1);
    }
    // The rng did not move.
    use rand::RngExt;
    assert_eq!(a.random::<u64>(), b.random::<u64>());
    assert_eq!(Greedy.choose(&[1.0], 0, &mut a).unwrap().index(), 0);
}
