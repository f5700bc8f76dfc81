//! Training over many episodes, with observers called every step and every episode (rurel's
//! trainer, argmin's observers).

use crate::episode::{Episode, EpisodeEnd, Rewards, StepRecord, check_max_steps, run_learning};
use crate::error::{Error, Result};
use crate::{Agent, Encoder, Planner, UpdateRule};
use rand::Rng;
use somrl_traits::{Environment, Policy, Schedule, param};
use std::ops::ControlFlow;

/// Watches a training run: called after every step and after every episode; both do nothing
/// unless overridden. [`on_episode`](Observer::on_episode) may stop the training early, between
/// episodes; an episode itself runs to its end or to the trainer's `max_steps`, so a training
/// costs at most `episodes x max_steps` steps.
///
/// `()` is the observer that watches nothing; [`OnEpisode`] makes one of a closure.
///
/// ```
/// use qlearn::{Episode, Observer, StepRecord};
/// use std::ops::ControlFlow;
///
/// /// Counts rewarded steps; stops after the first episode that returned at least 1.
/// #[derive(Default)]
/// struct Watch { rewarded: u64 }
/// impl Observer for Watch {
///     fn on_step(&mut self, _episode: usize, step: &StepRecord) {
///         self.rewarded += u64::from(step.reward > 0.0);
///     }
///     fn on_episode(&mut self, _episode: usize, ep: &Episode) -> ControlFlow<()> {
///         // `ControlFlow::<()>::Continue(())` when the type is not known from the context.
///         if ep.total_reward >= 1.0 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
///     }
/// }
/// ```
pub trait Observer {
    /// After step `step` of episode `episode` (both from 0), once the agent has learned from it.
    fn on_step(&mut self, episode: usize, step: &StepRecord) {
        let _ = (episode, step);
    }

    /// After episode `episode` (from 0). [`ControlFlow::Break`] ends the training: the report
    /// then holds the episodes up to this one and says it was stopped.
    fn on_episode(&mut self, episode: usize, result: &Episode) -> ControlFlow<()> {
        let _ = (episode, result);
        ControlFlow::Continue(())
    }
}

/// Watches nothing.
impl Observer for () {}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_step(&mut self, episode: usize, step: &StepRecord) {
        (**self).on_step(episode, step);
    }
    fn on_episode(&mut self, episode: usize, result: &Episode) -> ControlFlow<()> {
        (**self).on_episode(episode, result)
    }
}

/// An observer of episodes made of a closure `f(episode, result) -> ControlFlow<()>`.
///
/// ```
/// use qlearn::{Agent, Chain, EpsilonGreedy, OnEpisode, QTable, StepSize, Tabular, Trainer};
/// use somrl_traits::Constant;
/// use std::ops::ControlFlow;
/// use rand::SeedableRng;
///
/// let mut env = Chain::new(5, 1.0)?; // the last state pays 1
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(5))
///     .policy(EpsilonGreedy::new(Constant::new(0.3)?)?)
///     .step_size(StepSize::global(Constant::new(0.5)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(5).n_actions(2).build()?)
///     .build()?;
/// // Stop at the first episode that reaches the end within 4 steps (the shortest way).
/// let mut stop = OnEpisode(|_, ep: &qlearn::Episode| {
///     if ep.steps == 4 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
/// });
/// let trainer = Trainer::builder().episodes(1000).max_steps(100).build()?;
/// let report = trainer.train(&mut env, &mut agent, &mut stop, &mut rand::rngs::StdRng::seed_from_u64(3))?;
/// assert!(report.stopped_early && report.episodes() < 1000);
/// assert_eq!(report.lengths.last(), Some(&4));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct OnEpisode<F>(pub F);

impl<F: FnMut(usize, &Episode) -> ControlFlow<()>> Observer for OnEpisode<F> {
    fn on_episode(&mut self, episode: usize, result: &Episode) -> ControlFlow<()> {
        (self.0)(episode, result)
    }
}

