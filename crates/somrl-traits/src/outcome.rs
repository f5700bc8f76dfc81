//! One outcome of an action in an explicit model.

use crate::StateId;

/// One outcome of an action: the next state, its probability, the reward of reaching it, and
/// whether it ends the episode. A row of Gymnasium's `env.P[s][a]` (`(probability, next,
/// reward, terminated)`), of qlearn's `FiniteMdp` and of vsam's `ExplicitModel`.
///
/// ```
/// use somrl_traits::{Outcome, StateId};
/// let o = Outcome::new(StateId::new(1), 1.0, -1.0, true);
/// assert_eq!((o.next, o.probability, o.reward, o.terminal), (StateId::new(1), 1.0, -1.0, true));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Outcome {
    /// The next state.
    pub next: StateId,
    /// Its probability.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    pub probability: f64,
    /// The (mean) reward of this outcome.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    pub reward: f64,
    /// Whether the next state is terminal.
    pub terminal: bool,
}

impl Outcome {
    /// An outcome: `next` reached with `probability`, giving `reward`, `terminal` or not. Nothing
    /// is checked here: the model given it checks it.
    ///
    /// ```
    /// use somrl_traits::{Outcome, StateId};
    /// let o = Outcome::new(StateId::new(3), 0.5, 0.0, false);
    /// assert_eq!(o.probability, 0.5);
    /// ```
    pub const fn new(next: StateId, probability: f64, reward: f64, terminal: bool) -> Self {
        Self {
            next,
            probability,
            reward,
            terminal,
        }
    }
}
