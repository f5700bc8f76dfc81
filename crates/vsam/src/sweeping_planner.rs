//! Prioritized sweeping between real steps (Sutton and Barto, section 8.4): the model learned
//! so far, a queue of the pairs whose values would change most, and at most n updates from it
//! after each real step.

use crate::dyna_planner::{check_alpha, planner_error};
use crate::error::{Error, Result};
use crate::prioritized::Priority;
use crate::{StateActionMap, TransitionModel};
use qlearn::QTable;
use rand::Rng;
use somrl_traits::param::{self, ParamGuard};
use somrl_traits::{ActionId, StateId, Transition};
use std::collections::BinaryHeap;

/// Prioritized sweeping as a [`qlearn::Planner`] (Sutton and Barto, section 8.4, the box
/// "Prioritized sweeping for a deterministic environment"): after each real step (S, A, R, S')
/// it records the step in its model, puts (S, A) in the queue with priority
/// P = |target(S, A) - Q(S, A)| when P > theta, then, at most `planning` times while the queue
/// is not empty, takes the pair of highest priority, moves its Q by alpha toward its target, and
/// for every pair (S̄, Ā) the model predicts to lead to that pair's state computes
/// P = |target(S̄, Ā) - Q(S̄, Ā)| and queues it when P > theta. A pair already in the queue
/// keeps the higher of its two priorities (the book's rule).
///
/// The target of a pair is the expected one under the model,
/// sum_j p_j (r_j + gamma max_b Q(j, b)) (no future after a terminal outcome): in a
/// deterministic world it is the book's R + gamma max_a Q(S', a); in a stochastic one it is the
/// expected update the book recommends for prioritized sweeping there.
///
/// Where this differs from the book: the book's algorithm makes no direct update of the real
/// step (the queue alone changes Q). Used through [`Agent::step_planned`](qlearn::Agent::step_planned)
/// the agent's own update comes first; for the book's algorithm exactly, call
/// [`plan`](qlearn::Planner::plan) from a loop of your own that makes no other update (as
/// `examples/dyna_maze.rs` does). Ties in priority go to the lower pair index, so the run is
/// deterministic; no random number is drawn.
///
/// Cost of a call: one record, then at most `planning` updates, each
/// O(outcomes + predecessors of its state x (outcomes + actions) + log(queue)); the queue holds
/// at most 2 entries per pair (it is compacted beyond that).
///
/// ```
/// use qlearn::{GridWorld, Planner, QTable};
/// use rand::SeedableRng;
/// use somrl_traits::{ActionId, Environment, StateId, Transition};
/// use vsam::PrioritizedSweepingPlanner;
///
/// // A corridor 0 - 1 - 2 - goal: after one walk along it, a few sweeps carry the goal's value
/// // back to the start.
/// let mut env = GridWorld::new(4, 1)?.with_step_reward(0.0)?.with_goal(3, 0, 1.0)?;
/// let mut q = QTable::new(4, 4, 0.0)?;
/// let mut planner = PrioritizedSweepingPlanner::builder(4, 4).alpha(1.0).gamma(0.9).planning(5).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let mut s = env.reset(&mut rng)?;
/// loop {
///     let out = env.step(ActionId::new(1), &mut rng)?;
///     planner.plan(&mut q, &Transition::new(s, ActionId::new(1), out.reward, out.observation, out.terminated), &mut rng)?;
///     s = out.observation;
///     if out.terminated { break; }
/// }
/// assert!((q.get(StateId::new(0), ActionId::new(1))? - 0.81).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct PrioritizedSweepingPlanner {
    alpha: f64,
    gamma: f64,
    theta: f64,
    planning: usize,
    map: StateActionMap,
    /// The pairs the model predicts to lead to each state.
    preds: Vec<Vec<u32>>,
    /// The priority of each pair in the queue (0 when it is not).
    current: Vec<f64>,
    heap: BinaryHeap<Priority>,
    updates: u64,
}

/// The parameters of a [`PrioritizedSweepingPlanner`], checked by
/// [`build`](PrioritizedSweepingPlannerBuilder::build).
///
/// Defaults: alpha 0.1, gamma 0.95 (the Dyna maze's), 5 updates per real step (the book's
/// Example 8.4), theta 1e-4 (the book gives no value; small against the maze's rewards of 1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct PrioritizedSweepingPlannerBuilder {
    n_states: usize,
    n_actions: usize,
    alpha: f64,
    gamma: f64,
    theta: f64,
    planning: usize,
}

impl PrioritizedSweepingPlanner {
    /// The parameters of a planner over `n_states x n_actions` (the agent's table's), the others
    /// at their defaults (see [`PrioritizedSweepingPlannerBuilder`]).
    ///
    /// ```
    /// let p = vsam::PrioritizedSweepingPlanner::builder(54, 4).theta(1e-6).build()?;
    /// assert_eq!((p.planning(), p.updates(), p.queued()), (5, 0, 0));
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder(n_states: usize, n_actions: usize) -> PrioritizedSweepingPlannerBuilder {
        PrioritizedSweepingPlannerBuilder {
            n_states,
            n_actions,
            alpha: 0.1,
            gamma: 0.95,
            theta: 1e-4,
            planning: 5,
        }
    }

    /// The most updates per real step.
    pub fn planning(&self) -> usize {
        self.planning
    }

    /// Updates made so far.
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The number of pairs in the queue.
    pub fn queued(&self) -> usize {
        self.current.iter().filter(|p| **p > 0.0).count()
    }

    /// The model learned from the real steps so far.
    pub fn model(&self) -> &StateActionMap {
        &self.map
    }

