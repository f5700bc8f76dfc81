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
        move_toward(q, t, target(q, t, next_action, gamma)?, alpha)
    }
}

/// Q(s', a') with a' the next action, or `None` after a terminal step (no future): SARSA's
/// bootstrap, shared with the rules of [`traces`](crate::traces).
///
/// # Errors
///
/// [`Error::NotStarted`] without a next action after a non-terminal step,
/// [`Error::ActionOutOfRange`] for a next action beyond the table.
#[inline]
pub(crate) fn next_value(
    q: &QTable,
    t: &Transition,
    next_action: Option<ActionId>,
) -> Result<Option<f64>> {
    if t.terminated {
        return Ok(None);
    }
    let a2 = next_action.ok_or(Error::NotStarted)?;
    q.check_action(a2)?;
    Ok(Some(q.row_unchecked(t.next_state.index())[a2.index()]))
}

/// SARSA's target: r + gamma Q(s', a'), or r after a terminal step.
///
/// # Errors
///
/// Those of [`next_value`].
#[inline]
pub(crate) fn target(
    q: &QTable,
    t: &Transition,
    next_action: Option<ActionId>,
    gamma: f64,
) -> Result<f64> {
    Ok(match next_value(q, t, next_action)? {
        None => t.reward,
        Some(v) => t.reward + gamma * v,
    })
}
