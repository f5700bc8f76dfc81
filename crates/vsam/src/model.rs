//! Transition models: what happens after an action, as probabilities.

use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::param;
use somrl_traits::{ActionId, StateId};

/// One outcome of an action: the next state, its probability, the mean reward of reaching it,
/// and whether it ends the episode (checked when a model is given it, by [`ExplicitModel::set`]).
///
/// ```
/// use somrl_traits::StateId;
/// let o = vsam::Outcome::new(StateId::new(1), 1.0, -1.0, true);
/// assert_eq!((o.probability, o.terminal), (1.0, true));
/// ```
pub use somrl_traits::Outcome;

/// A model of an environment's dynamics over discrete states and actions: for each known
/// (state, action), the distribution of outcomes.
///
/// Implemented by [`StateActionMap`](crate::StateActionMap) (the maximum-likelihood model of what
/// was recorded: p_ij(a) = n(i, a, j) / n(i, a)) and [`ExplicitModel`] (given probabilities).
pub trait TransitionModel {
    /// The number of states.
    fn n_states(&self) -> usize;
    /// The number of actions.
    fn n_actions(&self) -> usize;
    /// The outcomes of `action` in `state`; empty for a pair the model knows nothing of, and
    /// for a state or an action out of range (never another pair's outcomes).
    ///
    /// Implementers: the next states must be below [`n_states`](TransitionModel::n_states), the
    /// probabilities in [0, 1] summing to 1 and the rewards finite; the planners check this and
    /// return an error for a model that breaks it.
    fn outcomes(&self, state: StateId, action: ActionId) -> &[Outcome];

    /// Whether the model knows anything of (state, action); `false` out of range.
    fn is_known(&self, state: StateId, action: ActionId) -> bool {
        !self.outcomes(state, action).is_empty()
    }

    /// The state's reward slot, if the model keeps one per state: the VSAM paper's node reward
    /// (Table 1's last column), "the immediate reward in s'" of its Q-learning algorithm. `None`
    /// (the default) for a model whose rewards belong to transitions only, or for a state never
    /// reached.
    fn reward_slot(&self, state: StateId) -> Option<f64> {
        let _ = state;
        None
    }

    /// Draws an outcome of `action` in `state` from `rng`, or `None` for an unknown pair (or
    /// one out of range).
    fn sample<R: Rng + ?Sized>(
        &self,
        state: StateId,
        action: ActionId,
        rng: &mut R,
    ) -> Option<Outcome> {
        let outs = self.outcomes(state, action);
        if outs.is_empty() {
            return None;
        }
        let mut u = rng.random::<f64>();
        for o in outs {
            if u < o.probability {
                return Some(*o);
            }
            u -= o.probability;
        }
        outs.last().copied()
    }
}

/// The index of (state, action) in a dense `n_states x n_actions` layout, or `None` out of
/// range: every lookup of the crate goes through it, so that an action >= n_actions never reads
/// the next state's row.
#[inline]
pub(crate) fn pair_index(
    n_states: usize,
    n_actions: usize,
    s: StateId,
    a: ActionId,
) -> Option<usize> {
    (s.index() < n_states && a.index() < n_actions).then(|| s.index() * n_actions + a.index())
}

/// The number of (state, action) pairs of a model, checked: at least 1 and no overflow (a
/// user's model may claim any sizes).
pub(crate) fn n_pairs<M: TransitionModel + ?Sized>(m: &M) -> Result<usize> {
    checked_pairs(m.n_states(), m.n_actions())
}

/// `n_states x n_actions`, at least 1, without overflow.
pub(crate) fn checked_pairs(n_states: usize, n_actions: usize) -> Result<usize> {
    n_states
        .checked_mul(n_actions)
        .filter(|n| *n > 0)
        .ok_or(Error::EmptyModel {
            n_states,
            n_actions,
        })
}

/// Checks that a pair is within a model.
pub(crate) fn check_pair<M: TransitionModel + ?Sized>(
    m: &M,
    s: StateId,
    a: ActionId,
) -> Result<()> {
    if s.index() >= m.n_states() {
        return Err(Error::StateOutOfRange {
            state: s.index(),
            n_states: m.n_states(),
        });
    }
    if a.index() >= m.n_actions() {
        return Err(Error::ActionOutOfRange {
            action: a.index(),
            n_actions: m.n_actions(),
        });
    }
    Ok(())
}

