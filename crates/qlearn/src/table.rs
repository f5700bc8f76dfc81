//! The Q-table: Q(s, a) for every state and action, dense, optionally growing.

use crate::QTableBuilder;
use crate::error::{Error, Result};
use somrl_traits::{ActionId, ActionValues, StateId, param};

/// Q(s, a) for `n_states x n_actions` pairs, stored state by state.
///
/// Every entry starts at the table's initial value: 0.5 in the NXT study; a value above every
/// return gives optimistic initialization. States can be added while learning
/// ([`add_state`](QTable::add_state), [`ensure_states`](QTable::ensure_states)), for a state space
/// discovered on the way as in Ko et al.
///
/// ```
/// use qlearn::QTable;
/// use somrl_traits::{ActionId, ActionValues, StateId};
///
/// let mut q = QTable::new(36, 3, 0.5)?; // the NXT study's table
/// q.set(StateId::new(4), ActionId::new(2), 0.9)?;
/// assert_eq!(q.greedy(&StateId::new(4))?, ActionId::new(2));
/// assert_eq!(q.greedy(&StateId::new(5))?, ActionId::new(0)); // all 0.5: the lowest index
/// let s = q.add_state();
/// assert_eq!((s.index(), q.n_states()), (36, 37));
/// assert!(q.get(StateId::new(99), ActionId::new(0)).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "QTableParams"))]
pub struct QTable {
    n_actions: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    initial: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    values: Vec<f64>,
    /// `values.len() / n_actions`, kept so that the checks of every step need no division.
    #[cfg_attr(feature = "serde", serde(skip))]
    n_states: usize,
}

/// Checks a number of actions: at least 1, at most [`QTable::MAX_ACTIONS`].
pub(crate) fn check_n_actions(n_actions: usize) -> Result<usize> {
    if n_actions == 0 {
        return Err(Error::NoActions);
    }
    Ok(param::at_most(
        "n_actions",
        n_actions,
        QTable::MAX_ACTIONS,
        "at most QTable::MAX_ACTIONS = 1048576 actions",
    )?)
}

impl QTable {
    /// The largest number of actions a table takes: 2^20. Every state costs a row of that many
    /// values (growing by one state, choosing an action), so a bound keeps those costs bounded;
    /// a tabular learner with more discrete actions than this would not learn anything in any
    /// case.
    pub const MAX_ACTIONS: usize = 1 << 20;

