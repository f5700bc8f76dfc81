//! Running an agent for one episode of an environment, learning; the loop that
//! [`evaluate`](crate::evaluate) shares.

use crate::agent::{Agent, Encoder};
use crate::error::{Error, Result};
use crate::{Planner, UpdateRule};
use rand::Rng;
use somrl_traits::{ActionId, Environment, InvalidParameter, Policy, Schedule, Step, param};

/// How an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum EpisodeEnd {
    /// The environment reached a terminal state.
    Terminated,
    /// The environment cut the episode off (its own time limit).
    Truncated,
    /// The runner's `max_steps` was reached.
    StepLimit,
}

/// What one episode gave.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Episode {
    /// The sum of the rewards (infinite if the rewards' sum overflows `f64`, though each is
    /// finite; the agent refuses updates that would overflow, with [`Error::Overflow`]).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub total_reward: f64,
    /// Steps taken.
    pub steps: u64,
    /// How it ended.
    pub end: EpisodeEnd,
    /// The reward of every step, with [`Rewards::EveryStep`] (for learning curves).
    #[cfg_attr(
        feature = "serde",
        serde(with = "somrl_traits::serde_float::option_vec")
    )]
    pub rewards: Option<Vec<f64>>,
}

/// Which rewards an episode runner keeps: their total only, or every step's too.
///
/// ```
/// use qlearn::Rewards;
/// assert_eq!(Rewards::default(), Rewards::Total);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Rewards {
    /// The total reward only ([`Episode::rewards`] is `None`).
    #[default]
    Total,
    /// Every step's reward as well, in [`Episode::rewards`].
    EveryStep,
}

/// One step of an episode, as an episode runner saw it: what an
/// [`Observer`](crate::Observer) is shown (see there for an example).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct StepRecord {
    /// The step within the episode, from 0.
    pub step: u64,
    /// The action taken.
    pub action: ActionId,
    /// The reward it gave.
    pub reward: f64,
    /// Whether the environment reached a terminal state.
    pub terminated: bool,
    /// Whether the environment cut the episode off.
    pub truncated: bool,
}

/// Who chooses the actions of an episode: a learning agent or a fixed policy.
pub(crate) trait Actor<O> {
    /// The first action, at the first observation.
    fn first<R: Rng + ?Sized>(&mut self, obs: &O, rng: &mut R) -> Result<ActionId>;
    /// The next action after `out`; `stop` when the episode ends after it in any case (the
    /// runner's step limit). `None` when the actor has ended the episode.
    fn next<R: Rng + ?Sized>(
        &mut self,
        out: &Step<O>,
        stop: bool,
        rng: &mut R,
    ) -> Result<Option<ActionId>>;
}

/// An agent that learns from every step, with a planner after each (`()` for none).
struct Learner<'a, E, P, U, S, Pl: ?Sized>(&'a mut Agent<E, P, U, S>, &'a mut Pl);

impl<O, E, P, U, S, Pl> Actor<O> for Learner<'_, E, P, U, S, Pl>
where
    E: Encoder<O>,
    P: Policy,
    Error: From<P::Error>,
    U: UpdateRule,
    S: Schedule,
    Pl: Planner + ?Sized,
{
    fn first<R: Rng + ?Sized>(&mut self, obs: &O, rng: &mut R) -> Result<ActionId> {
        self.0.start(obs, rng)
    }
    fn next<R: Rng + ?Sized>(
        &mut self,
        out: &Step<O>,
        stop: bool,
        rng: &mut R,
    ) -> Result<Option<ActionId>> {
        // At the step limit the last update bootstraps, as for a truncation.
        self.0.step_planned(
            out.reward,
            &out.observation,
            out.terminated,
            out.truncated || stop,
            self.1,
            rng,
        )
    }
}

/// Checks what every runner needs: at least one step, as many actions in the environment as
/// in the table.
pub(crate) fn check_run<Env: Environment>(
    env: &Env,
    n_actions: usize,
    max_steps: u64,
) -> Result<()> {
    check_max_steps(max_steps)?;
    if env.n_actions() != n_actions {
        return Err(Error::ShapeMismatch(
            "the environment and the agent's table have different numbers of actions",
        ));
    }
    Ok(())
}

/// A runner's most steps per episode: at least 1.
pub(crate) fn check_max_steps(max_steps: u64) -> std::result::Result<u64, InvalidParameter> {
    let ok = max_steps >= 1;
    param::check("max_steps", max_steps as f64, ok, "at least 1 step").map(|_| max_steps)
}

/// One episode of at most `max_steps` steps with `actor` choosing, `on_step` shown each step.
pub(crate) fn run_actor<Env, A, F, R>(
    env: &mut Env,
    actor: &mut A,
    max_steps: u64,
    rewards: Rewards,
    on_step: F,
    rng: &mut R,
) -> Result<Episode>
where
    Env: Environment,
    A: Actor<Env::Observation>,
    F: FnMut(&StepRecord),
    R: Rng + ?Sized,
{
    // The choice of rewards made once, in the loop's type, rather than tested every step.
    match rewards {
        Rewards::Total => run_steps::<false, _, _, _, _>(env, actor, max_steps, on_step, rng),
        Rewards::EveryStep => run_steps::<true, _, _, _, _>(env, actor, max_steps, on_step, rng),
    }
}

