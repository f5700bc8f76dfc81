//! Policies: how an action is chosen from the values of the actions in the current state.
//!
//! | policy | with probability ... | |
//! |---|---|---|
//! | [`Greedy`] | 1: the action of highest value, ties to the lowest index | evaluation |
//! | [`EpsilonGreedy`] | eps(t): uniform random; else greedy | the usual exploration |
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
mod softmax;

pub use epsilon_greedy::EpsilonGreedy;
pub use greedy::Greedy;
pub use proportional::EpsilonProportional;
pub use softmax::Softmax;

use crate::error::{Error, Result};
use somrl_traits::Schedule;

/// Checks a row of values: at least one, all finite.
#[inline]
pub(crate) fn check_values(values: &[f64]) -> Result<()> {
    if values.is_empty() {
        return Err(Error::NoActions);
    }
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::NonFinite {
            what: "action value",
            value: *v,
        }),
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