/// What a training run gave: one entry per episode run, in order (see [`Trainer`] for a run).
///
/// ```
/// let report = qlearn::TrainingReport::default();
/// assert_eq!(report.episodes(), 0);
/// assert!(report.returns.is_empty() && report.lengths.is_empty() && !report.stopped_early);
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct TrainingReport {
    /// Each episode's return (the sum of its rewards).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    pub returns: Vec<f64>,
    /// Each episode's number of steps.
    pub lengths: Vec<u64>,
    /// How each episode ended.
    pub ends: Vec<EpisodeEnd>,
    /// Whether an observer stopped the training before its last episode.
    pub stopped_early: bool,
}

impl TrainingReport {
    /// The number of episodes run.
    pub fn episodes(&self) -> usize {
        self.returns.len()
    }

    /// The number of episodes that reached a terminal state (a goal, in a task with one).
    ///
    /// ```
    /// use qlearn::{Chain, Greedy, QTable, Tabular, Trainer, Agent, StepSize};
    /// use rand::SeedableRng;
    /// use somrl_traits::{ActionId, StateId};
    /// let mut env = Chain::new(3, 1.0)?; // action 1 moves right, to the end
    /// let mut q = QTable::builder().n_states(3).n_actions(2).build()?;
    /// q.set(StateId::new(0), ActionId::new(1), 1.0)?;
    /// q.set(StateId::new(1), ActionId::new(1), 1.0)?;
    /// let agent = Agent::builder().fixed(Tabular::new(3)).policy(Greedy)
    ///     .step_size(StepSize::visit_count(1.0)?).gamma(0.9).table(q).build()?;
    /// let report = Trainer::builder().episodes(4).max_steps(10).build()?
    ///     .evaluate(&mut env, &agent, &Greedy, &mut rand::rngs::StdRng::seed_from_u64(0))?;
    /// assert_eq!(report.terminated(), 4);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn terminated(&self) -> usize {
        self.ends
            .iter()
            .filter(|e| **e == EpisodeEnd::Terminated)
            .count()
    }

    fn push(&mut self, ep: &Episode) {
        self.returns.push(ep.total_reward);
        self.lengths.push(ep.steps);
        self.ends.push(ep.end);
    }
}

/// Runs an agent for many episodes of an environment, learning, with an [`Observer`].
///
/// ```
/// use qlearn::{Agent, EpsilonGreedy, Greedy, GridWorld, QTable, StepSize, Tabular, Trainer};
/// use somrl_traits::{Constant, Environment};
/// use rand::SeedableRng;
///
/// // -1 per step to the far corner of a 5 x 5 grid.
/// let mut env = GridWorld::new(5, 5)?.with_goal(4, 4, 0.0)?;
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(env.n_states()))
///     .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
///     .step_size(StepSize::global(Constant::new(0.5)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(env.n_states()).n_actions(env.n_actions()).build()?)
///     .build()?;
/// let trainer = Trainer::builder().episodes(200).max_steps(100).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(7);
/// let report = trainer.train(&mut env, &mut agent, &mut (), &mut rng)?;
/// assert_eq!((report.episodes(), report.lengths.len()), (200, 200));
/// // The greedy policy learned goes straight to the corner: 8 steps, -1 for each but the
/// // step into the goal.
/// let greedy = qlearn::evaluate(&mut env, &agent, &Greedy, 100, &mut rng)?;
/// assert_eq!((greedy.steps, greedy.total_reward), (8, -7.0));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Trainer {
    episodes: usize,
    max_steps: u64,
}

/// The parts of a [`Trainer`]: the number of episodes and the most steps of each, both
/// required and at least 1. Made by [`Trainer::builder`].
///
/// ```
/// use qlearn::Trainer;
/// assert!(Trainer::builder().episodes(10).max_steps(0).build().is_err());
/// assert!(Trainer::builder().episodes(10).build().is_err()); // no max_steps
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[must_use = "a builder does nothing until `build()`"]
pub struct TrainerBuilder {
    episodes: Option<usize>,
    max_steps: Option<u64>,
}

