//! Choosing an action from action values.

use crate::ActionId;
use rand::Rng;

/// Chooses an action from the values of the actions available in the current state.
///
/// The values are a slice (one per action, as [`ActionValues::values_into`] writes them), so a
/// policy works the same on a Q-table row and on a generalizer's output. `step` is the global
/// learning step, for policies whose exploration follows a [`Schedule`] (the NXT study's
/// epsilon = lr / 4). Implemented by qlearn's greedy, epsilon-greedy, NXT and softmax policies.
///
/// [`ActionValues::values_into`]: crate::ActionValues::values_into
/// [`Schedule`]: crate::Schedule
///
/// # Example
///
/// A policy that always picks the last action:
///
/// ```
/// use somrl_traits::{ActionId, Error, Policy, Rng};
///
/// struct Last;
/// impl Policy for Last {
///     type Error = Error;
///     fn choose<R: Rng + ?Sized>(&self, values: &[f64], _step: u64, _rng: &mut R)
///         -> Result<ActionId, Error> {
///         values.len().checked_sub(1).map(ActionId::new).ok_or(Error::NoActions)
///     }
/// }
///
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// assert_eq!(Last.choose(&[0.1, 0.2, 0.3], 0, &mut rng).unwrap(), ActionId::new(2));
/// assert_eq!(Last.choose(&[], 0, &mut rng), Err(Error::NoActions));
/// ```
pub trait Policy {
    /// What goes wrong: zero actions, a NaN value.
    type Error: std::error::Error;

    /// Chooses one of `0..values.len()` at learning step `step`, drawing from `rng` if the
    /// policy is random.
    ///
    /// # Errors
    ///
    /// `Self::Error` when `values` is empty or holds a value the policy cannot rank (NaN, and
    /// for some policies infinite values).
    fn choose<R: Rng + ?Sized>(
        &self,
        values: &[f64],
        step: u64,
        rng: &mut R,
    ) -> Result<ActionId, Self::Error>;
}
