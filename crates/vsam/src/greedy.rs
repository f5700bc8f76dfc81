//! The greedy policy of the VSAM paper on a learned map.

use crate::error::{Error, Result};
use crate::model::TransitionModel;
use qlearn::QTable;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, InvalidParameter, StateId};

/// The VSAM paper's policy: in a state, the action "of which Q value is maximum" among the
/// actions the model has recorded from it, with ties broken uniformly at random.
///
/// Why random ties: after offline learning most Q-values of a wall-free state are exactly 0
/// (nothing bad ever followed), so a rule that takes the lowest-indexed best action drives the
/// robot back and forth (a1, a4, a1, ...) instead of choosing among equally good moves.
///
/// Only recorded actions compete: an action never tried from a state has no learned value (its
/// Q is a placeholder, whatever [`Unvisited`](crate::Unvisited) the planner used). A state with
/// no recorded action gives an action drawn uniformly from all of them (the model knows nothing
/// there). The random source is drawn from only when more than one action is a candidate, so a
/// unique best action costs no random number.
///
/// ```
/// use qlearn::QTable;
/// use somrl_traits::{ActionId, StateId, Transition};
/// use vsam::{RecordedGreedy, StateActionMap};
/// let mut map = StateActionMap::new(2, 3)?;
/// let s = StateId::new(0);
/// for a in [0, 2] {
///     map.record(&Transition::new(s, ActionId::new(a), 0.0, StateId::new(1), false))?;
/// }
/// // Action 1 has the highest value but was never recorded from state 0: a0 and a2 tie at 0.
/// let q = QTable::from_values(3, 0.0, vec![0.0, 5.0, 0.0, 0.0, 0.0, 0.0])?;
/// let policy = RecordedGreedy::new(&q, &map)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// let picks: Vec<usize> = (0..100).map(|_| policy.action(s, &mut rng).map(|a| a.index())).collect::<Result<_, _>>()?;
/// assert!(picks.contains(&0) && picks.contains(&2) && !picks.contains(&1));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct RecordedGreedy<'a, M: ?Sized> {
    table: &'a QTable,
    model: &'a M,
}

impl<'a, M: TransitionModel + ?Sized> RecordedGreedy<'a, M> {
    /// The greedy policy over the actions `model` recorded, valued by `table`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `Q-table size` if the table's states or actions
    /// differ from the model's.
    pub fn new(table: &'a QTable, model: &'a M) -> Result<Self> {
        if table.n_states() != model.n_states() || table.n_actions() != model.n_actions() {
            return Err(InvalidParameter::new(
                "Q-table size",
                (table.n_states() as f64) * (table.n_actions() as f64),
                "a table with the model's states and actions",
            )
            .into());
        }
        Ok(Self { table, model })
    }

    /// The action in `state`: the best recorded one, ties broken uniformly by `rng`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] if `state` is not a state of the model.
    pub fn action<R: Rng + ?Sized>(&self, state: StateId, rng: &mut R) -> Result<ActionId> {
        let (ns, na) = (self.model.n_states(), self.model.n_actions());
        if state.index() >= ns {
            return Err(Error::StateOutOfRange {
                state: state.index(),
                n_states: ns,
            });
        }
        let row = self.table.row(state)?;
        let mut best = f64::NEG_INFINITY;
        let mut ties = 0usize;
        for (a, v) in row.iter().enumerate() {
            if !self.model.is_known(state, ActionId::new(a)) {
                continue;
            }
            // A QTable holds finite values only, so == and > are a total order here.
            let v = *v;
            if v > best {
                (best, ties) = (v, 1);
            } else if v == best {
                ties += 1;
            }
        }
        if ties == 0 {
            return Ok(ActionId::new(rng.random_range(0..na)));
        }
        // The k-th of the tied recorded actions, k uniform.
        let k = if ties == 1 {
            0
        } else {
            rng.random_range(0..ties)
        };
        let chosen = (0..na)
            .filter(|a| self.model.is_known(state, ActionId::new(*a)) && row[*a] == best)
            .nth(k)
            .unwrap_or(0);
        Ok(ActionId::new(chosen))
    }
}

/// [`RecordedGreedy`] in one call: `RecordedGreedy::new(q, model)?.action(state, rng)` (a thin
/// wrapper; build the policy once to check the sizes once).
///
/// # Errors
///
/// Those of [`RecordedGreedy::new`] and [`RecordedGreedy::action`].
pub fn greedy_recorded<M, R>(q: &QTable, model: &M, state: StateId, rng: &mut R) -> Result<ActionId>
where
    M: TransitionModel + ?Sized,
    R: Rng + ?Sized,
{
    RecordedGreedy::new(q, model)?.action(state, rng)
}
