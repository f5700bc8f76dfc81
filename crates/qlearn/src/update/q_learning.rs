use super::{UpdateRule, check_update, move_toward};
use crate::QTable;
use crate::error::Result;
use crate::table::max_of;
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// How the Q-learning update is written; the two papers write the same rule two ways, which
/// round differently in the last bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum QLearningForm {
    /// VSAM eq. 6: Q(s, a) <- Q(s, a) + alpha (r + gamma max_b Q(s', b) - Q(s, a)).
    #[default]
    Incremental,
    /// The NXT study: Q(s, a) <- (1 - alpha) Q(s, a) + alpha (r + gamma max_b Q(s', b)).
    Convex,
}

/// Q-learning (Watkins): the target is r + gamma max_b Q(s', b), or r after a terminal step.
///
/// ```
/// use qlearn::{QLearning, QLearningForm};
/// let vsam = QLearning::default();
/// let nxt = QLearning::new(QLearningForm::Convex);
/// assert_ne!(vsam, nxt);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct QLearning {
    /// How the update is written.
    pub form: QLearningForm,
}

impl QLearning {
    /// Q-learning written in `form`.
    pub fn new(form: QLearningForm) -> Self {
        Self { form }
    }
}

impl UpdateRule for QLearning {
    #[inline(always)]
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        _step: u64,
        _rng: &mut R,
    ) -> Result<f64> {
        let target = target(q, t, gamma);
        Ok(match self.form {
            QLearningForm::Incremental => move_toward(q, t, target, alpha)?,
            QLearningForm::Convex => {
                let e = q.entry_mut(t.state.index(), t.action.index());
                let td = target - *e;
                let new = (1.0 - alpha) * *e + alpha * target;
                check_update(target, td, new)?;
                *e = new;
                td
            }
        })
    }
}

/// Q-learning's target: r + gamma max_b Q(s', b), or r after a terminal step; shared with
/// Watkins's Q(lambda).
#[inline(always)]
pub(crate) fn target(q: &QTable, t: &Transition, gamma: f64) -> f64 {
    if t.terminated {
        t.reward
    } else {
        t.reward + gamma * max_of(q.row_unchecked(t.next_state.index()))
    }
}
