//! Policies: how an action is chosen from the values of the actions in the current state.
//!
//! | policy | with probability ... | |
//! |---|---|---|
//! | [`Greedy`] | 1: the action of highest value, ties to the lowest index | evaluation |
//! | [`EpsilonGreedy`] | eps(t): uniform random; else greedy | the usual exploration |
//! | [`EpsilonGreedyRandomTies`] | eps(t): uniform random; else greedy, ties at random | Sutton and Barto's Dyna maze |
//! | [`EpsilonProportional`] | eps(t): random, each action with probability proportional to its value; else greedy | the NXT study's rule |
//! | [`Softmax`] | p(a) = exp(Q(a)/tau(t)) / sum_b exp(Q(b)/tau(t)) | Boltzmann exploration |
//!
//! All implement [`somrl_traits::Policy`]; none allocates; all draw only from the rng given.
//! Zero actions give [`Error::NoActions`], a NaN or infinite value [`Error::NonFinite`].
//!
//! [`Error::NoActions`]: crate::Error::NoActions
//! [`Error::NonFinite`]: crate::Error::NonFinite

mod epsilon_greedy;
mod greedy;
mod proportional;
mod random_ties;
mod softmax;

pub use epsilon_greedy::EpsilonGreedy;
pub use greedy::Greedy;
pub use proportional::EpsilonProportional;
pub use random_ties::EpsilonGreedyRandomTies;
pub use softmax::Softmax;

use crate::error::{Error, Result};
use somrl_traits::{NonFinite, Schedule};

/// Checks a row of values: at least one, all finite.
///
/// Every policy's choice of every step runs it, so the test is one branch for the whole row:
/// `v * 0.0` is a zero (of either sign) for a finite `v` and NaN for an infinite or NaN one,
/// and a sum of zeros is a zero, so the sum is NaN exactly when some value is not finite. Only
/// then is the first such value looked for, for the error ([`first_non_finite`]), which is the
/// one the direct search gives.
#[inline]
pub(crate) fn check_values(values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(Error::NoActions);
    }
    // A row of four (every grid world's) summed in a tree, without a loop.
    let zeros = if let [a, b, c, d] = values {
        (a * 0.0 + b * 0.0) + (c * 0.0 + d * 0.0)
    } else {
        values.iter().fold(0.0, |sum, v| sum + v * 0.0)
    };
    if zeros.is_nan() {
        Err(first_non_finite(values))
    } else {
        Ok(())
    }
}

/// The error of [`check_values`] for a row with a value that is not finite: the first one.
#[cold]
#[inline(never)]
fn first_non_finite(values: &[f64]) -> Error {
    let v = values.iter().copied().find(|v| !v.is_finite());
    Error::NonFinite(NonFinite::new("action value", v.unwrap_or(f64::NAN)))
}

/// A schedule's value at `step`, which must be a probability.
///
/// The common case in one integer comparison: the bits of a float with the sign bit clear
/// order as the float does, and those of a NaN of either sign or of a negative number are
/// above those of 1.0; so bits up to 1.0's are exactly +0 to 1. Only -0.0, which is in
/// [0, 1] too, and the errors take [`probability_slow`].
#[inline]
pub(crate) fn probability<S: Schedule>(s: &S, step: u64) -> Result<f64> {
    let p = s.value(step);
    if p.to_bits() <= 1.0f64.to_bits() {
        Ok(p)
    } else {
        probability_slow(p, step)
    }
}

/// [`probability`] for a value whose bits are above 1.0's: -0.0 or an error.
#[cold]
#[inline(never)]
fn probability_slow(p: f64, step: u64) -> Result<f64> {
    if (0.0..=1.0).contains(&p) {
        Ok(p)
    } else {
        Err(Error::ScheduleOutOfRange {
            name: "epsilon",
            step,
            value: p,
            expected: "a probability in [0, 1]",
        })
    }
}

