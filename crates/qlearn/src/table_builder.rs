//! Building a [`QTable`] by named parts, so that the number of states, the number of actions,
//! the initial value and the values cannot be given in the wrong order.

use crate::error::{Error, Result};
use crate::table::{QTable, check_n_actions};
use somrl_traits::param;

/// The parts of a [`QTable`]: the number of actions (required), the initial value (0 unless
/// given), and either a number of states (0 unless given: a table that grows) or the values
/// themselves, state by state. Made by [`QTable::builder`].
///
/// ```
/// use qlearn::QTable;
/// use somrl_traits::{ActionId, StateId};
///
/// // The NXT study's table: 36 states, 3 actions, every Q at 0.5.
/// let nxt = QTable::builder().n_states(36).n_actions(3).initial_value(0.5).build()?;
/// assert_eq!((nxt.n_states(), nxt.n_actions(), nxt.initial()), (36, 3, 0.5));
///
/// // A table of given values: 2 states of 3 actions.
/// let q = QTable::builder().n_actions(3).values(vec![0.0, 5.0, 0.0, 1.0, 0.0, 0.0]).build()?;
/// assert_eq!(q.get(StateId::new(1), ActionId::new(0))?, 1.0);
///
/// // Every part is checked at build().
/// assert!(QTable::builder().n_actions(4).values(vec![0.0; 6]).build().is_err());
/// assert!(QTable::builder().n_states(3).build().is_err()); // no n_actions
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
#[must_use = "a builder does nothing until `build()`"]
pub struct QTableBuilder {
    n_states: Option<usize>,
    n_actions: Option<usize>,
    initial: f64,
    values: Option<Vec<f64>>,
}

impl QTableBuilder {
    /// The number of states (with [`values`](Self::values), it must match them).
    pub fn n_states(mut self, n_states: usize) -> Self {
        self.n_states = Some(n_states);
        self
    }

    /// The number of actions, at least 1 and at most [`QTable::MAX_ACTIONS`]. Required.
    pub fn n_actions(mut self, n_actions: usize) -> Self {
        self.n_actions = Some(n_actions);
        self
    }

    /// The value of every entry of a new state (and of every entry, without
    /// [`values`](Self::values)): 0 unless given; 0.5 in the NXT study.
    pub fn initial_value(mut self, initial: f64) -> Self {
        self.initial = initial;
        self
    }

    /// The values, state by state: a whole number of rows of `n_actions` values.
    pub fn values(mut self, values: Vec<f64>) -> Self {
        self.values = Some(values);
        self
    }

    /// The table.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] without [`n_actions`](Self::n_actions); [`Error::NoActions`] for 0
    /// actions, [`Error::InvalidParameter`] for more than [`QTable::MAX_ACTIONS`];
    /// [`Error::NonFinite`] for a NaN or infinite initial value or value;
    /// [`Error::ShapeMismatch`] when the number of values is not a multiple of the number of
    /// actions, or does not give the number of states asked for; [`Error::TooManyStates`] when
    /// `n_states x n_actions` values overflow `usize` or cannot be allocated.
    pub fn build(self) -> Result<QTable> {
        let n_actions = check_n_actions(
            self.n_actions
                .ok_or(Error::MissingPart { part: "n_actions" })?,
        )?;
        let initial = param::finite_value("initial value", self.initial)?;
        let Some(values) = self.values else {
            return QTable::filled(self.n_states.unwrap_or(0), n_actions, initial);
        };
        if !values.len().is_multiple_of(n_actions) {
            return Err(Error::ShapeMismatch(
                "the number of values is not a multiple of the number of actions",
            ));
        }
        if self.n_states.is_some_and(|n| n != values.len() / n_actions) {
            return Err(Error::ShapeMismatch(
                "the number of values is not n_states x n_actions",
            ));
        }
        for v in &values {
            param::finite_value("Q-value", *v)?;
        }
        Ok(QTable::from_checked_values(n_actions, initial, values))
    }
}
