//! Q-learning over a soft encoding: the values of neighbouring states are shared, each state's
//! update weighted by the observation's membership in it (soft state aggregation).

use crate::episode::{Actor, Episode, Rewards, check_run, run_actor};
use crate::error::{Error, Result};
use crate::table::{max_of, reserve_to};
use crate::update::{check_discount, check_update};
use crate::{AgentBuilder, QLearning, QTable, StepSize};
use rand::Rng;
use somrl_traits::{
    __private::try_filled, ActionId, AnySchedule, Environment, InvalidParameter, NonFinite, Policy,
    Schedule, SoftQuantizer, StateId, Step, param,
};

/// An online Q-learner over a [`SoftQuantizer`]: soft state aggregation (Singh, Jaakkola and
/// Jordan, "Reinforcement learning with soft state aggregation", NIPS 7, 1995), which is
/// Q-learning with the memberships mu_s(x) as the features of a linear value function
/// (Sutton and Barto, *Reinforcement Learning*, 2nd ed., 2018, sections 9.5 and 10.1: the
/// semi-gradient update with Watkins's target).
///
/// - Action values are membership-weighted sums of the table: Q(x, a) = sum_s mu_s(x) q(s, a).
/// - After action a in x, reward r and observation x':
///   delta = r + gamma max_a' Q(x', a') - Q(x, a) (r - Q(x, a) when x' is terminal), and every
///   state moves by its share: q(s, a) += alpha mu_s(x) delta.
///
/// With one-hot memberships it is tabular Q-learning exactly ([`crate::Agent`] with
/// [`QLearning`](crate::QLearning)'s incremental form, bit for bit). It is also the fuzzy
/// Q-learning of Glorennec and Jouffe (1997) with one discrete action shared by all states
/// (theirs draws an action per fuzzy rule and blends them, for continuous actions); that
/// per-rule choice is not implemented. The step size is a global schedule: visit counts are not
/// defined for states visited in part ([`StepSize::VisitCount`] is refused).
///
/// Each step costs O(states x actions) beyond the encoding, and allocates nothing (but the
/// first, which sizes the membership buffers to the quantizer's states).
///
/// ```
/// use qlearn::{EpsilonGreedy, QTable, Rewards, SoftAgent, StepSize};
/// use somrl_traits::{Constant, Quantizer, SoftQuantizer, StateId};
/// use rand::SeedableRng;
///
/// // A chain 0..5 whose readings are shared between the two nearest of 5 states.
/// struct Ramp;
/// impl Quantizer<f64> for Ramp {
///     type Error = std::convert::Infallible;
///     fn n_states(&self) -> usize { 5 }
///     fn quantize(&self, x: &f64) -> Result<StateId, Self::Error> {
///         Ok(StateId::new(x.round().clamp(0.0, 4.0) as usize))
///     }
/// }
/// impl SoftQuantizer<f64> for Ramp {
///     fn memberships(&self, x: &f64, out: &mut [f64]) -> Result<StateId, Self::Error> {
///         let x = x.clamp(0.0, 4.0);
///         let (i, f) = (x.floor() as usize, x - x.floor());
///         out.fill(0.0);
///         out[i] += 1.0 - f;
///         out[(i + 1).min(4)] += f;
///         self.quantize(&x)
///     }
/// }
///
/// let mut agent = SoftAgent::builder()
///     .quantizer(Ramp)
///     .policy(EpsilonGreedy::new(Constant::new(0.1)?)?)
///     .step_size(StepSize::global(Constant::new(0.5)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_actions(2).build()?)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// let a = agent.start(&0.5, &mut rng)?;
/// agent.step(1.0, &1.5, false, false, &mut rng)?;
/// // Half of the update went to state 0, half to state 1.
/// let (q0, q1) = (agent.table().get(StateId::new(0), a)?, agent.table().get(StateId::new(1), a)?);
/// assert_eq!(q0, q1);
/// assert!(q0 > 0.0);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct SoftAgent<Q, P, S = AnySchedule> {
    /// The soft state encoder.
    pub quantizer: Q,
    /// The behaviour policy.
    pub policy: P,
    step_size: StepSize<S>,
    gamma: f64,
    table: QTable,
    step: u64,
    current: Option<ActionId>,
    /// The memberships of the current observation, and of the next.
    mu: Vec<f64>,
    mu_next: Vec<f64>,
    values: Vec<f64>,
}

