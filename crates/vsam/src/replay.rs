//! Offline Q-learning by replaying a model, as the VSAM paper learns on its map.

use crate::error::{Error, Result};
use crate::model::{TransitionModel, n_pairs};
use crate::{Report, Unvisited, step_size};
use qlearn::{QTable, StepSize};
use rand::{Rng, RngExt};
use somrl_traits::param::{self, ParamGuard};
use somrl_traits::{ActionId, AnySchedule, InvalidParameter, Schedule, StateId};

/// Offline Q-learning per the VSAM paper's eq. 6 and its algorithm: repeatedly take a state, select
/// an action at random (among the actions recorded from it), draw the next state and reward from
/// the model, and renew Q(s, a) <- Q(s, a) + alpha (r + gamma max_b Q(s', b) - Q(s, a)).
///
/// The state of each update is drawn uniformly from the states with a recorded action (the
/// recorded transitions, replayed in random order; the paper does not say more). Unvisited pairs
/// are valued as [`unvisited`](ReplayQLearningBuilder::unvisited) says. Stops after
/// `max_updates` updates, or once the largest change over a window of 10 x (known pairs)
/// updates is below `tolerance`.
///
/// Built with [`ReplayQLearning::builder`], which checks every parameter at
/// [`build`](ReplayQLearningBuilder::build); [`run`](ReplayQLearning::run) then plans on a model.
///
/// ```
/// use vsam::{ExplicitModel, Outcome, ReplayQLearning};
/// use qlearn::StepSize;
/// use somrl_traits::{ActionId, Constant, StateId};
/// let mut m = ExplicitModel::new(2, 1)?;
/// let o = |n, r, t| vec![Outcome::new(StateId::new(n), 1.0, r, t)];
/// m.set(StateId::new(0), ActionId::new(0), o(1, 0.0, false))?;
/// m.set(StateId::new(1), ActionId::new(0), o(1, -1.0, true))?;
/// let planner = ReplayQLearning::builder()
///     .gamma(0.5)
///     .step_size(StepSize::Global(Constant::new(1.0)?))
///     .max_updates(10_000)
///     .tolerance(1e-12)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let (q, _) = planner.run(&m, &mut rng)?;
/// assert_eq!(q.values(), &[-0.5, -1.0]);
/// // Parameters are checked when the planner is built, not at its first update.
/// assert!(ReplayQLearning::builder().gamma(1.0).build().is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayQLearning<S = AnySchedule> {
    gamma: f64,
    step_size: StepSize<S>,
    max_updates: u64,
    tolerance: f64,
    unvisited: Unvisited,
    reward: ReplayReward,
}

/// The parameters of [`ReplayQLearning`], checked by [`build`](ReplayQLearningBuilder::build).
///
/// Defaults: gamma 0.9, step size 1 / n(s, a)^0.8 (a visit-count step size that satisfies the
/// Robbins-Monro conditions, the VSAM reproduction's), 1,000,000 updates at most, tolerance
/// 1e-9, [`Unvisited::Pessimistic`], [`ReplayReward::Transition`].
#[derive(Debug, Clone, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ReplayQLearningBuilder<S = AnySchedule> {
    params: ReplayQLearning<S>,
}

impl ReplayQLearning {
    /// The parameters at their defaults (see [`ReplayQLearningBuilder`]).
    ///
    /// ```
    /// let planner = vsam::ReplayQLearning::builder().gamma(0.95).build()?;
    /// assert_eq!(planner.gamma(), 0.95);
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder() -> ReplayQLearningBuilder {
        ReplayQLearningBuilder {
            params: ReplayQLearning {
                gamma: 0.9,
                step_size: StepSize::VisitCount { exponent: 0.8 },
                max_updates: 1_000_000,
                tolerance: 1e-9,
                unvisited: Unvisited::default(),
                reward: ReplayReward::default(),
            },
        }
    }
}

