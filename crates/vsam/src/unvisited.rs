//! How pairs the model knows nothing of are valued by the planners.

use crate::error::Result;
use somrl_traits::param;

/// How a planner values (state, action) pairs that were never recorded.
///
/// - [`Unvisited::Pessimistic`] (the default): planned as [`Unvisited::Ignore`], then every
///   unrecorded pair of the returned table is set below the least value a recorded pair can
///   have, so that the obvious code, plan then `table.greedy(&s)`, picks a recorded action in
///   every state that has one. The recorded pairs' values are those of `Ignore`, bit for bit.
/// - [`Unvisited::Ignore`]: they keep Q = 0 in the result, are never backed up, and take no part
///   in the max over a state's actions; a state with no known action is worth 0, like a terminal
///   state. Beware: where the recorded actions are worth less than 0 (a robot whose every tried
///   move touched a wall), `table.greedy(&s)` then picks an action never tried; use
///   [`RecordedGreedy`](crate::RecordedGreedy), which only looks at recorded actions.
/// - [`Unvisited::Fixed`]: their Q is fixed at the value given and they do take part in the
///   max: a low value is pessimistic (avoid the unknown), a high one optimistic (seek it out,
///   the basis of R-max-style exploration).
///
/// Why `Pessimistic` is the default: after offline planning the table is read by a greedy
/// policy, and an action the model knows nothing of must not beat the recorded ones only
/// because its placeholder 0 is above their (negative) values. The VSAM paper's robot, greedy on
/// an `Ignore` table, touched the wall 499 times per 1,000 steps against 242 for a random one.
///
/// The value written is `2 lb - 1` with `lb = min(r_min, 0) / (1 - gamma)`, `r_min` the least
/// reward the planner can draw from the model: every recorded value is at least `lb` (a
/// discounted sum of rewards of at least `r_min`, with unrecorded and terminal futures worth 0),
/// and `2 lb - 1` is below `lb` by `1 + |lb|`, far more than rounding can move a value.
///
/// ```
/// use somrl_traits::{ActionId, ActionValues, Transition, StateId};
/// use vsam::{StateActionMap, Unvisited, ValueIteration};
/// // State 0: action 0 was recorded and touched the wall (-1); action 1 was never tried.
/// let mut map = StateActionMap::new(1, 2)?;
/// map.record(&Transition::new(StateId::new(0), ActionId::new(0), -1.0, StateId::new(0), true))?;
/// let planner = ValueIteration::builder().gamma(0.5).build()?; // Unvisited::Pessimistic
/// let table = planner.run(&map)?.0;
/// // r_min = -1, lb = -1 / (1 - 0.5) = -2: the untried action gets 2 lb - 1 = -5.
/// assert_eq!(table.values(), &[-1.0, -5.0]);
/// assert_eq!(table.greedy(&StateId::new(0))?, ActionId::new(0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Unvisited {
    /// Planned as [`Unvisited::Ignore`]; in the table, Q below every recorded value.
    #[default]
    Pessimistic,
    /// Left out of the max; Q = 0 in the table.
    Ignore,
    /// Q fixed at this (finite) value.
    Fixed(#[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))] f64),
}

impl Unvisited {
    /// Checks the value of `Fixed`.
    pub(crate) fn check(self) -> Result<Self> {
        if let Unvisited::Fixed(v) = self {
            param::finite("unvisited", v)?;
        }
        Ok(self)
    }

    /// The initial Q of a pair.
    pub(crate) fn initial(self, known: bool) -> f64 {
        match (self, known) {
            (Unvisited::Fixed(v), false) => v,
            _ => 0.0,
        }
    }

    /// The state value: the max over the actions that count.
    #[inline]
    pub(crate) fn state_value(self, q: &[f64], known: &[bool]) -> f64 {
        let mut best = f64::NEG_INFINITY;
        for (v, k) in q.iter().zip(known) {
            if *k || matches!(self, Unvisited::Fixed(_)) {
                best = best.max(*v);
            }
        }
        if best == f64::NEG_INFINITY { 0.0 } else { best }
    }

    /// After planning: for `Pessimistic`, writes the value below every recorded one into the
    /// unrecorded pairs of `q` (`lowest_reward` is asked for only then).
    pub(crate) fn finish(
        self,
        q: &mut [f64],
        known: &[bool],
        gamma: f64,
        lowest_reward: impl FnOnce() -> f64,
    ) -> Result<()> {
        if self != Unvisited::Pessimistic {
            return Ok(());
        }
        let lb = lowest_reward().min(0.0) / (1.0 - gamma);
        let value = param::finite_value(
            "the pessimistic value of unrecorded pairs, 2 min(r_min, 0) / (1 - gamma) - 1",
            2.0 * lb - 1.0,
        )?;
        for (v, k) in q.iter_mut().zip(known) {
            if !*k {
                *v = value;
            }
        }
        Ok(())
    }
}
