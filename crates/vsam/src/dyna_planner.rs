//! Dyna-Q planning between real steps (Sutton and Barto, section 8.2): a model learned from
//! the real steps, and n Q-learning updates on transitions imagined with it after each.

use crate::error::{Error, Result};
use crate::{StateActionMap, TransitionModel};
use qlearn::{QLearning, QTable, UpdateRule};
use rand::{Rng, RngExt};
use somrl_traits::param::{self, ParamGuard};
use somrl_traits::{ActionId, StateId, Transition};

/// How Dyna-Q draws the (state, action) of each planning update.
///
/// ```
/// assert_eq!(vsam::DynaSampling::default(), vsam::DynaSampling::StateThenAction);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum DynaSampling {
    /// The book's tabular Dyna-Q, step (f): a state drawn uniformly from those observed, then an
    /// action drawn uniformly from those taken in it.
    #[default]
    StateThenAction,
    /// A pair drawn uniformly from the pairs taken (the offline [`DynaQ`](crate::DynaQ)'s draw):
    /// a state weighs by how many of its actions were tried.
    Pair,
}

/// A model learned from real steps, with the lists the planning draws from: the
/// [`StateActionMap`] of what was recorded, the states observed and the actions taken in each.
#[derive(Debug, Clone)]
pub(crate) struct DynaModel {
    pub map: StateActionMap,
    sampling: DynaSampling,
    /// The states whose actions were taken, in the order first met.
    states: Vec<u32>,
    /// The actions taken in each state, in the order first taken (empty for a state not met).
    actions: Vec<Vec<u32>>,
    /// The pairs taken, in the order first taken (for [`DynaSampling::Pair`]).
    pairs: Vec<usize>,
}

impl DynaModel {
    pub fn new(n_states: usize, n_actions: usize, sampling: DynaSampling) -> Result<Self> {
        crate::model::checked_pairs(n_states, n_actions)?;
        // A planner indexes states and actions as u32 (as the offline planners do): checked
        // before anything is allocated.
        if u32::try_from(n_states - 1).is_err() || u32::try_from(n_actions - 1).is_err() {
            return Err(somrl_traits::InvalidParameter::new(
                "n_states",
                n_states as f64,
                "at most 2^32 states and actions for the planners",
            )
            .into());
        }
        let map = StateActionMap::new(n_states, n_actions)?;
        let actions =
            somrl_traits::__private::try_filled(n_states, Vec::new()).ok_or(Error::EmptyModel {
                n_states,
                n_actions,
            })?;
        Ok(Self {
            map,
            sampling,
            states: Vec::new(),
            actions,
            pairs: Vec::new(),
        })
    }

    /// Records a real step; `Ok(true)` when its (state, action) was new.
    pub fn record(&mut self, t: &Transition) -> Result<bool> {
        self.map.record(t)?;
        // In range: the map accepted the pair. Indices fit u32 (checked at construction).
        let (s, a) = (t.state.index(), t.action.index());
        let taken = &mut self.actions[s];
        if taken.contains(&(a as u32)) {
            return Ok(false);
        }
        if taken.is_empty() {
            self.states.push(s as u32);
        }
        taken.push(a as u32);
        self.pairs.push(s * self.map.n_actions() + a);
        Ok(true)
    }

    /// A transition imagined with the model: a pair drawn as [`DynaSampling`] says, its outcome
    /// drawn from the model; `None` before the first real step.
    pub fn imagine<R: Rng + ?Sized>(&self, rng: &mut R) -> Option<Transition> {
        let (s, a) = match self.sampling {
            DynaSampling::StateThenAction => {
                if self.states.is_empty() {
                    return None;
                }
                let s = self.states[rng.random_range(0..self.states.len())] as usize;
                let taken = &self.actions[s];
                (s, taken[rng.random_range(0..taken.len())] as usize)
            }
            DynaSampling::Pair => {
                if self.pairs.is_empty() {
                    return None;
                }
                let p = self.pairs[rng.random_range(0..self.pairs.len())];
                let na = self.map.n_actions();
                (p / na, p % na)
            }
        };
        let (s, a) = (StateId::new(s), ActionId::new(a));
        let o = self.map.sample(s, a, rng)?;
        Some(Transition::new(s, a, o.reward, o.next, o.terminal))
    }
}

/// A vsam error as a planner's error for qlearn: a table's error as it was, any other boxed in
/// [`qlearn::Error::Planner`].
pub(crate) fn planner_error(e: Error) -> qlearn::Error {
    match e {
        Error::Qlearn(q) => q,
        other => qlearn::Error::Planner(Box::new(other)),
    }
}