/// A model given by its probabilities and rewards, to solve a known MDP exactly.
///
/// ```
/// use vsam::{ExplicitModel, Outcome, TransitionModel};
/// use somrl_traits::{ActionId, StateId};
/// let mut m = ExplicitModel::new(2, 1)?;
/// let (s0, s1, a) = (StateId::new(0), StateId::new(1), ActionId::new(0));
/// m.set(s0, a, vec![
///     Outcome::new(s1, 0.25, 1.0, true),
///     Outcome::new(s0, 0.75, 0.0, false),
/// ])?;
/// assert_eq!(m.outcomes(s0, a).len(), 2);
/// let bad = vec![Outcome::new(s1, 0.5, 0.0, false)];
/// assert!(m.set(s1, a, bad).is_err()); // sums to 0.5
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ExplicitModelParams"))]
pub struct ExplicitModel {
    n_states: usize,
    n_actions: usize,
    outcomes: Vec<Vec<Outcome>>,
}

impl ExplicitModel {
    /// A model of `n_states x n_actions` (both >= 1) that knows no pair yet; it takes 24 bytes
    /// per pair.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] when a size is 0, their product overflows `usize`, or the memory
    /// cannot be reserved.
    pub fn new(n_states: usize, n_actions: usize) -> Result<Self> {
        let n = checked_pairs(n_states, n_actions)?;
        Ok(Self {
            n_states,
            n_actions,
            outcomes: somrl_traits::__private::try_filled(n, Vec::new()).ok_or(
                Error::EmptyModel {
                    n_states,
                    n_actions,
                },
            )?,
        })
    }

    /// Sets the outcomes of (state, action): next states in range, probabilities in [0, 1]
    /// summing to 1 (within 1e-9), finite rewards.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for the pair or a next state out
    /// of range, [`Error::NonFinite`] for a NaN or infinite reward,
    /// [`Error::InvalidParameter`] for a probability outside [0, 1] (NaN included),
    /// [`Error::ProbabilitiesDoNotSumToOne`] (an empty list included); the model is then unchanged.
    pub fn set(&mut self, state: StateId, action: ActionId, outcomes: Vec<Outcome>) -> Result<()> {
        check_pair(self, state, action)?;
        check_outcomes(self.n_states, state, action, &outcomes)?;
        self.outcomes[state.index() * self.n_actions + action.index()] = outcomes;
        Ok(())
    }
}

/// Checks an outcome's probability: in [0, 1] (NaN excluded).
pub(crate) fn probability(p: f64) -> Result<f64> {
    Ok(param::check(
        "probability",
        p,
        (0.0..=1.0).contains(&p),
        "a probability in [0, 1]",
    )?)
}

/// Checks the outcomes of one pair of a model of `n_states` states (see [`ExplicitModel::set`]).
pub(crate) fn check_outcomes(
    n_states: usize,
    state: StateId,
    action: ActionId,
    outcomes: &[Outcome],
) -> Result<()> {
    let mut sum = 0.0;
    for o in outcomes {
        if o.next.index() >= n_states {
            return Err(Error::StateOutOfRange {
                state: o.next.index(),
                n_states,
            });
        }
        param::finite_value("reward", o.reward)?;
        sum += probability(o.probability)?;
    }
    if (sum - 1.0).abs() > 1e-9 {
        return Err(Error::ProbabilitiesDoNotSumToOne {
            state: state.index(),
            action: action.index(),
            sum,
        });
    }
    Ok(())
}

impl TransitionModel for ExplicitModel {
    fn n_states(&self) -> usize {
        self.n_states
    }
    fn n_actions(&self) -> usize {
        self.n_actions
    }
    fn outcomes(&self, state: StateId, action: ActionId) -> &[Outcome] {
        pair_index(self.n_states, self.n_actions, state, action)
            .map_or(&[], |p| self.outcomes[p].as_slice())
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ExplicitModelParams {
    n_states: usize,
    n_actions: usize,
    outcomes: Vec<Vec<Outcome>>,
}

#[cfg(feature = "serde")]
impl TryFrom<ExplicitModelParams> for ExplicitModel {
    type Error = Error;
    /// Validates the sizes against the lists the file holds before anything is allocated, then
    /// every pair as [`ExplicitModel::set`] does, and keeps the lists it read.
    fn try_from(p: ExplicitModelParams) -> Result<Self> {
        let n = checked_pairs(p.n_states, p.n_actions)?;
        crate::map::check_length("`outcomes`", p.outcomes.len(), n, || {
            format!(
                "one list per (state, action): {} x {} = {n}",
                p.n_states, p.n_actions
            )
        })?;
        for (i, outs) in p.outcomes.iter().enumerate() {
            // An empty list is a pair the model does not know.
            if !outs.is_empty() {
                let (s, a) = (i / p.n_actions, i % p.n_actions);
                check_outcomes(p.n_states, StateId::new(s), ActionId::new(a), outs)?;
            }
        }
        Ok(Self {
            n_states: p.n_states,
            n_actions: p.n_actions,
            outcomes: p.outcomes,
        })
    }
}
