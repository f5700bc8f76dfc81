//! An online learner: a state encoder, a policy, an update rule, a step size and a table.

use crate::AgentBuilder;
use crate::error::{Error, Result};
use crate::{Planner, QLearning, QTable, StepSize, UpdateRule};
use rand::Rng;
use somrl_traits::{
    __private::try_filled, ActionId, AdaptiveQuantizer, AnySchedule, Policy, Quantizer, Schedule,
    StateId, Transition, param,
};

/// Turns an observation into a state at learning step `t`; implemented by [`Fixed`] (any
/// [`Quantizer`]: bins, a trained SOM) and [`Adaptive`] (any [`AdaptiveQuantizer`]: an online SOM
/// that learns while it encodes, as the NXT study's QSOM and QT controllers do).
pub trait Encoder<X: ?Sized> {
    /// How many states there are now (it may grow).
    fn n_states(&self) -> usize;
    /// The state of `x` at learning step `step`.
    ///
    /// # Errors
    ///
    /// The quantizer's error, as [`Error::Encoder`].
    fn encode(&mut self, x: &X, step: u64) -> Result<StateId>;
    /// The state of `x` without learning (an adaptive quantizer does not adapt): what
    /// [`evaluate`](crate::evaluate) uses.
    ///
    /// # Errors
    ///
    /// The quantizer's error, as [`Error::Encoder`].
    fn quantize(&self, x: &X) -> Result<StateId>;
}

/// A [`Quantizer`] used as it is.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fixed<Q>(pub Q);

/// An [`AdaptiveQuantizer`] that adapts to every observation it encodes.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Adaptive<Q>(pub Q);

fn encoder_error<E: std::error::Error + Send + Sync + 'static>(e: E) -> Error {
    Error::Encoder(Box::new(e))
}

impl<X: ?Sized, Q: Quantizer<X>> Encoder<X> for Fixed<Q>
where
    Q::Error: Send + Sync + 'static,
{
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    #[inline]
    fn encode(&mut self, x: &X, _step: u64) -> Result<StateId> {
        self.0.quantize(x).map_err(encoder_error)
    }
    fn quantize(&self, x: &X) -> Result<StateId> {
        self.0.quantize(x).map_err(encoder_error)
    }
}

impl<X: ?Sized, Q: AdaptiveQuantizer<X>> Encoder<X> for Adaptive<Q>
where
    Q::Error: Send + Sync + 'static,
{
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    #[inline]
    fn encode(&mut self, x: &X, step: u64) -> Result<StateId> {
        self.0.adapt(x, step).map_err(encoder_error)
    }
    fn quantize(&self, x: &X) -> Result<StateId> {
        self.0.quantize(x).map_err(encoder_error)
    }
}

/// An online tabular learner.
///
/// Each [`step`](Agent::step) follows the NXT study's loop: encode the new observation, take the
/// reward of the last action, update Q for the last state and action, choose the next action.
/// (For [`Sarsa`](crate::Sarsa) the next action is chosen before the update, since the update
/// uses it.) The global step t counts steps from 0 and drives every schedule: the encoder's, the
/// policy's, the step size's.
///
/// ```
/// use qlearn::{Agent, EpsilonGreedy, GridWorld, QTable, Rewards, StepSize, Tabular};
/// use somrl_traits::{Constant, Environment};
/// use rand::SeedableRng;
///
/// // -1 per step, so the initial Q of 0 is optimistic and drives exploration.
/// let mut env = GridWorld::new(5, 5)?.with_goal(4, 4, 0.0)?;
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(env.n_states()))
///     .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
///     .step_size(StepSize::global(Constant::new(0.5)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(env.n_states()).n_actions(env.n_actions()).build()?)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(7);
/// for _ in 0..200 {
///     qlearn::run_episode(&mut env, &mut agent, 100, Rewards::Total, &mut rng)?;
/// }
/// // Greedy from the start: 8 steps to the far corner.
/// let path = env.greedy_path(agent.table(), 100)?;
/// assert_eq!(path.len(), 9);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Agent<E, P, U = QLearning, S = AnySchedule> {
    /// The state encoder.
    pub encoder: E,
    /// The behaviour policy.
    pub policy: P,
    /// Private: a rule with tables of its own (double Q-learning) must keep their shape in step
    /// with the agent's table, which the agent checks at construction and keeps when it grows.
    rule: U,
    step_size: StepSize<S>,
    gamma: f64,
    table: QTable,
    visits: Vec<u64>,
    step: u64,
    current: Option<(StateId, ActionId)>,
    values: Vec<f64>,
}

