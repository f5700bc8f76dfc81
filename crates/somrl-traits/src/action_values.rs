//! Read access to action values Q(s, a).

use crate::ActionId;

/// Action values Q(s, a) for states of type `S` and [`n_actions`](ActionValues::n_actions)
/// actions.
///
/// Implemented by `qlearn::QTable` (with `S = StateId`) and by qlearn-svm's generalizer (with
/// `S = [f64]`, a continuous feature vector), so that a policy or an evaluation works on both.
///
/// [`greedy`](ActionValues::greedy) breaks ties toward the lowest action index, so that the
/// greedy action of a fresh table is deterministic.
///
/// # Example
///
/// ```
/// use somrl_traits::{ActionId, ActionValues};
///
/// #[derive(Debug)]
/// struct OutOfRange;
/// impl std::fmt::Display for OutOfRange {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
///         write!(f, "state or action out of range")
///     }
/// }
/// impl std::error::Error for OutOfRange {}
///
/// /// Q for two states and three actions, row by row.
/// struct Table([[f64; 3]; 2]);
/// impl ActionValues<usize> for Table {
///     type Error = OutOfRange;
///     fn n_actions(&self) -> usize { 3 }
///     fn value(&self, s: &usize, a: ActionId) -> Result<f64, OutOfRange> {
///         self.0.get(*s).and_then(|row| row.get(a.index())).copied().ok_or(OutOfRange)
///     }
/// }
///
/// let q = Table([[0.0, 2.0, 2.0], [1.0, -1.0, 0.5]]);
/// assert_eq!(q.greedy(&0).unwrap(), ActionId::new(1)); // tie: the lower index
/// assert_eq!(q.greedy(&1).unwrap(), ActionId::new(0));
/// let mut row = [0.0; 3];
/// q.values_into(&1, &mut row).unwrap();
/// assert_eq!(row, [1.0, -1.0, 0.5]);
/// assert!(q.greedy(&9).is_err());
/// ```
pub trait ActionValues<S: ?Sized = crate::StateId> {
    /// What goes wrong: a state or action out of range, a malformed feature vector.
    type Error: std::error::Error;

    /// The number of actions; valid actions are `0..n_actions()`.
    fn n_actions(&self) -> usize;

    /// Q(state, action).
    ///
    /// # Errors
    ///
    /// `Self::Error` when `state` or `action` is out of range, or `state` is malformed (a
    /// feature vector of the wrong dimension or with NaN values).
    fn value(&self, state: &S, action: ActionId) -> Result<f64, Self::Error>;

    /// Writes Q(state, a) for every action `a` into the first `n_actions()` places of `out`.
    ///
    /// `out` must hold at least `n_actions()` values; the default writes `min(out.len(),
    /// n_actions())` of them. Implementers with a stored row override it with a copy.
    ///
    /// # Errors
    ///
    /// As [`value`](ActionValues::value): `state` out of range or malformed.
    fn values_into(&self, state: &S, out: &mut [f64]) -> Result<(), Self::Error> {
        for (a, slot) in out.iter_mut().enumerate().take(self.n_actions()) {
            *slot = self.value(state, ActionId::new(a))?;
        }
        Ok(())
    }

    /// The action of highest value in `state`; ties go to the lowest index, and NaN values are
    /// never chosen over a number. With zero actions it returns action 0: implementers with an
    /// error for that case override it.
    ///
    /// # Errors
    ///
    /// As [`value`](ActionValues::value): `state` out of range or malformed.
    fn greedy(&self, state: &S) -> Result<ActionId, Self::Error> {
        let mut best = 0;
        let mut best_value = f64::NEG_INFINITY;
        for a in 0..self.n_actions() {
            let v = self.value(state, ActionId::new(a))?;
            if v > best_value {
                best = a;
                best_value = v;
            }
        }
        Ok(ActionId::new(best))
    }
}