impl<S> ReplayQLearningBuilder<S> {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// The step size alpha of each update (every value in (0, 1]).
    pub fn step_size<S2>(self, step_size: StepSize<S2>) -> ReplayQLearningBuilder<S2> {
        let p = self.params;
        ReplayQLearningBuilder {
            params: ReplayQLearning {
                gamma: p.gamma,
                step_size,
                max_updates: p.max_updates,
                tolerance: p.tolerance,
                unvisited: p.unvisited,
                reward: p.reward,
            },
        }
    }

    /// The most updates made.
    pub fn max_updates(mut self, max_updates: u64) -> Self {
        self.params.max_updates = max_updates;
        self
    }

    /// Stop once the largest change over a window of 10 x (known pairs) updates is below this
    /// (finite, >= 0; 0 makes every one of `max_updates` updates).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.params.tolerance = tolerance;
        self
    }

    /// How pairs never recorded are valued.
    pub fn unvisited(mut self, unvisited: Unvisited) -> Self {
        self.params.unvisited = unvisited;
        self
    }

    /// Which reward each update takes ([`ReplayReward::NodeSlot`] is the VSAM paper's form).
    pub fn reward(mut self, reward: ReplayReward) -> Self {
        self.params.reward = reward;
        self
    }
}

impl<S: Schedule> ReplayQLearningBuilder<S> {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `gamma` outside [0, 1), `tolerance` negative or
    /// not finite, `unvisited` for a NaN or infinite [`Unvisited::Fixed`] value, `exponent` for a
    /// visit-count exponent outside (0, 1], or `step_size` for a schedule whose
    /// [`bounds`](Schedule::bounds) leave (0, 1].
    pub fn build(self) -> Result<ReplayQLearning<S>> {
        self.check()
    }
}

impl<S: Schedule> ParamGuard for ReplayQLearningBuilder<S> {
    type Checked = ReplayQLearning<S>;
    type Error = Error;

    fn check(self) -> Result<ReplayQLearning<S>> {
        let p = self.params;
        param::discount("gamma", p.gamma)?;
        param::check(
            "tolerance",
            p.tolerance,
            p.tolerance >= 0.0 && p.tolerance.is_finite(),
            "a finite tolerance >= 0",
        )?;
        p.unvisited.check()?;
        step_size::check(&p.step_size)?;
        Ok(p)
    }
}