impl Agent<(), ()> {
    /// The builder of an agent, with one method per part (see [`AgentBuilder`]).
    ///
    /// ```
    /// use qlearn::{Agent, Greedy, QTable, StepSize, Tabular};
    /// let agent = Agent::builder()
    ///     .fixed(Tabular::new(4))
    ///     .policy(Greedy)
    ///     .step_size(StepSize::visit_count(1.0)?)
    ///     .gamma(1.0)
    ///     .table(QTable::builder().n_actions(2).build()?)
    ///     .build()?;
    /// assert_eq!(agent.table().n_actions(), 2);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn builder() -> AgentBuilder {
        AgentBuilder::default()
    }
}

impl<E, P, U: UpdateRule, S: Schedule> Agent<E, P, U, S> {
    /// An agent learning into `table` with discount `gamma` in [0, 1]: a thin wrapper over
    /// [`Agent::builder`], which names the parts. The table grows to the encoder's number of
    /// states when that is larger.
    ///
    /// # Errors
    ///
    /// The errors of [`AgentBuilder::build`]: [`Error::InvalidParameter`] for gamma outside
    /// [0, 1] or a step size whose schedule can leave (0, 1]; [`Error::TooManyStates`] when the
    /// rule's own tables or the visit counts cannot be allocated; [`Error::ShapeMismatch`] when
    /// the rule's own tables have another number of actions than `table`, or more states (a
    /// loaded double Q-learning rule).
    pub fn new(
        encoder: E,
        policy: P,
        rule: U,
        step_size: StepSize<S>,
        gamma: f64,
        table: QTable,
    ) -> Result<Self> {
        AgentBuilder::default()
            .encoder(encoder)
            .policy(policy)
            .update_rule(rule)
            .step_size(step_size)
            .gamma(gamma)
            .table(table)
            .build()
    }

    /// The agent of parts checked by [`AgentBuilder::build`] (all but the rule's shape, checked
    /// here).
    pub(crate) fn from_checked_parts(
        encoder: E,
        policy: P,
        mut rule: U,
        step_size: StepSize<S>,
        gamma: f64,
        table: QTable,
    ) -> Result<Self> {
        rule.ensure_states(table.n_states())?;
        rule.check_shape(&table)?;
        let visits = if step_size.needs_counts() {
            try_filled(table.values().len(), 0).ok_or(Error::TooManyStates)?
        } else {
            Vec::new()
        };
        Ok(Self {
            // At most QTable::MAX_ACTIONS values, and the table has at least as many.
            values: try_filled(table.n_actions(), 0.0).ok_or(Error::TooManyStates)?,
            encoder,
            policy,
            rule,
            step_size,
            gamma,
            table,
            visits,
            step: 0,
            current: None,
        })
    }

    /// The update rule (for double Q-learning, its second table).
    pub fn rule(&self) -> &U {
        &self.rule
    }

    /// The table learned so far.
    pub fn table(&self) -> &QTable {
        &self.table
    }

    /// The table, giving up the agent.
    pub fn into_table(self) -> QTable {
        self.table
    }

    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// The step size.
    pub fn step_size(&self) -> &StepSize<S> {
        &self.step_size
    }

    /// Global steps taken: the t of every schedule.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The visit count n(s, a), when the step size keeps them (else 0).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state or action beyond the
    /// table.
    pub fn visits(&self, s: StateId, a: ActionId) -> Result<u64> {
        self.table.check_state(s)?;
        self.table.check_action(a)?;
        // In range: s < n_states and a < n_actions, so the index is below the table's length.
        let i = s.index() * self.table.n_actions() + a.index();
        Ok(self.visits.get(i).copied().unwrap_or(0))
    }

    /// The values the agent acts on in state `s`, read only: the rule's (for double Q-learning
    /// the sum of both tables), or for a state beyond the table (not met while learning) the
    /// table's initial value for every action. `scratch` holds one value per action.
    pub(crate) fn acting_values<'a>(&'a self, s: StateId, scratch: &'a mut [f64]) -> &'a [f64] {
        if s.index() < self.table.n_states() {
            self.rule.action_values(&self.table, s.index(), scratch)
        } else {
            scratch.fill(self.table.initial());
            scratch
        }
    }

    #[inline(always)]
    fn grow(&mut self, n_states: usize) -> Result<()> {
        if n_states > self.table.n_states() {
            self.grow_to(n_states)
        } else {
            Ok(())
        }
    }