impl SoftAgent<(), ()> {
    /// The builder of a soft agent, one method per part (see [`SoftAgentBuilder`]).
    pub fn builder() -> SoftAgentBuilder {
        SoftAgentBuilder {
            parts: AgentBuilder::default(),
        }
    }
}

impl<Q, P, S> SoftAgent<Q, P, S> {
    /// The table learned so far: q(s, a) for each state of the quantizer.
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

    /// Global steps taken: the t of every schedule.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The action values Q(x, a) = sum_s mu_s q(s, a) of memberships `mu`, into `out`.
    fn blend(table: &QTable, mu: &[f64], out: &mut [f64]) {
        out.fill(0.0);
        for (s, &m) in mu.iter().enumerate() {
            if m > 0.0 {
                for (o, q) in out.iter_mut().zip(table.row_unchecked(s)) {
                    *o += m * q;
                }
            }
        }
    }
}

/// Checks a quantizer's memberships: finite, at least 0, summing to 1 within 1e-9.
fn check_memberships(mu: &[f64]) -> Result<()> {
    let mut sum = 0.0;
    for (i, &m) in mu.iter().enumerate() {
        param::finite_value("memberships", m).map_err(|_| NonFinite::at("memberships", i, m))?;
        if m < 0.0 {
            return Err(InvalidParameter::new("memberships", m, "memberships >= 0").into());
        }
        sum += m;
    }
    let ok = (sum - 1.0).abs() <= 1e-9;
    param::check("memberships", sum, ok, "memberships summing to 1")?;
    Ok(())
}

impl<Q, P, S> SoftAgent<Q, P, S>
where
    P: Policy,
    Error: From<P::Error>,
    S: Schedule,
{
    /// Encodes `x` into `mu_next` (checked), returning its hard state.
    fn encode<X: ?Sized>(&mut self, x: &X) -> Result<StateId>
    where
        Q: SoftQuantizer<X>,
        Q::Error: Send + Sync + 'static,
    {
        let n = self.quantizer.n_states();
        if n != self.mu_next.len() {
            self.grow(n)?;
        }
        let s = self
            .quantizer
            .memberships(x, &mut self.mu_next)
            .map_err(|e| Error::Encoder(Box::new(e)))?;
        check_memberships(&self.mu_next)?;
        Ok(s)
    }

    /// The membership buffers and the table grown to `n` states (at the first observation, or
    /// when the quantizer has grown): rare, so out of the step's loop. The current memberships
    /// keep their values (a new state has none).
    #[cold]
    fn grow(&mut self, n: usize) -> Result<()> {
        if n < self.mu_next.len() {
            return Err(Error::ShapeMismatch(
                "the soft quantizer has fewer states than before",
            ));
        }
        for buffer in [&mut self.mu, &mut self.mu_next] {
            reserve_to(buffer, n)?;
        }
        self.table.ensure_states(n)?;
        self.mu.resize(n, 0.0);
        self.mu_next.resize(n, 0.0);
        Ok(())
    }

    fn choose<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<ActionId> {
        Self::blend(&self.table, &self.mu_next, &mut self.values);
        let a = self.policy.choose(&self.values, self.step, rng)?;
        self.table.check_action(a)?;
        Ok(a)
    }

    /// Begins an episode at observation `x`; returns the first action.
    ///
    /// # Errors
    ///
    /// The quantizer's error ([`Error::Encoder`]); [`Error::NonFinite`] or
    /// [`Error::InvalidParameter`] (named `memberships`) for memberships that are not finite,
    /// negative or do not sum to 1; the policy's errors.
    pub fn start<X: ?Sized, R: Rng + ?Sized>(&mut self, x: &X, rng: &mut R) -> Result<ActionId>
    where
        Q: SoftQuantizer<X>,
        Q::Error: Send + Sync + 'static,
    {
        self.encode(x)?;
        let a = self.choose(rng)?;
        std::mem::swap(&mut self.mu, &mut self.mu_next);
        self.current = Some(a);
        Ok(a)
    }

    /// Takes the `reward` of the last action and the observation `x` it led to, learns, and
    /// returns the next action, or `None` when the episode is over (`terminated`: nothing is
    /// bootstrapped from `x`; `truncated`: it is, and the episode stops all the same).
    ///
    /// # Errors
    ///
    /// [`Error::NotStarted`] before [`start`](Self::start) or after an episode's end;
    /// [`Error::NonFinite`] for a NaN or infinite reward; the errors of
    /// [`start`](Self::start) for `x`; [`Error::ScheduleOutOfRange`] for a step size out of
    /// (0, 1]; [`Error::Overflow`] when the rewards and values overflow `f64`. On any of these
    /// the table is unchanged and the agent stays where it was. The policy's errors for the next
    /// action (as [`Agent::step`](crate::Agent::step)'s, e.g. [`Error::NonFinite`] when the
    /// blended values of `x` overflow once the update is made) come after the update is
    /// written: the table keeps it, and the agent stays at the last action.
    pub fn step<X: ?Sized, R: Rng + ?Sized>(
        &mut self,
        reward: f64,
        x: &X,
        terminated: bool,
        truncated: bool,
        rng: &mut R,
    ) -> Result<Option<ActionId>>
    where
        Q: SoftQuantizer<X>,
        Q::Error: Send + Sync + 'static,
    {
        let a = self.current.ok_or(Error::NotStarted)?;
        param::finite_value("reward", reward)?;
        let alpha = self.step_size.alpha(self.step, 1)?;
        self.encode(x)?;
        let target = if terminated {
            reward
        } else {
            Self::blend(&self.table, &self.mu_next, &mut self.values);
            reward + self.gamma * max_of(&self.values)
        };
        Self::blend(&self.table, &self.mu, &mut self.values);
        let td = target - self.values[a.index()];
        // Every new value is checked before any is written, so an overflow changes nothing.
        for (s, &m) in self.mu.iter().enumerate() {
            if m > 0.0 {
                let q = self.table.row_unchecked(s)[a.index()];
                check_update(target, td, q + alpha * m * td)?;
            }
        }
        for (s, &m) in self.mu.iter().enumerate() {
            if m > 0.0 {
                let e = self.table.entry_mut(s, a.index());
                *e += alpha * m * td;
            }
        }
        let next = if terminated {
            None
        } else {
            Some(self.choose(rng)?)
        };
        std::mem::swap(&mut self.mu, &mut self.mu_next);
        self.step += 1;
        self.current = next.filter(|_| !truncated);
        Ok(if truncated { None } else { next })
    }
}