impl<S: Schedule> ReplayQLearning<S> {
    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Plans on `model`: the learned table and how the run went.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] for a model whose sizes overflow, [`Error::NothingToLearn`] when
    /// the model knows no pair, [`Error::StateOutOfRange`] for a model that draws a next state
    /// beyond it, [`Error::InvalidParameter`] naming `reward` with [`ReplayReward::NodeSlot`]
    /// if the model keeps no reward slot for a next state it records (an
    /// [`ExplicitModel`](crate::ExplicitModel) keeps none), [`Error::NonFinite`] when the
    /// pessimistic value of [`Unvisited::Pessimistic`] overflows (rewards near `-f64::MAX`),
    /// [`Error::Qlearn`] from a step-size schedule without bounds that leaves (0, 1] or when a
    /// Q-value is not finite (rewards so large that r + gamma Q overflows).
    pub fn run<M, R>(&self, model: &M, rng: &mut R) -> Result<(QTable, Report)>
    where
        M: TransitionModel + ?Sized,
        R: Rng + ?Sized,
    {
        let Self {
            gamma,
            ref step_size,
            max_updates,
            tolerance,
            unvisited,
            reward,
        } = *self;
        let (ns, na) = (model.n_states(), model.n_actions());
        let known: Vec<bool> = (0..n_pairs(model)?)
            .map(|p| model.is_known(StateId::new(p / na), ActionId::new(p % na)))
            .collect();
        let states: Vec<usize> = (0..ns)
            .filter(|s| known[s * na..(s + 1) * na].contains(&true))
            .collect();
        if states.is_empty() {
            return Err(Error::NothingToLearn(
                "the model knows no (state, action) pair",
            ));
        }
        let n_known = known.iter().filter(|k| **k).count() as u64;
        let window = n_known.saturating_mul(10);
        let mut q: Vec<f64> = known.iter().map(|k| unvisited.initial(*k)).collect();
        let mut visits = vec![0u64; ns * na];
        let mut report = Report {
            sweeps: 0,
            updates: 0,
            last_max_change: f64::INFINITY,
            converged: false,
        };
        let mut window_max: f64 = 0.0;
        let mut acts = Vec::with_capacity(na);
        while report.updates < max_updates {
            let s = states[rng.random_range(0..states.len())];
            acts.clear();
            acts.extend((0..na).filter(|a| known[s * na + a]));
            let a = acts[rng.random_range(0..acts.len())];
            let Some(o) = model.sample(StateId::new(s), ActionId::new(a), rng) else {
                continue;
            };
            let p = s * na + a;
            visits[p] += 1;
            let alpha = step_size.alpha(report.updates, visits[p])?;
            let n = o.next.index();
            if n >= ns {
                // A user's model that breaks the trait's contract; it would index past the values.
                return Err(Error::StateOutOfRange {
                    state: n,
                    n_states: ns,
                });
            }
            let r = match reward {
                ReplayReward::Transition => o.reward,
                ReplayReward::NodeSlot => {
                    model.reward_slot(o.next).ok_or(InvalidParameter::new(
                        "reward",
                        n as f64,
                        "a model that keeps a reward slot for every next state it records \
                     (value: the state without one)",
                    ))?
                }
            };
            let future = if o.terminal {
                0.0
            } else {
                unvisited.state_value(&q[n * na..(n + 1) * na], &known[n * na..(n + 1) * na])
            };
            let change = alpha * (r + gamma * future - q[p]);
            q[p] += change;
            window_max = window_max.max(change.abs());
            report.updates += 1;
            if report.updates.is_multiple_of(window) {
                report.last_max_change = window_max;
                if window_max < tolerance {
                    report.converged = true;
                    break;
                }
                window_max = 0.0;
            }
        }
        unvisited.finish(&mut q, &known, gamma, || lowest_reward(model, reward))?;
        Ok((QTable::from_values(na, 0.0, q)?, report))
    }
}

/// The least reward an update can take from `model`: over the outcomes of every known pair,
/// their reward or the reward slot of their next state (those that have one).
fn lowest_reward<M: TransitionModel + ?Sized>(model: &M, reward: ReplayReward) -> f64 {
    let mut low = f64::INFINITY;
    for s in 0..model.n_states() {
        for a in 0..model.n_actions() {
            for o in model.outcomes(StateId::new(s), ActionId::new(a)) {
                let r = match reward {
                    ReplayReward::Transition => Some(o.reward),
                    ReplayReward::NodeSlot => model.reward_slot(o.next),
                };
                low = r.map_or(low, |r| low.min(r));
            }
        }
    }
    low
}

/// Which reward an offline update takes for a drawn outcome (s, a) -> s'.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ReplayReward {
    /// The outcome's own reward: for a [`StateActionMap`](crate::StateActionMap), the mean
    /// reward of the (s, a, s') transitions recorded (the default, and the form of
    /// [`replay_q_learning`]).
    #[default]
    Transition,
    /// The reward slot of the next node ([`TransitionModel::reward_slot`] of s'): the VSAM paper's
    /// one reward slot per node (its Table 1) and its algorithm's "r <- immediate reward in s'".
    /// For a map, that is the mean reward of every arrival in s', whatever the state and action
    /// it came from.
    NodeSlot,
}

