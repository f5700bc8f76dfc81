use super::{PairTraces, TraceParams, pair_index, plain_step, td_error, trace_learner};
use crate::error::Result;
use crate::table::max_of;
use crate::{QTable, UpdateRule};
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// Watkins's Q(lambda) (Sutton and Barto, 2nd ed., section 12.10; 1st ed., figure 7.14):
/// delta = r + gamma max_b Q(s', b) - Q(s, a) (r - Q(s, a) after a terminal step), traces as in
/// [`SarsaLambda`](crate::traces::SarsaLambda), cut (emptied) after an exploratory action: a
/// transition whose action a has Q(s, a) < max_b Q(s, b) when it is applied starts with no
/// traces (see the [module](crate::traces#watkinss-cut) for why the cut comes then). With
/// lambda = 0 it is [`QLearning`](crate::QLearning) (its default, incremental form), bit for
/// bit.
///
/// ```
/// use qlearn::traces::WatkinsQLambda;
/// use qlearn::{QTable, UpdateRule};
/// use somrl_traits::{ActionId, StateId, Transition};
/// use rand::SeedableRng;
///
/// let mut q = QTable::new(3, 2, 0.0)?;
/// let mut rule = WatkinsQLambda::builder().lambda(0.5).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let (s0, s1, s2) = (StateId::new(0), StateId::new(1), StateId::new(2));
/// let (a0, a1) = (ActionId::new(0), ActionId::new(1));
/// rule.update(&mut q, &Transition::new(s0, a1, 0.0, s1, false), None, 0.5, 1.0, 0, &mut rng)?;
/// rule.update(&mut q, &Transition::new(s1, a1, 1.0, s2, true), None, 0.5, 1.0, 1, &mut rng)?;
/// // The reward reached (s0, a1) through its trace 0.5: 0.5 * 1 * 0.5.
/// assert_eq!((q.get(s1, a1)?, q.get(s0, a1)?), (0.5, 0.25));
/// assert_eq!(rule.active(), 0); // a terminal step ends the traces
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WatkinsQLambda {
    params: TraceParams,
    traces: PairTraces,
}

impl WatkinsQLambda {
    fn from_params(params: TraceParams) -> Self {
        Self {
            params,
            traces: PairTraces::default(),
        }
    }
}

trace_learner!(WatkinsQLambda, dutch_only = false);

impl UpdateRule for WatkinsQLambda {
    fn begin_episode(&mut self) {
        self.traces.clear();
    }

    /// # Errors
    ///
    /// The errors of [`UpdateRule::update_checked`]; [`Error::ShapeMismatch`](crate::Error::ShapeMismatch)
    /// when the traces are of a table with another number of actions. On an error the table and
    /// the traces are unchanged.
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
        let target = crate::update::q_target(q, t, gamma);
        let index = pair_index(q, t);
        let td = td_error(target, q.values()[index])?;
        let row = q.row_unchecked(t.state.index());
        // Ties with the maximum count as greedy. The traces cut are kept aside until the step
        // has succeeded, so that an error leaves them as they were.
        let cut = (row[t.action.index()] < max_of(row)).then(|| std::mem::take(&mut self.traces));
        let step = plain_step(&self.params, index, alpha, gamma, td);
        if let Err(e) = self.traces.apply(q, t, &step) {
            if let Some(traces) = cut {
                self.traces = traces;
            }
            return Err(e);
        }
        Ok(td)
    }
}
