use super::{check_values, probability};
use crate::bounds::{PROBABILITY, check_schedule};
use crate::error::{Error, Result};
use crate::table::argmax;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, AnySchedule, Policy, Schedule};

/// The NXT study's exploration: with probability eps(t) (the study uses eps = lr / 4) a random
/// action "with a distribution proportionate to the expected rewards", otherwise the greedy one.
///
/// The paper's Q-values are non-negative (rewards in [0, 1], Q starting at 0.5), where the rule is
/// plain: P(a) = Q(a) / sum_b Q(b). For the cases it leaves open this crate chooses:
/// negative values count as 0 (an action worth less than nothing is not favoured), and when no
/// value is positive the random action is uniform.
/// Values so large that their sum overflows `f64` are weighed relative to the largest, with the
/// same proportions.
///
/// ```
/// use qlearn::EpsilonProportional;
/// use somrl_traits::{Constant, Policy};
/// // Always explore: action 1 should come up about 3 times as often as action 0.
/// let p = EpsilonProportional::new(Constant::new(1.0)?)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// let ones = (0..4000).filter(|_| p.choose(&[0.25, 0.75], 0, &mut rng).unwrap().index() == 1).count();
/// assert!((2850..3150).contains(&ones));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "EpsilonProportionalRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct EpsilonProportional<S = AnySchedule> {
    /// eps(t), a probability. Private, so that a checked schedule cannot be swapped for one out of range.
    epsilon: S,
}

impl<S: Schedule> EpsilonProportional<S> {
    /// The NXT rule with `epsilon(t)`. Every value the schedule can take must be in [0, 1]: checked here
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
    /// let p = qlearn::EpsilonProportional::new(Constant::new(0.25)?)?;
    /// assert_eq!(p.epsilon().value(0), 0.25);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn epsilon(&self) -> &S {
        &self.epsilon
    }
}

#[cfg(feature = "serde")]
crate::bounds::checked_deserialize!(EpsilonProportional, EpsilonProportionalRaw { epsilon });

impl<S: Schedule> Policy for EpsilonProportional<S> {
    type Error = Error;

    fn choose<R: Rng + ?Sized>(&self, values: &[f64], step: u64, rng: &mut R) -> Result<ActionId> {
        check_values(values)?;
        let eps = probability(&self.epsilon, step)?;
        if !(eps > 0.0 && rng.random::<f64>() < eps) {
            return Ok(ActionId::new(argmax(values)));
        }
        let mut scale = 1.0;
        let mut total: f64 = values.iter().map(|v| v.max(0.0)).sum();
        if total == f64::INFINITY {
            // Values near f64::MAX overflow their sum: weigh them relative to the largest,
            // which keeps the proportions (only then, so that ordinary values keep their bits).
            scale = values.iter().copied().fold(0.0, f64::max);
            total = values.iter().map(|v| v.max(0.0) / scale).sum();
        }
        if total <= 0.0 {
            return Ok(ActionId::new(super::uniform_index(rng, values.len())));
        }
        let mut u = rng.random::<f64>() * total;
        for (a, v) in values.iter().enumerate() {
            let w = v.max(0.0) / scale;
            if u < w {
                return Ok(ActionId::new(a));
            }
            u -= w;
        }
        // Rounding can leave u a hair above the last weight: the last positive action.
        let last = values.iter().rposition(|v| *v > 0.0).unwrap_or(0);
        Ok(ActionId::new(last))
    }
}