/// The parts of a [`SoftAgent`], named; made by [`SoftAgent::builder`], checked at
/// [`build`](Self::build).
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build()`"]
pub struct SoftAgentBuilder<Q = (), P = (), S = AnySchedule> {
    /// The parts given so far, collected as an [`AgentBuilder`] collects an agent's (the
    /// quantizer in the encoder's place; the update rule is not used).
    parts: AgentBuilder<Q, P, QLearning, S>,
}

impl<Q, P, S> SoftAgentBuilder<Q, P, S> {
    /// The soft state encoder: any [`SoftQuantizer`] (`som_core::SoftSom`). Required.
    pub fn quantizer<Q2>(self, quantizer: Q2) -> SoftAgentBuilder<Q2, P, S> {
        SoftAgentBuilder {
            parts: self.parts.encoder(quantizer),
        }
    }

    /// The behaviour policy, choosing from the blended values Q(x, .). Required.
    pub fn policy<P2>(self, policy: P2) -> SoftAgentBuilder<Q, P2, S> {
        SoftAgentBuilder {
            parts: self.parts.policy(policy),
        }
    }

    /// The step size alpha: a [`StepSize::Global`] schedule. Required.
    pub fn step_size<S2>(self, step_size: StepSize<S2>) -> SoftAgentBuilder<Q, P, S2> {
        SoftAgentBuilder {
            parts: self.parts.step_size(step_size),
        }
    }

    /// The discount gamma, in [0, 1]. Required.
    pub fn gamma(self, gamma: f64) -> Self {
        Self {
            parts: self.parts.gamma(gamma),
        }
    }

    /// The table to learn into (its actions and initial value; it grows to the quantizer's
    /// states). Required.
    pub fn table(self, table: QTable) -> Self {
        Self {
            parts: self.parts.table(table),
        }
    }

    /// The agent, once every part is checked.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] naming the first part not given; [`Error::InvalidParameter`] for
    /// gamma outside [0, 1], a step size that can leave (0, 1], or one from visit counts (named
    /// `step_size`). The table grows to the quantizer's states at the first observation
    /// ([`Error::TooManyStates`] there if it cannot).
    pub fn build(self) -> Result<SoftAgent<Q, P, S>>
    where
        S: Schedule,
    {
        let (quantizer, policy, step_size, gamma, table) = self.parts.into_parts();
        let missing = |part| Error::MissingPart { part };
        let quantizer = quantizer.ok_or(missing("quantizer"))?;
        let policy = policy.ok_or(missing("policy"))?;
        let step_size = step_size.ok_or(missing("step_size"))?;
        let gamma = check_discount(gamma.ok_or(missing("gamma"))?)?;
        let table = table.ok_or(missing("table"))?;
        step_size.check()?;
        if let StepSize::VisitCount { exponent } = step_size {
            let msg = "a global schedule (visit counts are not defined for soft states)";
            return Err(InvalidParameter::new("step_size", exponent, msg).into());
        }
        Ok(SoftAgent {
            mu: Vec::new(),
            mu_next: Vec::new(),
            // At most QTable::MAX_ACTIONS values.
            values: try_filled(table.n_actions(), 0.0).ok_or(Error::TooManyStates)?,
            quantizer,
            policy,
            step_size,
            gamma,
            table,
            step: 0,
            current: None,
        })
    }
}

/// A soft agent learning from every step of an episode.
struct SoftLearner<'a, Q, P, S>(&'a mut SoftAgent<Q, P, S>);

impl<O, Q, P, S> Actor<O> for SoftLearner<'_, Q, P, S>
where
    Q: SoftQuantizer<O>,
    Q::Error: Send + Sync + 'static,
    P: Policy,
    Error: From<P::Error>,
    S: Schedule,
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
        let truncated = out.truncated || stop;
        self.0
            .step(out.reward, &out.observation, out.terminated, truncated, rng)
    }
}

impl<Q, P, S> SoftAgent<Q, P, S>
where
    P: Policy,
    Error: From<P::Error>,
    S: Schedule,
{
    /// Runs the agent in `env` for one episode of at most `max_steps` steps, learning as it
    /// goes: [`run_episode`](crate::run_episode) for a soft agent.
    ///
    /// ```
    /// use qlearn::{Chain, Greedy, QTable, Rewards, SoftAgent, StepSize, Tabular};
    /// use somrl_traits::{Constant, Quantizer, SoftQuantizer, StateId};
    /// use rand::SeedableRng;
    ///
    /// // A chain's states, each all in itself: tabular Q-learning.
    /// struct OneHot;
    /// impl Quantizer<StateId> for OneHot {
    ///     type Error = std::convert::Infallible;
    ///     fn n_states(&self) -> usize { 3 }
    ///     fn quantize(&self, s: &StateId) -> Result<StateId, Self::Error> { Ok(*s) }
    /// }
    /// impl SoftQuantizer<StateId> for OneHot {
    ///     fn memberships(&self, s: &StateId, out: &mut [f64]) -> Result<StateId, Self::Error> {
    ///         out.fill(0.0);
    ///         out[s.index()] = 1.0;
    ///         Ok(*s)
    ///     }
    /// }
    ///
    /// let mut env = Chain::new(3, 1.0)?; // action 1 moves right; the last state pays 1
    /// let mut agent = SoftAgent::builder()
    ///     .quantizer(OneHot)
    ///     .policy(Greedy)
    ///     .step_size(StepSize::global(Constant::new(0.5)?)?)
    ///     .gamma(0.9)
    ///     .table(QTable::builder().n_actions(2).initial_value(1.0).build()?)
    ///     .build()?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    /// let ep = agent.run_episode(&mut env, 50, Rewards::Total, &mut rng)?;
    /// assert_eq!(agent.steps(), ep.steps);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`run_episode`](crate::run_episode), with the errors of [`start`](Self::start) and
    /// [`step`](Self::step).
    pub fn run_episode<Env, R>(
        &mut self,
        env: &mut Env,
        max_steps: u64,
        rewards: Rewards,
        rng: &mut R,
    ) -> Result<Episode>
    where
        Env: Environment,
        Q: SoftQuantizer<Env::Observation>,
        Q::Error: Send + Sync + 'static,
        R: Rng + ?Sized,
    {
        check_run(env, self.table.n_actions(), max_steps)?;
        run_actor(env, &mut SoftLearner(self), max_steps, rewards, |_| {}, rng)
    }
}