impl TrainerBuilder {
    /// The number of episodes, at least 1. Required.
    pub fn episodes(mut self, episodes: usize) -> Self {
        self.episodes = Some(episodes);
        self
    }

    /// The most steps of an episode, at least 1 (an episode that reaches it ends with
    /// [`EpisodeEnd::StepLimit`], bootstrapping as for a truncation). Required.
    pub fn max_steps(mut self, max_steps: u64) -> Self {
        self.max_steps = Some(max_steps);
        self
    }

    /// The trainer.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] for `episodes` or `max_steps` not given,
    /// [`Error::InvalidParameter`] for either 0.
    pub fn build(self) -> Result<Trainer> {
        let episodes = self
            .episodes
            .ok_or(Error::MissingPart { part: "episodes" })?;
        let max_steps = self
            .max_steps
            .ok_or(Error::MissingPart { part: "max_steps" })?;
        Ok(Trainer {
            episodes: param::nonzero("episodes", episodes)?,
            max_steps: check_max_steps(max_steps)?,
        })
    }
}

impl Trainer {
    /// The builder of a trainer (see [`TrainerBuilder`]).
    ///
    /// ```
    /// let t = qlearn::Trainer::builder().episodes(500).max_steps(1000).build()?;
    /// assert_eq!((t.episodes(), t.max_steps()), (500, 1000));
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn builder() -> TrainerBuilder {
        TrainerBuilder::default()
    }

    /// The number of episodes.
    pub fn episodes(&self) -> usize {
        self.episodes
    }

    /// The most steps of an episode.
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// Runs `policy` over `agent`'s values for the trainer's episodes without learning, each
    /// as [`evaluate`](crate::evaluate) runs one (of at most the trainer's `max_steps`): how
    /// the learned policy does from many starts. The agent is not changed.
    ///
    /// ```
    /// use qlearn::{Agent, EpsilonGreedy, Greedy, GridWorld, QTable, StepSize, Tabular, Trainer};
    /// use somrl_traits::{Constant, Environment};
    /// use rand::SeedableRng;
    ///
    /// let mut env = GridWorld::new(4, 4)?.with_goal(3, 3, 0.0)?;
    /// let mut agent = Agent::builder()
    ///     .fixed(Tabular::new(env.n_states()))
    ///     .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
    ///     .step_size(StepSize::global(Constant::new(0.5)?)?)
    ///     .gamma(0.9)
    ///     .table(QTable::builder().n_actions(4).build()?)
    ///     .build()?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    /// Trainer::builder().episodes(200).max_steps(100).build()?.train(&mut env, &mut agent, &mut (), &mut rng)?;
    /// let greedy = Trainer::builder().episodes(10).max_steps(50).build()?;
    /// let report = greedy.evaluate(&mut env, &agent, &Greedy, &mut rng)?;
    /// assert_eq!((report.episodes(), report.terminated()), (10, 10)); // the goal from every start
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// The errors of [`evaluate`](crate::evaluate), at the first episode that fails.
    pub fn evaluate<Env, E, P, U, S, Pol, R>(
        &self,
        env: &mut Env,
        agent: &Agent<E, P, U, S>,
        policy: &Pol,
        rng: &mut R,
    ) -> Result<TrainingReport>
    where
        Env: Environment,
        E: Encoder<Env::Observation>,
        U: UpdateRule,
        S: Schedule,
        Pol: Policy,
        Error: From<Pol::Error>,
        R: Rng + ?Sized,
    {
        let mut report = TrainingReport::default();
        for _ in 0..self.episodes {
            report.push(&crate::evaluate(env, agent, policy, self.max_steps, rng)?);
        }
        Ok(report)
    }

