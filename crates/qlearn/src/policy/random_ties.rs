use super::{EpsilonGreedy, check_values, probability, uniform_index};
use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, AnySchedule, Policy, Schedule};

/// Epsilon-greedy with ties among the best actions broken uniformly at random: with probability
/// eps(t) a uniformly random action, otherwise one of the actions of highest value, each as
/// likely. Sutton and Barto's choice in their Dyna maze (Example 8.1: "when selecting greedily
/// among actions, ties were broken randomly"): with a table of zeros and [`EpsilonGreedy`]'s
/// lowest-index rule the agent would keep trying the same action in every new state.
///
/// Draws: one uniform to decide (none when eps is 0 or 1), then one index, either among all
/// actions or among the tied best (none when one action is best).
///
/// ```
/// use qlearn::EpsilonGreedyRandomTies;
/// use somrl_traits::{Constant, Policy};
/// let p = EpsilonGreedyRandomTies::new(Constant::new(0.0)?)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let picks: Vec<usize> = (0..200).map(|_| p.choose(&[1.0, 0.0, 1.0], 0, &mut rng).unwrap().index()).collect();
/// assert!(picks.contains(&0) && picks.contains(&2) && !picks.contains(&1));
/// assert!(EpsilonGreedyRandomTies::new(Constant::new(1.5)?).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        transparent,
        bound(
            serialize = "S: serde::Serialize",
            deserialize = "S: Schedule + serde::Deserialize<'de>"
        )
    )
)]
pub struct EpsilonGreedyRandomTies<S = AnySchedule>(
    /// The same epsilon, checked the same way (and saved the same way, validated on load).
    EpsilonGreedy<S>,
);

impl<S: Schedule> EpsilonGreedyRandomTies<S> {
    /// Epsilon-greedy with random ties and `epsilon(t)`, every value of which must be in [0, 1]
    /// (checked here with [`Schedule::bounds`]; a schedule without bounds at every step).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `epsilon` when the schedule's bounds leave [0, 1].
    pub fn new(epsilon: S) -> Result<Self> {
        EpsilonGreedy::new(epsilon).map(Self)
    }

    /// The schedule epsilon(t).
    pub fn epsilon(&self) -> &S {
        self.0.epsilon()
    }
}

impl<S: Schedule> Policy for EpsilonGreedyRandomTies<S> {
    type Error = Error;

    fn choose<R: Rng + ?Sized>(&self, values: &[f64], step: u64, rng: &mut R) -> Result<ActionId> {
        check_values(values)?;
        let eps = probability(self.epsilon(), step)?;
        if eps >= 1.0 || (eps > 0.0 && rng.random::<f64>() < eps) {
            return Ok(ActionId::new(uniform_index(rng, values.len())));
        }
        let best = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let ties = values.iter().filter(|v| **v == best).count();
        let pick = if ties > 1 {
            uniform_index(rng, ties)
        } else {
            0
        };
        // The pick-th action of value `best` (there are `ties` of them).
        let a = values
            .iter()
            .enumerate()
            .filter(|(_, v)| **v == best)
            .nth(pick)
            .map_or(0, |(i, _)| i);
        Ok(ActionId::new(a))
    }
}
