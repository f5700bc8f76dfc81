use super::{PairTraces, TraceParams, pair_index, plain_step, td_error, trace_learner};
use crate::error::Result;
use crate::{QTable, UpdateRule};
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// SARSA(lambda) (Sutton and Barto, 2nd ed., section 12.7, tabular): the TD error is
/// delta = r + gamma Q(s', a') - Q(s, a) with a' the action taken next (r - Q(s, a) after a
/// terminal step); the trace of (s, a) grows, every pair with a trace moves by alpha delta z,
/// then every trace decays by gamma lambda. Sparse traces (see the [module](crate::traces) for
/// the cut-off and the cost). With lambda = 0 it is [`Sarsa`](crate::Sarsa), bit for bit.
///
/// ```
/// use qlearn::traces::{SarsaLambda, Trace};
/// use qlearn::{Agent, EpsilonGreedy, GridWorld, QTable, StepSize, Tabular, Trainer};
/// use somrl_traits::{Constant, Environment};
/// use rand::SeedableRng;
///
/// let mut env = GridWorld::new(5, 5)?.with_goal(4, 4, 0.0)?;
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(env.n_states()))
///     .policy(EpsilonGreedy::new(Constant::new(0.1)?)?)
///     .update_rule(SarsaLambda::builder().lambda(0.9).trace(Trace::Replacing).build()?)
///     .step_size(StepSize::global(Constant::new(0.2)?)?)
///     .gamma(0.95)
///     .table(QTable::builder().n_states(env.n_states()).n_actions(env.n_actions()).build()?)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// Trainer::builder().episodes(100).max_steps(200).build()?.train(&mut env, &mut agent, &mut (), &mut rng)?;
/// let greedy = qlearn::evaluate(&mut env, &agent, &qlearn::Greedy, 100, &mut rng)?;
/// assert_eq!(greedy.steps, 8); // straight to the far corner
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SarsaLambda {
    params: TraceParams,
    traces: PairTraces,
}

impl SarsaLambda {
    fn from_params(params: TraceParams) -> Self {
        Self {
            params,
            traces: PairTraces::default(),
        }
    }
}

trace_learner!(SarsaLambda, dutch_only = false);

impl UpdateRule for SarsaLambda {
    fn needs_next_action(&self) -> bool {
        true
    }

    fn begin_episode(&mut self) {
        self.traces.clear();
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
        let target = crate::update::sarsa::target(q, t, next_action, gamma)?;
        let index = pair_index(q, t);
        let td = td_error(target, q.values()[index])?;
        let step = plain_step(&self.params, index, alpha, gamma, td);
        self.traces.apply(q, t, &step)?;
        Ok(td)
    }
}
