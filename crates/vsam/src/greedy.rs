//! The greedy policy of the VSAM paper on a learned map.

use crate::error::{Error, Result};
use crate::model::TransitionModel;
use qlearn::QTable;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, StateId};

/// The VSAM paper's policy: in `state`, the action "of which Q value is maximum" among the actions
/// the model has recorded from it, with ties broken uniformly at random.
///
/// Why random ties: after offline learning most Q-values of a wall-free state are exactly 0
/// (nothing bad ever followed), so a rule that takes the lowest-indexed best action drives the
/// robot back and forth (a1, a4, a1, ...) instead of choosing among equally good moves.
///
/// Only recorded actions compete: an action never tried from `state` has no learned value (its Q
/// is the table's placeholder). A state with no recorded action gives an action drawn uniformly
/// from all of them (the map knows nothing there). `rng` is drawn from only when more than one
/// action is a candidate, so a unique best action costs no random number.
///
/// ```
/// use qlearn::QTable;
/// use somrl_traits::{ActionId, StateId, Transition};
/// use vsam::{StateActionMap, greedy_recorded};
/// let mut map = StateActionMap::new(2, 3)?;
/// let s = StateId::new(0);
/// for a in [0, 2] {
///     map.record(&Transition::new(s, ActionId::new(a), 0.0, StateId::new(1), false))?;
/// }
/// // Action 1 has the highest value but was never recorded from state 0: a0 and a2 tie at 0.
/// let q = QTable::from_values(3, 0.0, vec![0.0, 5.0, 0.0, 0.0, 0.0, 0.0])?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// let picks: Vec<usize> = (0..100).map(|_| greedy_recorded(&q, &map, s, &mut rng).map(|a| a.index())).collect::<Result<_, _>>()?;
/// assert!(picks.contains(&0) && picks.contains(&2) && !picks.contains(&1));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// [`Error::StateOutOfRange`] if `state` is not a state of the model, and
/// [`Error::InvalidParameter`] if the table's states or actions differ from the model's.
pub fn greedy_recorded<M, R>(q: &QTable, model: &M, state: StateId, rng: &mut R) -> Result<ActionId>
where
    M: TransitionModel + ?Sized,
    R: Rng + ?Sized,
{
    let (ns, na) = (model.n_states(), model.n_actions());
    if q.n_states() != ns || q.n_actions() != na {
        return Err(Error::InvalidParameter {
            name: "Q-table size",
            value: (q.n_states() as f64) * (q.n_actions() as f64),
            expected: "a table with the model's states and actions",
        });
    }
    if state.index() >= ns {
        return Err(Error::StateOutOfRange {
            state: state.index(),
            n_states: ns,
        });
    }
    let row = q.row(state)?;
    let mut best = f64::NEG_INFINITY;
    let mut ties = 0usize;
    for (a, v) in row.iter().enumerate() {
        if !model.is_known(state, ActionId::new(a)) {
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
        .filter(|a| model.is_known(state, ActionId::new(*a)) && row[*a] == best)
        .nth(k)
        .unwrap_or(0);
    Ok(ActionId::new(chosen))
}