/// A uniform index in `0..n` (n >= 1), drawing exactly what `rng.random_range(0..n)` draws and
/// returning the same index: rand's single-sample method for ranges within `u32` (one 32-bit
/// draw, multiplied by n; a second draw only in the 1 in 2^32-ish case that the low half
/// falls in the biased zone). Written out so that it inlines into the policies' hot path,
/// which rand's generic sampler does not; the test below holds it to rand's results.
#[inline(always)]
pub(crate) fn uniform_index<R: rand::Rng + ?Sized>(rng: &mut R, n: usize) -> usize {
    use rand::RngExt;
    let Ok(range) = u32::try_from(n) else {
        return rng.random_range(0..n);
    };
    let wide = u64::from(rng.next_u32()) * u64::from(range);
    let (mut hi, lo) = ((wide >> 32) as u32, wide as u32);
    if lo > range.wrapping_neg() {
        let next_hi = ((u64::from(rng.next_u32()) * u64::from(range)) >> 32) as u32;
        hi += u32::from(lo.checked_add(next_hi).is_none());
    }
    hi as usize
}

#[cfg(test)]
mod tests {
    use super::{check_values, probability, uniform_index};
    use crate::error::Error;
    use rand::{RngExt, SeedableRng, rngs::StdRng};
    use somrl_traits::{Constant, Schedule};

    /// Values of every kind: zeros of both signs, subnormals, extremes, infinities, NaNs of
    /// both signs and other payloads.
    const VALUES: [f64; 16] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e4 + 0.25,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];

    /// The direct check: the first value that is not finite.
    fn direct(values: &[f64]) -> Option<u64> {
        values.iter().find(|v| !v.is_finite()).map(|v| v.to_bits())
    }

    fn outcome(values: &[f64]) -> Option<u64> {
        match check_values(values) {
            Ok(()) => None,
            Err(Error::NonFinite(e)) => Some(e.value.to_bits()),
            Err(e) => panic!("unexpected {e:?}"),
        }
    }

    #[test]
    fn check_values_finds_what_the_direct_search_finds() {
        let mut values = VALUES.to_vec();
        values.push(-f64::NAN);
        values.push(f64::from_bits(0x7ff0_0000_0000_0001)); // a signalling NaN
        let mut rng = StdRng::seed_from_u64(0);
        for len in 1..=9 {
            for _ in 0..2_000 {
                let row: Vec<f64> = (0..len)
                    .map(|_| values[rng.random_range(0..values.len())])
                    .collect();
                assert_eq!(outcome(&row), direct(&row), "{row:?}");
            }
        }
        assert!(matches!(check_values(&[]), Err(Error::NoActions)));
    }

    #[test]
    fn probability_accepts_exactly_zero_to_one() {
        let mut values = VALUES.to_vec();
        values.extend([1.0 + f64::EPSILON, 1.0 - f64::EPSILON / 2.0, -f64::NAN]);
        for p in values {
            let direct = (0.0..=1.0).contains(&p);
            match probability(&AnyValue(p), 7) {
                Ok(v) => assert!(direct && v.to_bits() == p.to_bits(), "{p}"),
                Err(Error::ScheduleOutOfRange { value, step: 7, .. }) => {
                    assert!(!direct && value.to_bits() == p.to_bits(), "{p}")
                }
                Err(e) => panic!("unexpected {e:?}"),
            }
        }
        assert_eq!(probability(&Constant::new(1.0).unwrap(), 0).ok(), Some(1.0));
    }

    /// A schedule that answers any value (a user's own could).
    struct AnyValue(f64);
    impl Schedule for AnyValue {
        fn value(&self, _step: u64) -> f64 {
            self.0
        }
    }

    #[test]
    fn uniform_index_draws_what_rand_draws() {
        for n in [1usize, 2, 3, 4, 6, 7, 100, 1 << 20, u32::MAX as usize] {
            let (mut a, mut b) = (
                StdRng::seed_from_u64(n as u64),
                StdRng::seed_from_u64(n as u64),
            );
            for _ in 0..10_000 {
                assert_eq!(uniform_index(&mut a, n), b.random_range(0..n), "n {n}");
            }
            // The streams stay in step: both drew the same number of words.
            assert_eq!(a.random::<u64>(), b.random::<u64>());
        }
    }
}
