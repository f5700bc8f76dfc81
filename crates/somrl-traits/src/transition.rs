//! One observed step of experience.

use crate::{ActionId, StateId};

/// One step of experience: in `state`, `action` was taken, `reward` received and `next_state`
/// reached.
///
/// `terminated` says that `next_state` is terminal (no value is bootstrapped from it). A
/// time-limit cut (Gymnasium's *truncated*) is not termination and is not recorded here: the
/// next state still has a value.
///
/// ```
/// use somrl_traits::{ActionId, StateId, Transition};
/// let t = Transition::new(StateId::new(0), ActionId::new(1), -1.0, StateId::new(2), false);
/// assert_eq!(t.next_state.index(), 2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Transition {
    /// The state the action was taken in.
    pub state: StateId,
    /// The action taken.
    pub action: ActionId,
    /// The reward received for it.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    pub reward: f64,
    /// The state it led to.
    pub next_state: StateId,
    /// Whether `next_state` is terminal.
    pub terminated: bool,
}

impl Transition {
    /// Builds a transition from its five parts.
    pub const fn new(
        state: StateId,
        action: ActionId,
        reward: f64,
        next_state: StateId,
        terminated: bool,
    ) -> Self {
        Self {
            state,
            action,
            reward,
            next_state,
            terminated,
        }
    }
}