/// Dyna-Q as a [`qlearn::Planner`]: called after each real step (by
/// [`Agent::step_planned`](qlearn::Agent::step_planned),
/// [`Trainer::train_planned`](qlearn::Trainer::train_planned) or a loop of the user's own), it
/// records the step in its model and makes `planning` Q-learning updates of the table on
/// transitions imagined with the model learned so far (Sutton and Barto, section 8.2, steps (e)
/// and (f) of tabular Dyna-Q). The direct update of step (d) is the agent's own (any rule: with
/// Q-learning it is the book's Dyna-Q).
///
/// Where this differs from the book: the model is the maximum-likelihood one of every real step
/// (a [`StateActionMap`]), and an imagined outcome is drawn from it; in a deterministic world
/// that is the book's "Model(S, A) <- R, S'", in a stochastic one it is the sample model the
/// book's section 8.3 discusses. A step that ended the episode is imagined as ending it too (no
/// value bootstrapped after it). Draws: with [`DynaSampling::StateThenAction`] (the default,
/// the book's) two uniform indices and the outcome's draw per update.
///
/// Cost of a call: one record in the model plus `planning` updates, each O(actions + outcomes
/// of the pair drawn). The same seed gives the same table, bit for bit.
///
/// ```
/// use qlearn::{Agent, GridWorld, QTable, StepSize, Tabular, Trainer, EpsilonGreedyRandomTies};
/// use rand::SeedableRng;
/// use somrl_traits::{Constant, Environment};
/// use vsam::DynaQPlanner;
///
/// let mut env = GridWorld::dyna_maze();
/// let (ns, na) = (env.n_states(), env.n_actions());
/// let mut agent = Agent::builder()
///     .fixed(Tabular::new(ns))
///     .policy(EpsilonGreedyRandomTies::new(Constant::new(0.1)?)?)
///     .step_size(StepSize::global(Constant::new(0.1)?)?)
///     .gamma(0.95)
///     .table(QTable::builder().n_states(ns).n_actions(na).build()?)
///     .build()?;
/// let mut planner = DynaQPlanner::builder(ns, na).alpha(0.1).gamma(0.95).planning(50).build()?;
/// let trainer = Trainer::builder().episodes(20).max_steps(10_000).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// let report = trainer.train_planned(&mut env, &mut agent, &mut planner, &mut (), &mut rng)?;
/// assert_eq!(planner.updates(), 50 * report.lengths.iter().sum::<u64>());
/// assert!(*report.lengths.last().unwrap() < 40); // 14 is the shortest path
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct DynaQPlanner {
    alpha: f64,
    gamma: f64,
    planning: usize,
    model: DynaModel,
    updates: u64,
}

/// The parameters of a [`DynaQPlanner`], checked by [`build`](DynaQPlannerBuilder::build).
///
/// Defaults (the book's Dyna maze, Example 8.1): alpha 0.1, gamma 0.95, 5 planning updates per
/// real step, [`DynaSampling::StateThenAction`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct DynaQPlannerBuilder {
    n_states: usize,
    n_actions: usize,
    alpha: f64,
    gamma: f64,
    planning: usize,
    sampling: DynaSampling,
}

impl DynaQPlanner {
    /// The parameters of a planner over `n_states x n_actions` (the agent's table's), the others
    /// at their defaults (see [`DynaQPlannerBuilder`]).
    ///
    /// ```
    /// let p = vsam::DynaQPlanner::builder(54, 4).planning(50).build()?;
    /// assert_eq!((p.planning(), p.updates()), (50, 0));
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder(n_states: usize, n_actions: usize) -> DynaQPlannerBuilder {
        DynaQPlannerBuilder {
            n_states,
            n_actions,
            alpha: 0.1,
            gamma: 0.95,
            planning: 5,
            sampling: DynaSampling::default(),
        }
    }

    /// Planning updates per real step.
    pub fn planning(&self) -> usize {
        self.planning
    }

    /// Planning updates made so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The model learned from the real steps so far.
    pub fn model(&self) -> &StateActionMap {
        &self.model.map
    }
}

impl DynaQPlannerBuilder {
    /// The step size of the planning updates, in (0, 1].
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }

    /// The discount, in [0, 1) (the agent's, for the planning to learn the same values).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// Planning updates after each real step (0: the agent alone, with a model recorded).
    pub fn planning(mut self, planning: usize) -> Self {
        self.planning = planning;
        self
    }

    /// How each planning update's pair is drawn.
    pub fn sampling(mut self, sampling: DynaSampling) -> Self {
        self.sampling = sampling;
        self
    }

    /// Checks every parameter and makes the empty model.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `alpha` outside (0, 1], `gamma` outside [0, 1), or
    /// `n_states` beyond 2^32; [`Error::EmptyModel`] for a size of 0 or a model that does not
    /// fit in memory.
    pub fn build(self) -> Result<DynaQPlanner> {
        self.check()
    }
}

/// Checks a planner's step size: in (0, 1].
pub(crate) fn check_alpha(alpha: f64) -> Result<f64> {
    Ok(param::check(
        "alpha",
        alpha,
        alpha > 0.0 && alpha <= 1.0,
        "a step size in (0, 1]",
    )?)
}

impl ParamGuard for DynaQPlannerBuilder {
    type Checked = DynaQPlanner;
    type Error = Error;

    fn check(self) -> Result<DynaQPlanner> {
        check_alpha(self.alpha)?;
        param::discount("gamma", self.gamma)?;
        Ok(DynaQPlanner {
            alpha: self.alpha,
            gamma: self.gamma,
            planning: self.planning,
            model: DynaModel::new(self.n_states, self.n_actions, self.sampling)?,
            updates: 0,
        })
    }
}

impl qlearn::Planner for DynaQPlanner {
    /// Records `real`, then makes the planning updates.
    ///
    /// # Errors
    ///
    /// [`qlearn::Error::Planner`] with the model's error for a step it cannot record (a state or
    /// action beyond the planner's sizes, an overflowing count or reward sum); the table's
    /// errors for a table smaller than the model ([`qlearn::Error::StateOutOfRange`]) or an
    /// update that would overflow ([`qlearn::Error::Overflow`]; the updates before it stay).
    fn plan<R: Rng + ?Sized>(
        &mut self,
        table: &mut QTable,
        real: &Transition,
        rng: &mut R,
    ) -> qlearn::Result<()> {
        self.model.record(real).map_err(planner_error)?;
        let mut rule = QLearning::default();
        for _ in 0..self.planning {
            if let Some(t) = self.model.imagine(rng) {
                rule.update(table, &t, None, self.alpha, self.gamma, 0, rng)?;
                self.updates += 1;
            }
        }
        Ok(())
    }
}
