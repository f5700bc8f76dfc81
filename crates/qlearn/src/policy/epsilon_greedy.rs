use super::{check_values, probability};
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
/// let p = EpsilonGreedy::new(Constant::new(0.1)?);
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let greedy = (0..1000).filter(|_| p.choose(&[0.0, 1.0], 0, &mut rng).unwrap().index() == 1).count();
/// assert!(greedy > 900); // 0.9 + 0.1 / 2 expected
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EpsilonGreedy<S = AnySchedule> {
    /// eps(t), a probability.
    pub epsilon: S,
}

impl<S> EpsilonGreedy<S> {
    /// Epsilon-greedy with `epsilon(t)`.
    pub fn new(epsilon: S) -> Self {
        Self { epsilon }
    }
}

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
