//! Dyna-Q: learning from real steps and from steps imagined with the learned model.

use crate::dyna_planner::{DynaModel, DynaSampling};
use crate::error::{Error, Result};
use crate::{StateActionMap, TransitionModel, Unvisited, step_size};
use qlearn::{QLearning, QTable, StepSize, UpdateRule};
use rand::Rng;
use somrl_traits::param::{self, ParamGuard};
use somrl_traits::{ActionId, Environment, Policy, Quantizer, Schedule, StateId, Transition};

/// What a Dyna-Q run gave.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub struct DynaOutcome {
    /// The learned values.
    pub table: QTable,
    /// The model learned from the real steps.
    pub map: StateActionMap,
    /// Real steps taken.
    pub real_steps: u64,
    /// Planning updates done.
    pub planning_updates: u64,
    /// The length of every episode, in real steps.
    pub episode_lengths: Vec<u64>,
}

/// Dyna-Q (Sutton and Barto, section 8.2): for `episodes` episodes of at most `max_steps` real
/// steps each, act with `policy` on Q, apply the Q-learning update to the real step, record it in
/// the model, then make `planning` further Q-learning updates on (state, action) pairs drawn
/// uniformly from those seen, with outcomes drawn from the model ([`DynaSampling::Pair`]; the
/// book draws a state, then an action taken in it: [`DynaQPlanner`](crate::DynaQPlanner), the
/// planner a qlearn agent calls between its own steps, offers both). The table returned holds,
/// for the pairs never tried, what [`DynaQBuilder::unvisited`] says.
///
/// Built with [`DynaQ::builder`], which checks every parameter at
/// [`build`](DynaQBuilder::build); [`run`](DynaQ::run) then learns in an environment.
///
/// ```
/// use qlearn::{EpsilonGreedy, GridWorld, StepSize, Tabular};
/// use somrl_traits::Constant;
/// use vsam::DynaQ;
/// let mut env = GridWorld::new(4, 4)?.with_goal(3, 3, 1.0)?;
/// let policy = EpsilonGreedy::new(Constant::new(0.1)?)?;
/// let dyna = DynaQ::builder(StepSize::Global(Constant::new(0.5)?))
///     .gamma(0.95)
///     .planning(10)
///     .episodes(20)
///     .max_steps(200)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let out = dyna.run(&mut env, &Tabular::new(16), &policy, &mut rng)?;
/// assert_eq!(out.episode_lengths.len(), 20);
/// assert!(DynaQ::builder(StepSize::Global(Constant::new(0.5)?)).max_steps(0).build().is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DynaQ<S> {
    step_size: StepSize<S>,
    gamma: f64,
    planning: usize,
    episodes: u64,
    max_steps: u64,
    unvisited: Unvisited,
}

/// The parameters of [`DynaQ`], checked by [`build`](DynaQBuilder::build).
///
/// Defaults (Sutton and Barto's Dyna maze): gamma 0.95, 5 planning updates per real step, 50
/// episodes, at most 10,000 real steps per episode, and [`Unvisited::Pessimistic`] for the pairs
/// never tried in the returned table.
#[derive(Debug, Clone, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct DynaQBuilder<S> {
    params: DynaQ<S>,
}

impl<S> DynaQ<S> {
    /// The parameters with step size `step_size` (every value in (0, 1]; it is given the global
    /// step, real and imagined updates alike) and the others at their defaults (see
    /// [`DynaQBuilder`]).
    pub fn builder(step_size: StepSize<S>) -> DynaQBuilder<S> {
        DynaQBuilder {
            params: DynaQ {
                step_size,
                gamma: 0.95,
                planning: 5,
                episodes: 50,
                max_steps: 10_000,
                unvisited: Unvisited::default(),
            },
        }
    }
}

impl<S> DynaQBuilder<S> {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// Planning updates after each real step.
    pub fn planning(mut self, planning: usize) -> Self {
        self.params.planning = planning;
        self
    }

    /// Episodes run.
    pub fn episodes(mut self, episodes: u64) -> Self {
        self.params.episodes = episodes;
        self
    }

    /// The most real steps of an episode (>= 1).
    pub fn max_steps(mut self, max_steps: u64) -> Self {
        self.params.max_steps = max_steps;
        self
    }

    /// What the returned table holds for the pairs never tried. While learning every pair starts
    /// at Q = 0, as in the book, and a pair never tried keeps it; at the end
    /// [`Unvisited::Pessimistic`] writes the value below every learned one (so that greedy on
    /// the table picks a tried action), [`Unvisited::Ignore`] leaves the 0, and
    /// [`Unvisited::Fixed`] holds its value from the start (a pair is set to 0 when first tried),
    /// so that it takes part in the max while learning.
    pub fn unvisited(mut self, unvisited: Unvisited) -> Self {
        self.params.unvisited = unvisited;
        self
    }
}

impl<S: Schedule> DynaQBuilder<S> {
    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `unvisited` for a NaN or infinite
    /// [`Unvisited::Fixed`] value, `gamma` outside [0, 1), `max_steps` = 0, `exponent`
    /// for a visit-count exponent outside (0, 1], or `step_size` for a schedule whose
    /// [`bounds`](Schedule::bounds) leave (0, 1].
    pub fn build(self) -> Result<DynaQ<S>> {
        self.check()
    }
}

impl<S: Schedule> ParamGuard for DynaQBuilder<S> {
    type Checked = DynaQ<S>;
    type Error = Error;