    /// The table, the rule's tables and the visit counts grown to `n_states` states: rare, so
    /// kept out of the step's loop (which it would otherwise crowd). The counts' and the table's
    /// memory are reserved first, then the rule's tables grown (the one step left that can
    /// fail), then the table and the counts, which can no longer fail: so a failure leaves every
    /// table's size as it was (a rule's second table one size ahead of the first would refuse
    /// every later update) and the next attempt grows everything again.
    #[cold]
    #[inline(never)]
    fn grow_to(&mut self, n_states: usize) -> Result<()> {
        let len = n_states
            .checked_mul(self.table.n_actions())
            .ok_or(Error::TooManyStates)?;
        if self.step_size.needs_counts() {
            self.visits
                .try_reserve_exact(len.saturating_sub(self.visits.len()))
                .map_err(|_| Error::TooManyStates)?;
        }
        self.table.reserve_states(n_states)?;
        self.rule.ensure_states(n_states)?;
        self.table.ensure_states(n_states)?;
        if self.step_size.needs_counts() {
            self.visits.resize(len, 0);
        }
        Ok(())
    }
}

impl<E, P, U, S> Agent<E, P, U, S>
where
    P: Policy,
    Error: From<P::Error>,
    U: UpdateRule,
    S: Schedule,
{
    fn encode<X: ?Sized>(&mut self, x: &X) -> Result<StateId>
    where
        E: Encoder<X>,
    {
        let s = self.encoder.encode(x, self.step)?;
        // An encoder whose states the table cannot hold is an error here, before any state
        // beyond the table reaches `choose` or the update.
        self.grow(self.encoder.n_states().max(s.index().saturating_add(1)))?;
        Ok(s)
    }

    #[inline(always)]
    fn choose<R: Rng + ?Sized>(&mut self, s: StateId, rng: &mut R) -> Result<ActionId> {
        let values = self
            .rule
            .action_values(&self.table, s.index(), &mut self.values);
        let a = self.policy.choose(values, self.step, rng)?;
        // A policy of the user's own could answer out of range: the update relies on it not.
        self.table.check_action(a)?;
        Ok(a)
    }

    /// The step size for the next visit of (s, a), and the index of its count (counted by
    /// the caller once the update has succeeded).
    #[inline(never)]
    fn counted_alpha(&self, s: StateId, a: ActionId) -> Result<(f64, usize)> {
        let i = s.index() * self.table.n_actions() + a.index();
        let alpha = self
            .step_size
            .alpha(self.step, self.visits[i].saturating_add(1))?;
        Ok((alpha, i))
    }

    /// Begins an episode at observation `x`; returns the first action. The rule forgets the last
    /// episode's traces, if it keeps any ([`UpdateRule::begin_episode`]).
    ///
    /// # Errors
    ///
    /// The encoder's error ([`Error::Encoder`]), [`Error::TooManyStates`] when the table cannot
    /// grow to the encoder's states, and the policy's error (an epsilon or temperature out of
    /// range, non-finite action values, an action out of range from a policy of the user's own).
    pub fn start<X: ?Sized, R: Rng + ?Sized>(&mut self, x: &X, rng: &mut R) -> Result<ActionId>
    where
        E: Encoder<X>,
    {
        let s = self.encode(x)?;
        let a = self.choose(s, rng)?;
        // A new episode: a rule with traces forgets the last one's (only once the start has
        // succeeded, so that a failed start leaves the agent as it was).
        self.rule.begin_episode();
        self.current = Some((s, a));
        Ok(a)
    }

    /// Takes the `reward` of the last action and the observation `x` it led to, learns, and
    /// returns the next action, or `None` when the episode is over (`terminated`: no value is
    /// bootstrapped from `x`; `truncated`: it is, and the episode stops all the same).
    ///
    /// # Errors
    ///
    /// [`Error::NotStarted`] before [`start`](Agent::start) or after the end of an episode,
    /// [`Error::NonFinite`] for a NaN or infinite reward, the errors of
    /// [`start`](Agent::start) for the new observation, a step size out of range
    /// ([`Error::ScheduleOutOfRange`]) and the rule's errors, among them [`Error::Overflow`]
    /// when the rewards and values overflow `f64`. On an error of the update the table and the
    /// visit counts are unchanged and the agent stays where it was (an adaptive encoder may
    /// have adapted to `x`).
    pub fn step<X: ?Sized, R: Rng + ?Sized>(
        &mut self,
        reward: f64,
        x: &X,
        terminated: bool,
        truncated: bool,
        rng: &mut R,
    ) -> Result<Option<ActionId>>
    where
        E: Encoder<X>,
    {
        self.step_planned(reward, x, terminated, truncated, &mut (), rng)
    }

    /// [`step`](Agent::step) with planning: after the update of the real step, `planner` is
    /// given the table and the real transition (see [`Planner`]), and only then is the next
    /// action chosen, on the planned values (for a rule that learns from the next action,
    /// SARSA, that action was chosen before the update, as in `step`, and planning comes after
    /// it). The step with the planner `()` is `step`, bit for bit.
    ///
    /// ```
    /// use qlearn::{Agent, Greedy, Planner, QTable, StepSize, Tabular};
    /// use rand::{Rng, SeedableRng};
    /// use somrl_traits::{ActionId, StateId, Transition};
    ///
    /// /// Makes action 1 of every state look best before each choice.
    /// struct Prefer1;
    /// impl Planner for Prefer1 {
    ///     fn plan<R: Rng + ?Sized>(&mut self, q: &mut QTable, real: &Transition, _: &mut R) -> qlearn::Result<()> {
    ///         q.set(real.next_state, ActionId::new(1), 10.0)
    ///     }
    /// }
    /// let mut agent = Agent::builder()
    ///     .fixed(Tabular::new(3))
    ///     .policy(Greedy)
    ///     .step_size(StepSize::visit_count(1.0)?)
    ///     .gamma(0.9)
    ///     .table(QTable::builder().n_states(3).n_actions(2).build()?)
    ///     .build()?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    /// let first = agent.start(&StateId::new(0), &mut rng)?;
    /// let next = agent.step_planned(0.0, &StateId::new(2), false, false, &mut Prefer1, &mut rng)?;
    /// assert_eq!(next, Some(ActionId::new(1))); // chosen after the planner wrote its values
    /// # let _ = first;
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`step`](Agent::step), and the planner's. On an error of the planner the real
    /// step's update has been made (the table holds it and whatever the planner wrote before it
    /// failed) and the agent has ended its episode: [`start`](Agent::start) begins the next.
    pub fn step_planned<X: ?Sized, Pl, R: Rng + ?Sized>(
        &mut self,
        reward: f64,
        x: &X,
        terminated: bool,
        truncated: bool,
        planner: &mut Pl,
        rng: &mut R,
    ) -> Result<Option<ActionId>>
    where
        E: Encoder<X>,
        Pl: Planner + ?Sized,
    {
        // Not `ok_or(Error::NotStarted)`: the eager error would be dropped on every step, and
        // `Error` (with boxed variants) drops through an out-of-line call (11 instructions a
        // step in the Q-learning benchmark).
        let Some((s, a)) = self.current else {
            return Err(Error::NotStarted);
        };
        param::finite_value("reward", reward)?;
        let s2 = self.encode(x)?;
        let t = Transition::new(s, a, reward, s2, terminated);
        let (alpha, count) = if self.step_size.needs_counts() {
            let (alpha, i) = self.counted_alpha(s, a)?;
            (alpha, Some(i))
        } else {
            (self.step_size.alpha(self.step, 1)?, None)
        };
        // The states come from the encoder (the table has grown to them), the actions from
        // `choose` (checked there), the reward was checked above, alpha by the step size and
        // gamma at construction: the rule need not check them again.
        let next = if terminated {
            self.rule.update_checked(
                &mut self.table,
                &t,
                None,
                alpha,
                self.gamma,
                self.step,
                rng,
            )?;
            self.plan(&t, count, planner, rng)?;
            None
        } else if self.rule.needs_next_action() {
            let a2 = self.choose(s2, rng)?;
            self.rule.update_checked(
                &mut self.table,
                &t,
                Some(a2),
                alpha,
                self.gamma,
                self.step,
                rng,
            )?;
            self.plan(&t, count, planner, rng)?;
            Some(a2)
        } else {
            self.rule.update_checked(
                &mut self.table,
                &t,
                None,
                alpha,
                self.gamma,
                self.step,
                rng,
            )?;
            self.plan(&t, count, planner, rng)?;
            Some(self.choose(s2, rng)?)
        };
        self.step += 1;
        self.current = match next {
            Some(a2) if !truncated => Some((s2, a2)),
            _ => None,
        };
        Ok(if truncated { None } else { next })
    }

    /// After a real step's update: counts the visit of the updated pair, then plans. A failed
    /// plan ends the episode (the update stays: it was made and counted).
    #[inline(always)]
    fn plan<Pl, R>(
        &mut self,
        t: &Transition,
        count: Option<usize>,
        planner: &mut Pl,
        rng: &mut R,
    ) -> Result<()>
    where
        Pl: Planner + ?Sized,
        R: Rng + ?Sized,
    {
        if let Some(i) = count {
            self.visits[i] = self.visits[i].saturating_add(1);
        }
        planner.plan(&mut self.table, t, rng).inspect_err(|_| {
            self.step += 1;
            self.current = None;
        })
    }
}
