//! Running a policy over an agent's values for one episode without learning.

use crate::UpdateRule;
use crate::agent::{Agent, Encoder};
use crate::episode::{Actor, Episode, Rewards, check_run, rollout};
use crate::error::{Error, Result};
use rand::Rng;
use somrl_traits::{ActionId, Environment, Policy, Schedule, Step};

/// A policy over an agent's values through its encoder, learning nothing.
struct Evaluator<'a, E, P, U, S, Pol> {
    agent: &'a Agent<E, P, U, S>,
    policy: &'a Pol,
    scratch: Vec<f64>,
}

impl<E, P, U: UpdateRule, S: Schedule, Pol> Evaluator<'_, E, P, U, S, Pol> {
    fn choose<O, R: Rng + ?Sized>(&mut self, obs: &O, rng: &mut R) -> Result<ActionId>
    where
        E: Encoder<O>,
        Pol: Policy,
        Error: From<Pol::Error>,
    {
        let s = self.agent.encoder.quantize(obs)?;
        let values = self.agent.acting_values(s, &mut self.scratch);
        let a = self.policy.choose(values, self.agent.steps(), rng)?;
        // A policy of the user's own could answer out of range.
        self.agent.table().check_action(a)?;
        Ok(a)
    }
}

impl<O, E, P, U, S, Pol> Actor<O> for Evaluator<'_, E, P, U, S, Pol>
where
    E: Encoder<O>,
    U: UpdateRule,
    S: Schedule,
    Pol: Policy,
    Error: From<Pol::Error>,
{
    fn first<R: Rng + ?Sized>(&mut self, obs: &O, rng: &mut R) -> Result<ActionId> {
        self.choose(obs, rng)
    }
    fn next<R: Rng + ?Sized>(
        &mut self,
        out: &Step<O>,
        stop: bool,
        rng: &mut R,
    ) -> Result<Option<ActionId>> {
        if out.done() || stop {
            Ok(None)
        } else {
            self.choose(&out.observation, rng).map(Some)
        }
    }
}

/// Runs `policy` in `env` for one episode of at most `max_steps` steps (at least 1) without
/// learning: each observation goes through the agent's encoder without adapting it
/// ([`Encoder::quantize`]), and `policy` chooses from the values the agent acts on (for double
/// Q-learning the sum of both tables) at the agent's current step. The agent is not changed:
/// not its table, nor its step count, nor its encoder. A state the table does not hold yet
/// (never met while learning) has every value at the table's initial value.
///
/// With [`Greedy`](crate::Greedy) it is the greedy rollout of the learned table; with an
/// [`EpsilonGreedy`](crate::EpsilonGreedy) of a small epsilon, the usual evaluation of noisy
/// policies. Every step's reward is kept in [`Episode::rewards`].
///
/// ```
/// use qlearn::{Agent, Chain, EpisodeEnd, Greedy, QTable, StepSize, Tabular};
/// use somrl_traits::{ActionId, StateId};
/// use rand::SeedableRng;
///
/// let mut env = Chain::new(4, 1.0)?; // action 1 moves right; the last state pays 1
/// let mut q = QTable::builder().n_states(4).n_actions(2).build()?;
/// for s in 0..4 {
///     q.set(StateId::new(s), ActionId::new(1), 0.5)?;
/// }
/// let agent = Agent::builder()
///     .fixed(Tabular::new(4))
///     .policy(Greedy)
///     .step_size(StepSize::visit_count(1.0)?)
///     .gamma(0.9)
///     .table(q.clone())
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let ep = qlearn::evaluate(&mut env, &agent, &Greedy, 100, &mut rng)?;
/// assert_eq!((ep.steps, ep.end, ep.total_reward), (3, EpisodeEnd::Terminated, 1.0));
/// assert_eq!(agent.table(), &q); // nothing learned
/// assert_eq!(agent.steps(), 0);
/// # Ok::<(), qlearn::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `max_steps` 0, [`Error::ShapeMismatch`] when the environment
/// and the table have different numbers of actions, the environment's errors as
/// [`Error::Environment`], the encoder's ([`Error::Encoder`]) and the policy's (an action
/// out of range from a policy of the user's own: [`Error::ActionOutOfRange`]).
pub fn evaluate<Env, E, P, U, S, Pol, R>(
    env: &mut Env,
    agent: &Agent<E, P, U, S>,
    policy: &Pol,
    max_steps: u64,
    rng: &mut R,
) -> Result<Episode>
where
    Env: Environment,
    E: Encoder<Env::Observation>,
    U: UpdateRule,
    S: Schedule,
    Pol: Policy,
    Error: From<Pol::Error>,
    R: Rng + ?Sized,
{
    let n_actions = agent.table().n_actions();
    check_run(env, n_actions, max_steps)?;
    let mut evaluator = Evaluator {
        agent,
        policy,
        // At most QTable::MAX_ACTIONS values.
        scratch: somrl_traits::__private::try_filled(n_actions, 0.0).ok_or(Error::TooManyStates)?,
    };
    rollout(
        env,
        &mut evaluator,
        max_steps,
        Rewards::EveryStep,
        |_| {},
        rng,
    )
}