    fn check(self) -> Result<DynaQ<S>> {
        let p = self.params;
        param::discount("gamma", p.gamma)?;
        param::check(
            "max_steps",
            p.max_steps as f64,
            p.max_steps > 0,
            "at least one step per episode",
        )?;
        step_size::check(&p.step_size)?;
        p.unvisited.check()?;
        Ok(p)
    }
}

impl<S: Schedule> DynaQ<S> {
    /// Runs Dyna-Q in `env`, its observations quantized by `quantizer`, acting with `policy`.
    ///
    /// # Errors
    ///
    /// [`Error::Qlearn`] or [`Error::EmptyModel`] when the table or map of
    /// `quantizer.n_states() x env.n_actions()` cannot be built; [`Error::Environment`],
    /// [`Error::Encoder`] and [`Error::Policy`] with the error of the environment, quantizer or
    /// policy; the errors of [`StateActionMap::record`] for a step it refuses (a state out of
    /// range, a non-finite reward, an overflowing count or reward sum); [`Error::Qlearn`] from a
    /// step-size schedule without bounds that leaves (0, 1] or when an update would make a
    /// Q-value non-finite; [`Error::InvalidParameter`] naming `n_states` for more than 2^32
    /// states or actions; [`Error::NonFinite`] when the pessimistic value of
    /// [`Unvisited::Pessimistic`] overflows (rewards near `-f64::MAX`).
    pub fn run<E, Q, P, R>(
        &self,
        env: &mut E,
        quantizer: &Q,
        policy: &P,
        rng: &mut R,
    ) -> Result<DynaOutcome>
    where
        E: Environment,
        E::Error: Send + Sync + 'static,
        Q: Quantizer<E::Observation> + ?Sized,
        Q::Error: Send + Sync + 'static,
        P: Policy,
        P::Error: Send + Sync + 'static,
        R: Rng + ?Sized,
    {
        let Self {
            ref step_size,
            gamma,
            planning,
            episodes,
            max_steps,
            unvisited,
        } = *self;
        let (ns, na) = (quantizer.n_states(), env.n_actions());
        let mut q = QTable::new(ns, na, unvisited.initial(false))?;
        let mut model = DynaModel::new(ns, na, DynaSampling::Pair)?;
        let mut t = 0u64;
        let mut planning_updates = 0u64;
        let mut lowest_reward = f64::INFINITY;
        // Reserve for the common case only: `episodes` is the caller's and may be huge.
        let mut lengths = Vec::with_capacity(episodes.min(1 << 16) as usize);
        let env_err = |e: E::Error| Error::Environment(Box::new(e));
        let enc_err = |e: Q::Error| Error::Encoder(Box::new(e));
        let mut rule = QLearning::default();
        for _ in 0..episodes {
            let mut s = quantizer
                .quantize(&env.reset(rng).map_err(env_err)?)
                .map_err(enc_err)?;
            let mut steps = 0;
            loop {
                let a = policy
                    .choose(q.row(s)?, t, rng)
                    .map_err(|e| Error::Policy(Box::new(e)))?;
                let out = env.step(a, rng).map_err(env_err)?;
                let s2 = quantizer.quantize(&out.observation).map_err(enc_err)?;
                let tr = Transition::new(s, a, out.reward, s2, out.terminated);
                if matches!(unvisited, Unvisited::Fixed(_)) && !model.map.is_known(s, a) {
                    q.set(s, a, 0.0)?; // tried now: no longer the fixed value
                }
                let alpha = step_size.alpha(t, 1)?;
                rule.update(&mut q, &tr, None, alpha, gamma, t, rng)?;
                model.record(&tr)?;
                lowest_reward = lowest_reward.min(tr.reward);
                for _ in 0..planning {
                    if let Some(imagined) = model.imagine(rng) {
                        rule.update(&mut q, &imagined, None, alpha, gamma, t, rng)?;
                        planning_updates += 1;
                    }
                }
                t += 1;
                steps += 1;
                s = s2;
                if out.done() || steps >= max_steps {
                    break;
                }
            }
            lengths.push(steps);
        }
        let known: Vec<bool> = (0..ns * na)
            .map(|p| {
                model
                    .map
                    .is_known(StateId::new(p / na), ActionId::new(p % na))
            })
            .collect();
        let mut values = q.values().to_vec();
        unvisited.finish(&mut values, &known, gamma, || lowest_reward)?;
        Ok(DynaOutcome {
            table: QTable::from_values(na, 0.0, values)?,
            map: model.map,
            real_steps: t,
            planning_updates,
            episode_lengths: lengths,
        })
    }
}

/// Dyna-Q with positional parameters: a thin wrapper of [`DynaQ`] (prefer the builder: its
/// named parameters cannot be swapped).
///
/// # Errors
///
/// Those of [`DynaQBuilder::build`] and [`DynaQ::run`].
// Why nine arguments: the positional form kept for its callers; new code uses the builder.
#[allow(clippy::too_many_arguments)]
pub fn dyna_q<E, Q, P, S, R>(
    env: &mut E,
    quantizer: &Q,
    policy: &P,
    step_size: &StepSize<S>,
    gamma: f64,
    planning: usize,
    episodes: u64,
    max_steps: u64,
    rng: &mut R,
) -> Result<DynaOutcome>
where
    E: Environment,
    E::Error: Send + Sync + 'static,
    Q: Quantizer<E::Observation> + ?Sized,
    Q::Error: Send + Sync + 'static,
    P: Policy,
    P::Error: Send + Sync + 'static,
    S: Schedule,
    R: Rng + ?Sized,
{
    DynaQ::builder(step_size.as_ref())
        .gamma(gamma)
        .planning(planning)
        .episodes(episodes)
        .max_steps(max_steps)
        .build()?
        .run(env, quantizer, policy, rng)
}
