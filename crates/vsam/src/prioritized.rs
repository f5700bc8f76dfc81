//! Prioritized sweeping on a transition model.

use crate::compiled::Compiled;
use crate::error::{Error, Result};
use crate::{Report, TransitionModel, Unvisited};
use qlearn::QTable;
use somrl_traits::param::{self, ParamGuard};
use std::collections::BinaryHeap;

/// A priority with a total order for the heap (priorities are finite and >= 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Priority(pub f64, pub usize);
impl Eq for Priority {}
impl PartialOrd for Priority {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Priority {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        // Larger priority first; among equals the lower pair index, for determinism.
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

/// Prioritized sweeping (Moore and Atkeson; Sutton and Barto section 8.4) as a planner: every
/// known pair starts with priority |backup - Q|; the pair of highest priority is backed up; then
/// every predecessor (s', a') of its state gets priority |backup(s', a') - Q(s', a')|, and enters
/// the queue when that exceeds `theta`. Stops when no priority exceeds `theta` (converged) or after
/// `max_updates` backups. Where value iteration sweeps every pair every time, this spends its
/// backups where values change: far fewer on a maze whose values spread from the goal.
///
/// Built with [`PrioritizedSweeping::builder`], which checks every parameter at
/// [`build`](PrioritizedSweepingBuilder::build); [`run`](PrioritizedSweeping::run) then plans on
/// a model.
///
/// ```
/// use vsam::{ExplicitModel, Outcome, PrioritizedSweeping, ValueIteration};
/// use somrl_traits::{ActionId, StateId};
/// // A chain 0 -> 1 -> ... -> 9 -> goal (reward 1).
/// let mut m = ExplicitModel::new(10, 1)?;
/// for s in 0..10 {
///     let o = Outcome::new(StateId::new((s + 1).min(9)), 1.0, if s == 9 { 1.0 } else { 0.0 }, s == 9);
///     m.set(StateId::new(s), ActionId::new(0), vec![o])?;
/// }
/// let (ps, r) = PrioritizedSweeping::builder().gamma(0.9).theta(1e-12).build()?.run(&m)?;
/// let (vi, v) = ValueIteration::builder().gamma(0.9).tolerance(1e-12).build()?.run(&m)?;
/// assert!(ps.max_abs_diff(&vi)? < 1e-10);
/// assert!(r.updates < v.updates);
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrioritizedSweeping {
    gamma: f64,
    theta: f64,
    max_updates: u64,
    unvisited: Unvisited,
}

/// The parameters of [`PrioritizedSweeping`], checked by
/// [`build`](PrioritizedSweepingBuilder::build).
///
/// Defaults: gamma 0.9, theta 1e-9, 10,000,000 backups at most, [`Unvisited::Pessimistic`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct PrioritizedSweepingBuilder {
    params: PrioritizedSweeping,
}

impl PrioritizedSweeping {
    /// The parameters at their defaults (see [`PrioritizedSweepingBuilder`]).
    ///
    /// ```
    /// let planner = vsam::PrioritizedSweeping::builder().theta(1e-6).build()?;
    /// assert_eq!(planner.gamma(), 0.9);
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder() -> PrioritizedSweepingBuilder {
        PrioritizedSweepingBuilder {
            params: PrioritizedSweeping {
                gamma: 0.9,
                theta: 1e-9,
                max_updates: 10_000_000,
                unvisited: Unvisited::default(),
            },
        }
    }

    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Plans on `model`: the table and how the run went.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] or [`Error::InvalidParameter`] naming `n_states` for a model whose
    /// sizes overflow, whose memory cannot be reserved, or with more than 2^32 states;
    /// [`Error::StateOutOfRange`], [`Error::InvalidParameter`] naming `probability` or
    /// [`Error::NonFinite`] for a model whose outcomes break [`TransitionModel::outcomes`]'
    /// contract; [`Error::NothingToLearn`] when the model knows no pair; [`Error::NonFinite`]
    /// when the pessimistic value of [`Unvisited::Pessimistic`] overflows (rewards near
    /// `-f64::MAX`); [`Error::Qlearn`] when a Q-value is not finite (rewards so large that
    /// r + gamma Q overflows).
    pub fn run<M: TransitionModel + ?Sized>(&self, model: &M) -> Result<(QTable, Report)> {
        let Self {
            gamma,
            theta,
            max_updates,
            unvisited,
        } = *self;
        let c = Compiled::new(model)?;
        if c.n_known() == 0 {
            return Err(Error::NothingToLearn(
                "the model knows no (state, action) pair",
            ));
        }
        let (ns, na) = (c.n_states, c.n_actions);
        // Predecessors of each state: the known pairs with an outcome leading there.
        let mut preds: Vec<Vec<usize>> = vec![Vec::new(); ns];
        for p in 0..ns * na {
            for k in c.start[p]..c.start[p + 1] {
                let list = &mut preds[c.next[k] as usize];
                if list.last() != Some(&p) {
                    list.push(p);
                }
            }
        }
        let mut q: Vec<f64> = c.known.iter().map(|k| unvisited.initial(*k)).collect();
        let value = |q: &[f64], s: usize| {
            unvisited.state_value(&q[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na])
        };
        let mut v: Vec<f64> = (0..ns).map(|s| value(&q, s)).collect();
        let mut current = vec![0.0f64; ns * na];
        let mut heap = BinaryHeap::new();
        for p in (0..ns * na).filter(|p| c.known[*p]) {
            let pr = (c.backup(p, gamma, &v) - q[p]).abs();
            if pr > theta {
                current[p] = pr;
                heap.push(Priority(pr, p));
            }
        }
        let mut report = Report {
            sweeps: 0,
            updates: 0,
            last_max_change: 0.0,
            converged: false,
        };
        while let Some(Priority(pr, p)) = heap.pop() {
            if pr != current[p] {
                continue; // a stale entry: the pair was re-queued with another priority
            }
            if report.updates >= max_updates {
                report.last_max_change = pr;
                unvisited.finish(&mut q, &c.known, gamma, || c.lowest_reward())?;
                return Ok((QTable::from_values(na, 0.0, q)?, report));
            }
            current[p] = 0.0;
            q[p] = c.backup(p, gamma, &v);
            report.updates += 1;
            let s = p / na;
            let new_v = value(&q, s);
            if new_v == v[s] {
                continue;
            }
            v[s] = new_v;
            for &pp in &preds[s] {
                let prio = (c.backup(pp, gamma, &v) - q[pp]).abs();
                if prio > theta && prio != current[pp] {
                    current[pp] = prio;
                    heap.push(Priority(prio, pp));
                }
            }
        }
        report.converged = true;
        unvisited.finish(&mut q, &c.known, gamma, || c.lowest_reward())?;
        Ok((QTable::from_values(na, 0.0, q)?, report))
    }
}

