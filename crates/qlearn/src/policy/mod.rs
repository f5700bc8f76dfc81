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
#[inline]
pub(crate) fn check_values(values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(Error::NoActions);
    }
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::NonFinite(NonFinite::new("action value", *v))),
        None => Ok(()),
    }
}

/// A schedule's value at `step`, which must be a probability.
#[inline]
pub(crate) fn probability<S: Schedule>(s: &S, step: u64) -> Result<f64> {
    let p = s.value(step);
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
    use super::uniform_index;
    use rand::{RngExt, SeedableRng, rngs::StdRng};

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