/// Offline Q-learning with positional parameters: a thin wrapper of [`ReplayQLearning`] (prefer
/// the builder: its named parameters cannot be swapped), with [`ReplayReward::Transition`].
///
/// ```
/// use vsam::{ExplicitModel, Outcome, Unvisited, replay_q_learning};
/// use qlearn::StepSize;
/// use somrl_traits::{ActionId, Constant, StateId};
/// let mut m = ExplicitModel::new(2, 1)?;
/// let o = |n, r, t| vec![Outcome::new(StateId::new(n), 1.0, r, t)];
/// m.set(StateId::new(0), ActionId::new(0), o(1, 0.0, false))?;
/// m.set(StateId::new(1), ActionId::new(0), o(1, -1.0, true))?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let (q, _) = replay_q_learning(&m, 0.5, &StepSize::Global(Constant::new(1.0)?), 10_000, 1e-12, Unvisited::Ignore, &mut rng)?;
/// assert_eq!(q.values(), &[-0.5, -1.0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// Those of [`ReplayQLearningBuilder::build`] and [`ReplayQLearning::run`].
pub fn replay_q_learning<M, S, R>(
    model: &M,
    gamma: f64,
    step_size: &StepSize<S>,
    max_updates: u64,
    tolerance: f64,
    unvisited: Unvisited,
    rng: &mut R,
) -> Result<(QTable, Report)>
where
    M: TransitionModel + ?Sized,
    S: Schedule,
    R: Rng + ?Sized,
{
    replay_q_learning_rewarded(
        model,
        gamma,
        step_size,
        max_updates,
        tolerance,
        unvisited,
        ReplayReward::Transition,
        rng,
    )
}

/// [`replay_q_learning`] with the reward of each update chosen by `reward`
/// ([`ReplayReward::NodeSlot`] is the VSAM paper's form): a thin wrapper of
/// [`ReplayQLearning`] (prefer the builder). With [`ReplayReward::Transition`] it is
/// [`replay_q_learning`], bit for bit.
///
/// ```
/// use vsam::{ReplayReward, StateActionMap, Unvisited, replay_q_learning_rewarded};
/// use qlearn::StepSize;
/// use somrl_traits::{ActionId, Constant, StateId, Transition};
/// // State 1 is reached twice: once touching (-1) from state 0, once not (0) from state 2.
/// let mut map = StateActionMap::new(3, 1)?;
/// let t = |s, r, n| Transition::new(StateId::new(s), ActionId::new(0), r, StateId::new(n), true);
/// map.record(&t(0, -1.0, 1))?;
/// map.record(&t(2, 0.0, 1))?;
/// let alpha = StepSize::Global(Constant::new(1.0)?);
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let (q, _) = replay_q_learning_rewarded(&map, 0.9, &alpha, 1_000, 0.0, Unvisited::Ignore, ReplayReward::NodeSlot, &mut rng)?;
/// assert_eq!((q.values()[0], q.values()[2]), (-0.5, -0.5)); // both take state 1's slot, -1/2
/// let (q, _) = replay_q_learning_rewarded(&map, 0.9, &alpha, 1_000, 0.0, Unvisited::Ignore, ReplayReward::Transition, &mut rng)?;
/// assert_eq!((q.values()[0], q.values()[2]), (-1.0, 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// Those of [`ReplayQLearningBuilder::build`] and [`ReplayQLearning::run`].
// Why eight arguments: replay_q_learning's seven and the reward source, kept for the callers
// of the positional form; new code uses the builder.
#[allow(clippy::too_many_arguments)]
pub fn replay_q_learning_rewarded<M, S, R>(
    model: &M,
    gamma: f64,
    step_size: &StepSize<S>,
    max_updates: u64,
    tolerance: f64,
    unvisited: Unvisited,
    reward: ReplayReward,
    rng: &mut R,
) -> Result<(QTable, Report)>
where
    M: TransitionModel + ?Sized,
    S: Schedule,
    R: Rng + ?Sized,
{
    ReplayQLearning::builder()
        .gamma(gamma)
        .step_size(step_size.as_ref())
        .max_updates(max_updates)
        .tolerance(tolerance)
        .unvisited(unvisited)
        .reward(reward)
        .build()?
        .run(model, rng)
}
