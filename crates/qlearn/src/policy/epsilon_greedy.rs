use super::{check_values, probability};
use crate::bounds::{PROBABILITY, check_schedule};
use crate::error::{Error, Result};
use crate::table::argmax;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, AnySchedule, Policy, Schedule};

/// With probability eps(t) a uniformly random action, otherwise the greedy one (ties to the
/// lowest index). One uniform draw decides (none when eps is 0 or 1); a second picks the random
/// action.
///
/// ```
/// use qlearn::EpsilonGreedy;
/// use somrl_traits::{Constant, Policy};
/// let p = EpsilonGreedy::new(Constant::new(0.1)?)?;
/// // An epsilon out of [0, 1] fails here, not at the first step.
/// assert!(EpsilonGreedy::new(Constant::new(1.5)?).is_err());
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let greedy = (0..1000).filter(|_| p.choose(&[0.0, 1.0], 0, &mut rng).unwrap().index() == 1).count();
/// assert!(greedy > 900); // 0.9 + 0.1 / 2 expected
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "EpsilonGreedyRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct EpsilonGreedy<S = AnySchedule> {
    /// eps(t), a probability. Private, so that a checked schedule cannot be swapped for one out of range.
    epsilon: S,
}

impl<S: Schedule> EpsilonGreedy<S> {
    /// Epsilon-greedy with `epsilon(t)`. Every value the schedule can take must be in [0, 1]: checked here
    /// with [`Schedule::bounds`] (a schedule without bounds is checked at every step instead).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `epsilon` when the schedule's bounds leave that range
    /// (a constant epsilon of 1.5).
    pub fn new(epsilon: S) -> Result<Self> {
        check_schedule("epsilon", &epsilon, PROBABILITY)?;
        Ok(Self { epsilon })
    }

    /// The schedule epsilon(t).
    ///
    /// ```
    /// use somrl_traits::{Constant, Schedule};
    /// let p = qlearn::EpsilonGreedy::new(Constant::new(0.25)?)?;
    /// assert_eq!(p.epsilon().value(0), 0.25);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn epsilon(&self) -> &S {
        &self.epsilon
    }
}

#[cfg(feature = "serde")]
crate::bounds::checked_deserialize!(EpsilonGreedy, EpsilonGreedyRaw { epsilon });

impl<S: Schedule> Policy for EpsilonGreedy<S> {
    type Error = Error;

    #[inline(always)]
    fn choose<R: Rng + ?Sized>(&self, values: &[f64], step: u64, rng: &mut R) -> Result<ActionId> {
        check_values(values)?;
        let eps = probability(&self.epsilon, step)?;
        // eps = 1 always explores: no need to draw the coin.
        if eps >= 1.0 || (eps > 0.0 && rng.random::<f64>() < eps) {
            Ok(ActionId::new(super::uniform_index(rng, values.len())))
        } else {
            Ok(ActionId::new(argmax(values)))
        }
    }
}