/// [`run_actor`]'s loop, keeping every step's reward when `EVERY_STEP`.
#[inline(always)]
fn run_steps<const EVERY_STEP: bool, Env, A, F, R>(
    env: &mut Env,
    actor: &mut A,
    max_steps: u64,
    mut on_step: F,
    rng: &mut R,
) -> Result<Episode>
where
    Env: Environment,
    A: Actor<Env::Observation>,
    F: FnMut(&StepRecord),
    R: Rng + ?Sized,
{
    let env_error = |e: Env::Error| Error::Environment(Box::new(e));
    let obs = env.reset(rng).map_err(env_error)?;
    let mut action = actor.first(&obs, rng)?;
    // Empty unless EVERY_STEP: a `Vec::new` does not allocate.
    let mut rewards = Vec::new();
    let (mut total, mut steps) = (0.0, 0);
    loop {
        let out = env.step(action, rng).map_err(env_error)?;
        on_step(&StepRecord {
            step: steps,
            action,
            reward: out.reward,
            terminated: out.terminated,
            truncated: out.truncated,
        });
        steps += 1;
        total += out.reward;
        if EVERY_STEP {
            rewards.push(out.reward);
        }
        let limit = steps >= max_steps;
        let next = actor.next(&out, limit, rng)?;
        let end = if out.terminated {
            Some(EpisodeEnd::Terminated)
        } else if out.truncated {
            Some(EpisodeEnd::Truncated)
        } else if limit {
            Some(EpisodeEnd::StepLimit)
        } else {
            None
        };
        match (end, next) {
            (Some(end), _) => {
                return Ok(Episode {
                    total_reward: total,
                    steps,
                    end,
                    rewards: EVERY_STEP.then_some(rewards),
                });
            }
            (None, Some(a)) => action = a,
            (None, None) => return Err(Error::NotStarted),
        }
    }
}

/// Runs `agent` in `env` for one episode of at most `max_steps` steps (at least 1), learning as
/// it goes; `rewards` says whether every step's reward is kept. At the step limit the last
/// update bootstraps, as for a truncation.
///
/// ```
/// use qlearn::{Agent, Chain, EpisodeEnd, Greedy, QTable, Rewards, StepSize, Tabular};
/// use rand::SeedableRng;
///
/// let mut env = Chain::new(3, 1.0)?; // action 1 moves right; the last state pays 1
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(3))
///     .policy(Greedy)
///     .step_size(StepSize::visit_count(1.0)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(3).n_actions(2).initial_value(1.0).build()?)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let ep = qlearn::run_episode(&mut env, &mut agent, 50, Rewards::EveryStep, &mut rng)?;
/// assert_eq!(ep.rewards.as_ref().map(Vec::len), Some(ep.steps as usize));
/// assert_eq!(agent.steps(), ep.steps);
/// # Ok::<(), qlearn::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] for `max_steps` 0, [`Error::ShapeMismatch`] when the environment
/// and the table have different numbers of actions, the environment's errors as
/// [`Error::Environment`], and the agent's errors ([`Agent::start`], [`Agent::step`]).
pub fn run_episode<Env, E, P, U, S, R>(
    env: &mut Env,
    agent: &mut Agent<E, P, U, S>,
    max_steps: u64,
    rewards: Rewards,
    rng: &mut R,
) -> Result<Episode>
where
    Env: Environment,
    E: Encoder<Env::Observation>,
    P: Policy,
    Error: From<P::Error>,
    U: UpdateRule,
    S: Schedule,
    R: Rng + ?Sized,
{
    run_learning(env, agent, &mut (), max_steps, rewards, |_| {}, rng)
}

/// [`run_episode`] with `planner` after every step's update and `on_step` shown every step
/// (the trainer's observers).
pub(crate) fn run_learning<Env, E, P, U, S, Pl, F, R>(
    env: &mut Env,
    agent: &mut Agent<E, P, U, S>,
    planner: &mut Pl,
    max_steps: u64,
    rewards: Rewards,
    on_step: F,
    rng: &mut R,
) -> Result<Episode>
where
    F: FnMut(&StepRecord),
    Env: Environment,
    E: Encoder<Env::Observation>,
    P: Policy,
    Error: From<P::Error>,
    U: UpdateRule,
    S: Schedule,
    Pl: Planner + ?Sized,
    R: Rng + ?Sized,
{
    check_run(env, agent.table().n_actions(), max_steps)?;
    run_actor(
        env,
        &mut Learner(agent, planner),
        max_steps,
        rewards,
        on_step,
        rng,
    )
}