    /// The expected target of pair `p` under the model, from `q`.
    fn target(&self, q: &QTable, p: usize) -> qlearn::Result<f64> {
        let na = self.map.n_actions();
        let (s, a) = (StateId::new(p / na), ActionId::new(p % na));
        let mut y = 0.0;
        for o in self.map.outcomes(s, a) {
            let future = if o.terminal {
                0.0
            } else {
                q.max_value(o.next)?
            };
            y += o.probability * (o.reward + self.gamma * future);
        }
        Ok(y)
    }

    /// |target - Q| of pair `p`, queued when above theta and above its queued priority.
    fn queue(&mut self, q: &QTable, p: usize) -> qlearn::Result<()> {
        let na = self.map.n_actions();
        let old = q.get(StateId::new(p / na), ActionId::new(p % na))?;
        let pr = (self.target(q, p)? - old).abs();
        // A NaN or infinite priority (values near f64::MAX) is not queued: the update would
        // overflow, and the table's setter would refuse it anyway.
        if pr.is_finite() && pr > self.theta && pr > self.current[p] {
            self.current[p] = pr;
            self.heap.push(Priority(pr, p));
            if self.heap.len() > 2 * self.current.len() {
                let current = &self.current;
                self.heap.retain(|Priority(pr, p)| *pr == current[*p]);
            }
        }
        Ok(())
    }
}

impl PrioritizedSweepingPlannerBuilder {
    /// The step size of the updates, in (0, 1] (1 is exact in a deterministic world).
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.alpha = alpha;
        self
    }

    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// The priority a pair must exceed to be queued (finite, > 0).
    pub fn theta(mut self, theta: f64) -> Self {
        self.theta = theta;
        self
    }

    /// The most updates after each real step.
    pub fn planning(mut self, planning: usize) -> Self {
        self.planning = planning;
        self
    }

    /// Checks every parameter and makes the empty model and queue.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `alpha` outside (0, 1], `gamma` outside [0, 1),
    /// `theta` not finite and above 0, or `n_states` beyond 2^32; [`Error::EmptyModel`] for a
    /// size of 0 or a model that does not fit in memory.
    pub fn build(self) -> Result<PrioritizedSweepingPlanner> {
        self.check()
    }
}

impl ParamGuard for PrioritizedSweepingPlannerBuilder {
    type Checked = PrioritizedSweepingPlanner;
    type Error = Error;

    fn check(self) -> Result<PrioritizedSweepingPlanner> {
        check_alpha(self.alpha)?;
        param::discount("gamma", self.gamma)?;
        param::check(
            "theta",
            self.theta,
            self.theta > 0.0 && self.theta.is_finite(),
            "a finite threshold > 0",
        )?;
        let (ns, na) = (self.n_states, self.n_actions);
        let pairs = crate::model::checked_pairs(ns, na)?;
        // Checked before anything is allocated: the queue names pairs as u32.
        if u32::try_from(pairs - 1).is_err() {
            return Err(somrl_traits::InvalidParameter::new(
                "n_states",
                ns as f64,
                "at most 2^32 (state, action) pairs for prioritized sweeping",
            )
            .into());
        }
        let map = StateActionMap::new(ns, na)?;
        let too_big = || Error::EmptyModel {
            n_states: ns,
            n_actions: na,
        };
        use somrl_traits::__private::try_filled;
        Ok(PrioritizedSweepingPlanner {
            alpha: self.alpha,
            gamma: self.gamma,
            theta: self.theta,
            planning: self.planning,
            map,
            preds: try_filled(ns, Vec::new()).ok_or_else(too_big)?,
            current: try_filled(pairs, 0.0).ok_or_else(too_big)?,
            heap: BinaryHeap::new(),
            updates: 0,
        })
    }
}

impl qlearn::Planner for PrioritizedSweepingPlanner {
    /// Records `real`, queues its pair, then makes at most `planning` updates from the queue.
    ///
    /// # Errors
    ///
    /// [`qlearn::Error::Planner`] with the model's error for a step it cannot record (a state or
    /// action beyond the planner's sizes, an overflowing count or reward sum); the table's
    /// errors for a table smaller than the model ([`qlearn::Error::StateOutOfRange`]) or an
    /// update whose value is not finite ([`qlearn::Error::NonFinite`]; the updates before it
    /// stay).
    fn plan<R: Rng + ?Sized>(
        &mut self,
        table: &mut QTable,
        real: &Transition,
        _rng: &mut R,
    ) -> qlearn::Result<()> {
        let na = self.map.n_actions();
        let known = self.map.successors(real.state, real.action).len();
        self.map.record(real).map_err(planner_error)?;
        // After the record, which checked the pair: a state beyond the model would overflow.
        let p = real.state.index() * na + real.action.index();
        if self.map.successors(real.state, real.action).len() > known {
            // A new successor: (S, A) now leads to S' (in range: the map took it).
            let list = &mut self.preds[real.next_state.index()];
            if !list.contains(&(p as u32)) {
                list.push(p as u32);
            }
        }
        self.queue(table, p)?;
        let mut done = 0;
        while done < self.planning {
            let Some(Priority(pr, p)) = self.heap.pop() else {
                break;
            };
            if pr != self.current[p] {
                continue; // a stale entry: the pair was queued again with a higher priority
            }
            self.current[p] = 0.0;
            let (s, a) = (StateId::new(p / na), ActionId::new(p % na));
            let old = table.get(s, a)?;
            let y = self.target(table, p)?;
            table.set(s, a, old + self.alpha * (y - old))?;
            self.updates += 1;
            done += 1;
            for i in 0..self.preds[s.index()].len() {
                let pp = self.preds[s.index()][i] as usize;
                self.queue(table, pp)?;
            }
        }
        Ok(())
    }
}