    /// A table built by named parts: the number of actions, the initial value, the number of
    /// states or the values (see [`QTableBuilder`]).
    ///
    /// ```
    /// use qlearn::QTable;
    /// let q = QTable::builder().n_states(36).n_actions(3).initial_value(0.5).build()?;
    /// assert_eq!(q.values().len(), 108);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn builder() -> QTableBuilder {
        QTableBuilder::default()
    }

    /// A table of `n_states` states (0 for a table that grows) and `n_actions` actions (at
    /// least 1), every entry `initial` (finite). A thin wrapper over [`QTable::builder`], which
    /// names the parts.
    ///
    /// # Errors
    ///
    /// [`Error::NoActions`] for 0 actions, [`Error::InvalidParameter`] for more than
    /// [`MAX_ACTIONS`](QTable::MAX_ACTIONS), [`Error::NonFinite`] for a NaN or infinite
    /// `initial`, [`Error::TooManyStates`] when `n_states x n_actions` values overflow `usize` or
    /// cannot be allocated.
    pub fn new(n_states: usize, n_actions: usize, initial: f64) -> Result<Self> {
        Self::builder()
            .n_states(n_states)
            .n_actions(n_actions)
            .initial_value(initial)
            .build()
    }

    /// A table with the given values (state by state; finite; a whole number of rows). A thin
    /// wrapper over [`QTable::builder`]: `QTable::builder().n_actions(n).initial_value(initial)
    /// .values(values).build()` says which argument is which.
    ///
    /// # Errors
    ///
    /// The errors of [`new`](QTable::new) for `n_actions` and `initial`,
    /// [`Error::ShapeMismatch`] when the number of values is not a multiple of `n_actions`,
    /// [`Error::NonFinite`] for a NaN or infinite value.
    pub fn from_values(n_actions: usize, initial: f64, values: Vec<f64>) -> Result<Self> {
        Self::builder()
            .n_actions(n_actions)
            .initial_value(initial)
            .values(values)
            .build()
    }

    /// A table of checked parts, every entry `initial`.
    pub(crate) fn filled(n_states: usize, n_actions: usize, initial: f64) -> Result<Self> {
        let len = n_states
            .checked_mul(n_actions)
            .ok_or(Error::TooManyStates)?;
        Ok(Self {
            n_actions,
            initial,
            values: somrl_traits::__private::try_filled(len, initial)
                .ok_or(Error::TooManyStates)?,
            n_states,
        })
    }

    /// A table of checked parts: `n_actions` in range, `values` finite and a whole number of
    /// rows.
    pub(crate) fn from_checked_values(n_actions: usize, initial: f64, values: Vec<f64>) -> Self {
        Self {
            n_actions,
            initial,
            n_states: values.len() / n_actions,
            values,
        }
    }

    /// The number of states.
    #[inline]
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// The number of actions.
    #[inline]
    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    /// The value new entries start with.
    pub fn initial(&self) -> f64 {
        self.initial
    }

    /// A copy, or [`Error::TooManyStates`] when the memory for it cannot be had (`clone` would
    /// abort): for rules that keep copies of the agent's table.
    pub(crate) fn try_clone(&self) -> Result<Self> {
        let mut values = Vec::new();
        values
            .try_reserve_exact(self.values.len())
            .map_err(|_| Error::TooManyStates)?;
        values.extend_from_slice(&self.values);
        Ok(Self { values, ..*self })
    }

    /// Every value, state by state.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Every value, writable: for rules that update many entries a step (eligibility traces),
    /// which keep the values finite themselves.
    pub(crate) fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Appends a state whose entries are the initial value, and returns it.
    pub fn add_state(&mut self) -> StateId {
        let s = self.n_states();
        self.values
            .extend(std::iter::repeat_n(self.initial, self.n_actions));
        self.n_states += 1;
        StateId::new(s)
    }

    /// Grows the table to at least `n_states` states (new entries at the initial value).
    ///
    /// # Errors
    ///
    /// [`Error::TooManyStates`] when `n_states x n_actions` values overflow `usize` or cannot be
    /// allocated; the table is then left as it was.
    pub fn ensure_states(&mut self, n_states: usize) -> Result<()> {
        if n_states <= self.n_states() {
            return Ok(());
        }
        let len = pairs(n_states, self.n_actions)?;
        reserve_to(&mut self.values, len)?;
        self.values.resize(len, self.initial);
        self.n_states = n_states;
        Ok(())
    }

    /// Reserves the memory of `n_states` states without growing the table, so that
    /// [`ensure_states`](Self::ensure_states) to at most `n_states` cannot fail afterwards.
    pub(crate) fn reserve_states(&mut self, n_states: usize) -> Result<()> {
        reserve_to(&mut self.values, pairs(n_states, self.n_actions)?)
    }

    #[inline]
    pub(crate) fn check_state(&self, s: StateId) -> Result<()> {
        if s.index() < self.n_states() {
            Ok(())
        } else {
            Err(Error::StateOutOfRange {
                state: s.index(),
                n_states: self.n_states(),
            })
        }
    }

    #[inline]
    pub(crate) fn check_action(&self, a: ActionId) -> Result<()> {
        if a.index() < self.n_actions {
            Ok(())
        } else {
            Err(Error::ActionOutOfRange {
                action: a.index(),
                n_actions: self.n_actions,
            })
        }
    }

    /// Q(s, a).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state or action beyond the
    /// table.
    #[inline]
    pub fn get(&self, s: StateId, a: ActionId) -> Result<f64> {
        self.check_state(s)?;
        self.check_action(a)?;
        Ok(self.values[s.index() * self.n_actions + a.index()])
    }

    /// Sets Q(s, a) to a finite `value`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state or action beyond the
    /// table, [`Error::NonFinite`] for a NaN or infinite value (the table is then unchanged).
    pub fn set(&mut self, s: StateId, a: ActionId, value: f64) -> Result<()> {
        self.check_state(s)?;
        self.check_action(a)?;
        self.values[s.index() * self.n_actions + a.index()] =
            param::finite_value("Q-value", value)?;
        Ok(())
    }

    /// The values of every action in state `s`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a state beyond the table.
    #[inline]
    pub fn row(&self, s: StateId) -> Result<&[f64]> {
        self.check_state(s)?;
        let n = self.n_actions;
        Ok(&self.values[s.index() * n..(s.index() + 1) * n])
    }

    /// The values of `s`, for the update rules (checked by the caller).
    #[inline]
    pub(crate) fn row_unchecked(&self, s: usize) -> &[f64] {
        &self.values[s * self.n_actions..(s + 1) * self.n_actions]
    }

    #[inline]
    pub(crate) fn entry_mut(&mut self, s: usize, a: usize) -> &mut f64 {
        &mut self.values[s * self.n_actions + a]
    }

    /// max_a Q(s, a).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a state beyond the table.
    pub fn max_value(&self, s: StateId) -> Result<f64> {
        Ok(max_of(self.row(s)?))
    }

    /// The greedy action of every state (ties: the lowest index).
    pub fn greedy_policy(&self) -> Vec<ActionId> {
        (0..self.n_states())
            .map(|s| ActionId::new(argmax(self.row_unchecked(s))))
            .collect()
    }

    /// The largest |Q(s, a) - other(s, a)| over all entries (same shapes), for convergence checks.
    /// Entries of opposite signs near f64::MAX differ by more than `f64` holds: the difference
    /// is then `f64::INFINITY`, which is still larger than every tolerance.
    ///
    /// # Errors
    ///
    /// [`Error::ShapeMismatch`] when the tables differ in shape.
    pub fn max_abs_diff(&self, other: &QTable) -> Result<f64> {
        if self.n_actions != other.n_actions || self.values.len() != other.values.len() {
            return Err(Error::ShapeMismatch("the tables have different shapes"));
        }
        Ok(self
            .values
            .iter()
            .zip(&other.values)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max))
    }
}

