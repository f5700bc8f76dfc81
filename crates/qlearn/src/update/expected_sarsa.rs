use super::{UpdateRule, bootstrap, move_toward, scheduled};
use crate::QTable;
use crate::bounds::{PROBABILITY, check_schedule};
use crate::error::Result;
use crate::table::argmax;
use rand::Rng;
use somrl_traits::{ActionId, AnySchedule, Schedule, Transition};

/// Expected SARSA under an epsilon-greedy policy: the target is
/// r + gamma [(1 - eps) Q(s', a*) + eps mean_b Q(s', b)], with a* the greedy action (lowest
/// index on ties) and eps = epsilon(t), or r after a terminal step.
///
/// Give it the same epsilon schedule as the behaviour policy to learn that policy's values
/// (on-policy); eps = 0 makes it Q-learning.
///
/// ```
/// use qlearn::ExpectedSarsa;
/// use somrl_traits::Constant;
/// let rule = ExpectedSarsa::new(Constant::new(0.1)?)?;
/// assert!(ExpectedSarsa::new(Constant::new(1.5)?).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "ExpectedSarsaRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct ExpectedSarsa<S = AnySchedule> {
    /// epsilon(t) of the policy whose expectation is taken; values must lie in [0, 1]. Private, so that a checked schedule cannot be swapped for one out of range.
    epsilon: S,
}

impl<S: Schedule> ExpectedSarsa<S> {
    /// Expected SARSA for an epsilon-greedy policy with `epsilon(t)`. Every value the schedule can take must be in [0, 1]: checked here
    /// with [`Schedule::bounds`] (a schedule without bounds is checked at every step instead).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `epsilon` when the schedule's bounds leave that range
    /// (a constant epsilon of 1.5).
    pub fn new(epsilon: S) -> Result<Self> {
        check_schedule("epsilon", &epsilon, PROBABILITY)?;
        Ok(Self { epsilon })
    }

    /// The schedule epsilon(t).
    ///
    /// ```
    /// use somrl_traits::{Constant, Schedule};
    /// let p = qlearn::ExpectedSarsa::new(Constant::new(0.25)?)?;
    /// assert_eq!(p.epsilon().value(0), 0.25);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn epsilon(&self) -> &S {
        &self.epsilon
    }
}

#[cfg(feature = "serde")]
crate::bounds::checked_deserialize!(ExpectedSarsa, ExpectedSarsaRaw { epsilon });

impl<S: Schedule> UpdateRule for ExpectedSarsa<S> {
    #[inline]
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        step: u64,
        _rng: &mut R,
    ) -> Result<f64> {
        let eps = scheduled(
            "epsilon",
            &self.epsilon,
            step,
            false,
            "a probability in [0, 1]",
        )?;
        let target = bootstrap(t, gamma, |s2| {
            let row = q.row_unchecked(s2);
            let n = row.len() as f64;
            let mut mean = row.iter().sum::<f64>() / n;
            if !mean.is_finite() {
                // The sum of values near f64::MAX overflows where their mean does not: divide
                // first (only then, so that ordinary values keep their bits).
                mean = row.iter().map(|v| v / n).sum::<f64>();
            }
            (1.0 - eps) * row[argmax(row)] + eps * mean
        });
        move_toward(q, t, target, alpha)
    }
}
