use super::{PairTraces, TraceParams, pair_index, td_error, trace_learner, true_online_step};
use crate::error::Result;
use crate::{QTable, UpdateRule};
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// True online SARSA(lambda) (van Seijen and Sutton 2014; Sutton and Barto, 2nd ed., section
/// 12.7, its boxed algorithm, with tabular features): with Q = Q(s, a), Q' = Q(s', a') (0 after a
/// terminal step) and delta = r + gamma Q' - Q, the dutch trace of (s, a) grows, every pair moves
/// by alpha (delta + Q - Q_old) z, (s, a) also by -alpha (Q - Q_old), and Q_old = Q' for the next
/// step (0 at an episode's start). Dutch traces only; sparse (see the [module](crate::traces)).
/// With the cut-off 0 it is the online lambda-return algorithm's action-value form exactly (up to
/// rounding; the crate's tests check it to 1e-12).
///
/// ```
/// use qlearn::traces::TrueOnlineSarsaLambda;
/// use qlearn::{Agent, Chain, EpsilonGreedy, QTable, StepSize, Tabular, Trainer};
/// use somrl_traits::Constant;
/// use rand::SeedableRng;
///
/// let mut env = Chain::new(6, 1.0)?; // the last state pays 1; initial values of 1 explore
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(6))
///     .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
///     .update_rule(TrueOnlineSarsaLambda::builder().lambda(0.8).build()?)
///     .step_size(StepSize::global(Constant::new(0.3)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(6).n_actions(2).initial_value(1.0).build()?)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(2);
/// Trainer::builder().episodes(200).max_steps(100).build()?.train(&mut env, &mut agent, &mut (), &mut rng)?;
/// assert!(agent.table().values().iter().all(|v| v.is_finite()));
/// let greedy = qlearn::evaluate(&mut env, &agent, &qlearn::Greedy, 100, &mut rng)?;
/// assert_eq!(greedy.steps, 5); // straight to the end
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrueOnlineSarsaLambda {
    params: TraceParams,
    traces: PairTraces,
    q_old: f64,
}

impl TrueOnlineSarsaLambda {
    fn from_params(params: TraceParams) -> Self {
        Self {
            params,
            traces: PairTraces::default(),
            q_old: 0.0,
        }
    }
}

trace_learner!(TrueOnlineSarsaLambda, dutch_only = true);

impl UpdateRule for TrueOnlineSarsaLambda {
    fn needs_next_action(&self) -> bool {
        true
    }

    fn begin_episode(&mut self) {
        self.traces.clear();
        self.q_old = 0.0;
    }

    /// # Errors
    ///
    /// [`Error::NotStarted`](crate::Error::NotStarted) without a next action after a non-terminal step, and the errors of
    /// [`UpdateRule::update_checked`]; [`Error::ShapeMismatch`](crate::Error::ShapeMismatch) when the traces are of a table
    /// with another number of actions. On an error the table and the traces are unchanged.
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
        // Q' = 0 after a terminal step: x' = 0 in the book's box.
        let q_next = crate::update::sarsa::next_value(q, t, next_action)?.unwrap_or(0.0);
        let index = pair_index(q, t);
        let q_sa = q.values()[index];
        let td = td_error(t.reward + gamma * q_next, q_sa)?;
        let step = true_online_step(&self.params, index, alpha, gamma, td, q_sa, self.q_old);
        self.traces.apply(q, t, &step)?;
        self.q_old = if t.terminated { 0.0 } else { q_next };
        Ok(td)
    }
}