    /// Runs `agent` in `env` for the trainer's episodes, learning as
    /// [`run_episode`](crate::run_episode) does, calling `observer` after every step and
    /// every episode, until the last episode or until the observer stops it. The same seed
    /// gives the same report and the same agent as the same number of `run_episode` calls.
    ///
    /// # Errors
    ///
    /// The errors of [`run_episode`](crate::run_episode), at the first episode that fails; the
    /// agent keeps what it learned until then.
    pub fn train<Env, E, P, U, S, O, R>(
        &self,
        env: &mut Env,
        agent: &mut Agent<E, P, U, S>,
        observer: &mut O,
        rng: &mut R,
    ) -> Result<TrainingReport>
    where
        Env: Environment,
        E: Encoder<Env::Observation>,
        P: Policy,
        Error: From<P::Error>,
        U: UpdateRule,
        S: Schedule,
        O: Observer + ?Sized,
        R: Rng + ?Sized,
    {
        self.train_planned(env, agent, &mut (), observer, rng)
    }

    /// [`train`](Trainer::train) with `planner` called after every real step's update, before
    /// the agent's next choice (see [`Planner`] and [`Agent::step_planned`]): Dyna-style
    /// learning, with vsam's `DynaQPlanner` or `PrioritizedSweepingPlanner`, or a planner of
    /// the user's own. With the planner `()` it is `train`, bit for bit.
    ///
    /// ```
    /// use qlearn::{Agent, Chain, EpsilonGreedy, Planner, QTable, StepSize, Tabular, Trainer};
    /// use rand::{Rng, SeedableRng};
    /// use somrl_traits::{Constant, Transition};
    ///
    /// /// Counts the real steps it is shown.
    /// struct Count(u64);
    /// impl Planner for Count {
    ///     fn plan<R: Rng + ?Sized>(&mut self, _: &mut QTable, _: &Transition, _: &mut R) -> qlearn::Result<()> {
    ///         self.0 += 1;
    ///         Ok(())
    ///     }
    /// }
    /// let mut env = Chain::new(5, 1.0)?;
    /// let mut agent = Agent::builder()
    ///     .fixed(Tabular::new(5))
    ///     .policy(EpsilonGreedy::new(Constant::new(0.3)?)?)
    ///     .step_size(StepSize::global(Constant::new(0.5)?)?)
    ///     .gamma(0.9)
    ///     .table(QTable::builder().n_states(5).n_actions(2).build()?)
    ///     .build()?;
    /// let mut count = Count(0);
    /// let trainer = Trainer::builder().episodes(10).max_steps(100).build()?;
    /// let report = trainer.train_planned(&mut env, &mut agent, &mut count, &mut (), &mut rand::rngs::StdRng::seed_from_u64(3))?;
    /// assert_eq!(count.0, report.lengths.iter().sum::<u64>()); // once per real step
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`train`](Trainer::train), and the planner's (see [`Agent::step_planned`]).
    pub fn train_planned<Env, E, P, U, S, Pl, O, R>(
        &self,
        env: &mut Env,
        agent: &mut Agent<E, P, U, S>,
        planner: &mut Pl,
        observer: &mut O,
        rng: &mut R,
    ) -> Result<TrainingReport>
    where
        Env: Environment,
        E: Encoder<Env::Observation>,
        P: Policy,
        Error: From<P::Error>,
        U: UpdateRule,
        S: Schedule,
        Pl: Planner + ?Sized,
        O: Observer + ?Sized,
        R: Rng + ?Sized,
    {
        let mut report = TrainingReport::default();
        for episode in 0..self.episodes {
            let on_step = |step: &StepRecord| observer.on_step(episode, step);
            let ep = run_learning(
                env,
                agent,
                planner,
                self.max_steps,
                Rewards::Total,
                on_step,
                rng,
            )?;
            report.push(&ep);
            if observer.on_episode(episode, &ep).is_break() {
                report.stopped_early = episode + 1 < self.episodes;
                break;
            }
        }
        Ok(report)
    }
}