/// The largest value. The values of a table are finite, so a plain comparison does, without the
/// NaN handling of `f64::max` (branchy code on every element).
///
/// A row of four, the actions of every grid world, is taken apart first, without the loop's
/// set-up that a short row of unknown length otherwise pays (a dozen instructions, each step of
/// the Q-learning benchmark): the same answer to the bit (the first of equal values kept, NaN
/// skipped), tested against the running maximum below.
#[inline]
pub(crate) fn max_of(row: &[f64]) -> f64 {
    let later = |m: f64, v: &f64| if *v > m { *v } else { m };
    if let [a, b, c, d] = row {
        // Each half's leftmost largest (NaN skipped, -inf if none), then the leftmost of the two:
        // the running maximum's answer, in a tree two comparisons deep instead of four.
        let left = later(later(f64::NEG_INFINITY, a), b);
        let right = later(later(f64::NEG_INFINITY, c), d);
        return later(left, &right);
    }
    row.iter().fold(f64::NEG_INFINITY, later)
}

/// The index of the largest value; ties go to the lowest index.
#[inline]
pub(crate) fn argmax(row: &[f64]) -> usize {
    let mut best = 0;
    for (i, v) in row.iter().enumerate().skip(1) {
        if *v > row[best] {
            best = i;
        }
    }
    best
}

/// The number of pairs (s, a) of `n_states` states and `n_actions` actions: the length of a
/// table's values, or of a rule's statistics kept per pair.
///
/// # Errors
///
/// [`Error::TooManyStates`] when it overflows `usize`.
#[inline]
pub(crate) fn pairs(n_states: usize, n_actions: usize) -> Result<usize> {
    n_states.checked_mul(n_actions).ok_or(Error::TooManyStates)
}

/// Reserves the memory for `v` to hold `len` elements (nothing when it holds as many), so that
/// growing several vectors together can reserve all of them before it grows any.
///
/// # Errors
///
/// [`Error::TooManyStates`] when the memory cannot be had; `v` is then unchanged.
#[inline]
pub(crate) fn reserve_to<T>(v: &mut Vec<T>, len: usize) -> Result<()> {
    v.try_reserve_exact(len.saturating_sub(v.len()))
        .map_err(|_| Error::TooManyStates)
}

impl ActionValues for QTable {
    type Error = Error;

    fn n_actions(&self) -> usize {
        self.n_actions
    }

    fn value(&self, state: &StateId, action: ActionId) -> Result<f64> {
        self.get(*state, action)
    }

    fn values_into(&self, state: &StateId, out: &mut [f64]) -> Result<()> {
        let row = self.row(*state)?;
        let n = row.len().min(out.len());
        out[..n].copy_from_slice(&row[..n]);
        Ok(())
    }

    /// The action of highest value (ties: the lowest index).
    fn greedy(&self, state: &StateId) -> Result<ActionId> {
        Ok(ActionId::new(argmax(self.row(*state)?)))
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct QTableParams {
    n_actions: usize,
    #[serde(with = "somrl_traits::serde_float::value")]
    initial: f64,
    #[serde(with = "somrl_traits::serde_float::vec")]
    values: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<QTableParams> for QTable {
    type Error = Error;
    fn try_from(p: QTableParams) -> Result<Self> {
        QTable::from_values(p.n_actions, p.initial, p.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_of_is_the_running_maximum_to_the_bit() {
        use rand::{RngExt, SeedableRng, rngs::StdRng};
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e4 + 0.5,
            -1e4,
            5e-324,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let running = |row: &[f64]| {
            let mut m = f64::NEG_INFINITY;
            for v in row {
                if *v > m {
                    m = *v;
                }
            }
            m
        };
        let mut rng = StdRng::seed_from_u64(0);
        for len in 0..=9 {
            for _ in 0..2_000 {
                let row: Vec<f64> = (0..len)
                    .map(|_| values[rng.random_range(0..values.len())])
                    .collect();
                assert_eq!(max_of(&row).to_bits(), running(&row).to_bits(), "{row:?}");
            }
        }
    }

    #[test]
    fn the_state_count_follows_every_way_of_growing() {
        let mut q = QTable::new(2, 3, 0.5).unwrap();
        assert_eq!(q.n_states(), 2);
        q.add_state();
        q.ensure_states(5).unwrap();
        q.ensure_states(4).unwrap();
        assert_eq!((q.n_states(), q.values().len()), (5, 15));
        assert!(matches!(
            q.ensure_states(usize::MAX / 2),
            Err(Error::TooManyStates)
        ));
        assert_eq!(
            q.n_states(),
            5,
            "a size that overflows leaves the table as it is"
        );
        assert!(q.row(StateId::new(5)).is_err());
        let t = QTable::from_values(3, 0.0, vec![1.0; 12]).unwrap();
        assert_eq!(t.n_states(), 4);
    }
}
