//! Running a policy for one episode without learning: over an agent's values ([`evaluate`]),
//! or any chooser of actions of the user's own ([`rollout`]).

use crate::UpdateRule;
use crate::agent::{Agent, Encoder};
use crate::episode::{Actor, Episode, Rewards, check_max_steps, check_run, run_actor};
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
        next_action(out, stop, |o| self.choose(o, rng))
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
    run_actor(
        env,
        &mut evaluator,
        max_steps,
        Rewards::EveryStep,
        |_| {},
        rng,
    )
}

/// The next action of a runner that learns nothing: none once the episode is over or cut off,
/// else the one `choose` gives for the new observation.
fn next_action<O>(
    out: &Step<O>,
    stop: bool,
    choose: impl FnOnce(&O) -> Result<ActionId>,
) -> Result<Option<ActionId>> {
    if out.done() || stop {
        Ok(None)
    } else {
        choose(&out.observation).map(Some)
    }
}

/// A chooser of actions of the user's own, run by [`rollout`].
struct Chooser<F> {
    choose: F,
    n_actions: usize,
}

impl<F> Chooser<F> {
    fn choose<O, R: Rng + ?Sized>(&mut self, obs: &O, mut rng: &mut R) -> Result<ActionId>
    where
        F: FnMut(&O, &mut dyn Rng) -> BoxedResult<ActionId>,
    {
        let a = (self.choose)(obs, &mut rng).map_err(Error::Policy)?;
        if a.index() >= self.n_actions {
            return Err(Error::ActionOutOfRange {
                action: a.index(),
                n_actions: self.n_actions,
            });
        }
        Ok(a)
    }
}

impl<O, F> Actor<O> for Chooser<F>
where
    F: FnMut(&O, &mut dyn Rng) -> BoxedResult<ActionId>,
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
        next_action(out, stop, |o| self.choose(o, rng))
    }
}

/// A result whose error is any error, boxed: what a chooser of [`rollout`] returns, so that
/// `?` works in it on the errors of every crate at once.
type BoxedResult<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// Runs `choose` in `env` for one episode of at most `max_steps` steps (at least 1), learning
/// nothing: the environment is reset from `rng`, then `choose(observation, rng)` gives each
/// action. For a policy that is not an agent's: the VSAM paper's greedy policy over recorded
/// actions ([`vsam::RecordedGreedy`]), a random baseline, a hand-written controller. Every
/// step's reward is kept in [`Episode::rewards`].
///
/// The chooser returns any error, boxed (`?` converts each), which comes back as
/// [`Error::Policy`].
///
/// [`vsam::RecordedGreedy`]: https://docs.rs/vsam/latest/vsam/struct.RecordedGreedy.html
///
/// ```
/// use qlearn::{Chain, EpisodeEnd};
/// use rand::{RngExt, SeedableRng};
/// use somrl_traits::{ActionId, StateId};
///
/// let mut env = Chain::new(4, 1.0)?; // action 1 moves right; the last state pays 1
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// // Always right: three steps to the end.
/// let right = qlearn::rollout(&mut env, 100, &mut rng, |_: &StateId, _| Ok(ActionId::new(1)))?;
/// assert_eq!((right.steps, right.end, right.total_reward), (3, EpisodeEnd::Terminated, 1.0));
/// // A random walk, cut off after 5 steps unless it gets there first.
/// let random = qlearn::rollout(&mut env, 5, &mut rng, |_, r| Ok(ActionId::new(r.random_range(0..2))))?;
/// assert!(random.steps <= 5);
/// // A chooser's error comes back as Error::Policy; an action out of range is refused.
/// let e = qlearn::rollout(&mut env, 5, &mut rng, |_, _| Err("no battery".into())).unwrap_err();
/// assert_eq!(e.to_string(), "policy: no battery");
/// assert!(qlearn::rollout(&mut env, 5, &mut rng, |_, _| Ok(ActionId::new(2))).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `max_steps` 0, the environment's errors as
/// [`Error::Environment`], the chooser's as [`Error::Policy`], and [`Error::ActionOutOfRange`]
/// for an action that is not one of the environment's.
pub fn rollout<Env, R, F>(env: &mut Env, max_steps: u64, rng: &mut R, choose: F) -> Result<Episode>
where
    Env: Environment,
    R: Rng + ?Sized,
    F: FnMut(&Env::Observation, &mut dyn Rng) -> BoxedResult<ActionId>,
{
    check_max_steps(max_steps)?;
    let n_actions = env.n_actions();
    let mut chooser = Chooser { choose, n_actions };
    run_actor(
        env,
        &mut chooser,
        max_steps,
        Rewards::EveryStep,
        |_| {},
        rng,
    )
}
