use super::{UpdateRule, move_toward};
use crate::QTable;
use crate::error::{Error, Result};
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// SARSA: the target is r + gamma Q(s', a') with a' the action the agent takes next (on-policy),
/// or r after a terminal step.
///
/// Without a next action after a non-terminal step, [`update`](UpdateRule::update) returns
/// [`Error::NotStarted`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sarsa;

impl UpdateRule for Sarsa {
    fn needs_next_action(&self) -> bool {
        true
    }

    #[inline]
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        _step: u64,
        _rng: &mut R,
    ) -> Result<f64> {
        let target = if t.terminated {
            t.reward
        } else {
            let a2 = next_action.ok_or(Error::NotStarted)?;
            q.check_action(a2)?;
            t.reward + gamma * q.row_unchecked(t.next_state.index())[a2.index()]
        };
        move_toward(q, t, target, alpha)
    }
}