impl PrioritizedSweepingBuilder {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// The priority a pair must exceed to be backed up (finite, > 0).
    pub fn theta(mut self, theta: f64) -> Self {
        self.params.theta = theta;
        self
    }

    /// The most backups made.
    pub fn max_updates(mut self, max_updates: u64) -> Self {
        self.params.max_updates = max_updates;
        self
    }

    /// How pairs never recorded are valued.
    pub fn unvisited(mut self, unvisited: Unvisited) -> Self {
        self.params.unvisited = unvisited;
        self
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `gamma` outside [0, 1), `theta` not finite and above
    /// 0, or `unvisited` for a NaN or infinite [`Unvisited::Fixed`] value.
    pub fn build(self) -> Result<PrioritizedSweeping> {
        self.check()
    }
}

impl ParamGuard for PrioritizedSweepingBuilder {
    type Checked = PrioritizedSweeping;
    type Error = Error;

    fn check(self) -> Result<PrioritizedSweeping> {
        let p = self.params;
        param::discount("gamma", p.gamma)?;
        param::check(
            "theta",
            p.theta,
            p.theta > 0.0 && p.theta.is_finite(),
            "a finite threshold > 0",
        )?;
        p.unvisited.check()?;
        Ok(p)
    }
}

/// Prioritized sweeping with positional parameters: a thin wrapper of [`PrioritizedSweeping`]
/// (prefer the builder: its named parameters cannot be swapped).
///
/// ```
/// use vsam::{ExplicitModel, Outcome, Unvisited, prioritized_sweeping};
/// use somrl_traits::{ActionId, StateId};
/// let mut m = ExplicitModel::new(1, 1)?;
/// m.set(StateId::new(0), ActionId::new(0), vec![Outcome::new(StateId::new(0), 1.0, 1.0, true)])?;
/// let (q, _) = prioritized_sweeping(&m, 0.9, 1e-12, 1_000, Unvisited::Ignore)?;
/// assert_eq!(q.values(), &[1.0]);
/// # Ok::<(), vsam::Error>(())
/// ```
///
/// # Errors
///
/// Those of [`PrioritizedSweepingBuilder::build`] and [`PrioritizedSweeping::run`].
pub fn prioritized_sweeping<M: TransitionModel + ?Sized>(
    model: &M,
    gamma: f64,
    theta: f64,
    max_updates: u64,
    unvisited: Unvisited,
) -> Result<(QTable, Report)> {
    PrioritizedSweeping::builder()
        .gamma(gamma)
        .theta(theta)
        .max_updates(max_updates)
        .unvisited(unvisited)
        .build()?
        .run(model)
}
