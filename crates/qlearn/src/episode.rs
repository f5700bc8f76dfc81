//! Running an agent for one episode of an environment.

use crate::UpdateRule;
use crate::agent::{Agent, Encoder};
use crate::error::{Error, Result};
use rand::Rng;
use somrl_traits::{Environment, Policy, Schedule};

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
pub struct Episode {
    /// The sum of the rewards (infinite if the rewards' sum overflows `f64`, though each is
    /// finite; the agent refuses updates that would overflow, with [`Error::Overflow`]).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub total_reward: f64,
    /// Steps taken.
    pub steps: u64,
    /// How it ended.
    pub end: EpisodeEnd,
    /// The reward of every step, when asked for (for learning curves).
    pub rewards: Option<Vec<f64>>,
}

/// Runs `agent` in `env` for one episode of at most `max_steps` steps (at least 1), learning as
/// it goes; `record` keeps every step's reward. At the step limit the last update bootstraps, as
/// for a truncation.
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
    record: bool,
    rng: &mut R,
) -> Result<Episode>
where
    Env: Environment,
    Env::Error: Send + Sync + 'static,
    E: Encoder<Env::Observation>,
    P: Policy,
    Error: From<P::Error>,
    U: UpdateRule,
    S: Schedule,
    R: Rng + ?Sized,
{
    if max_steps == 0 {
        return Err(Error::InvalidParameter {
            name: "max_steps",
            value: 0.0,
            expected: "at least 1 step",
        });
    }
    if env.n_actions() != agent.table().n_actions() {
        return Err(Error::ShapeMismatch(
            "the environment and the agent's table have different numbers of actions",
        ));
    }
    let env_error = |e: Env::Error| Error::Environment(Box::new(e));
    let obs = env.reset(rng).map_err(env_error)?;
    let mut action = agent.start(&obs, rng)?;
    let mut rewards = record.then(Vec::new);
    let (mut total, mut steps) = (0.0, 0);
    loop {
        let out = env.step(action, rng).map_err(env_error)?;
        steps += 1;
        total += out.reward;
        if let Some(r) = rewards.as_mut() {
            r.push(out.reward);
        }
        let limit = steps >= max_steps;
        let next = agent.step(
            out.reward,
            &out.observation,
            out.terminated,
            out.truncated || limit,
            rng,
        )?;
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
                    rewards,
                });
            }
            (None, Some(a)) => action = a,
            (None, None) => return Err(Error::NotStarted),
        }
    }
}
