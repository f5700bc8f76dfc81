//! Prioritized sweeping on a transition model.

use crate::compiled::Compiled;
use crate::error::{Error, Result, discount};
use crate::{Report, TransitionModel, Unvisited};
use qlearn::QTable;
use std::collections::BinaryHeap;

/// A priority with a total order for the heap (priorities are finite and >= 0).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Priority(f64, usize);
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
/// ```
/// use vsam::{ExplicitModel, Outcome, Unvisited, prioritized_sweeping, value_iteration};
/// use somrl_traits::{ActionId, StateId};
/// // A chain 0 -> 1 -> ... -> 9 -> goal (reward 1).
/// let mut m = ExplicitModel::new(10, 1)?;
/// for s in 0..10 {
///     let o = Outcome { next: StateId::new((s + 1).min(9)), probability: 1.0, reward: if s == 9 { 1.0 } else { 0.0 }, terminal: s == 9 };
///     m.set(StateId::new(s), ActionId::new(0), vec![o])?;
/// }
/// let (ps, r) = prioritized_sweeping(&m, 0.9, 1e-12, 1_000_000, Unvisited::Ignore)?;
/// let (vi, v) = value_iteration(&m, 0.9, 1e-12, 1_000, Unvisited::Ignore)?;
/// assert!(ps.max_abs_diff(&vi)? < 1e-10);
/// assert!(r.updates < v.updates);
/// # Ok::<(), vsam::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `gamma` outside [0, 1) or `theta` not finite and above
/// 0, [`Error::NonFinite`] for a NaN or infinite [`Unvisited::Fixed`] value;
/// [`Error::EmptyModel`] or [`Error::InvalidParameter`] naming `n_states` for a model whose
/// sizes overflow, whose memory cannot be reserved, or with more than 2^32 states;
/// [`Error::StateOutOfRange`], [`Error::InvalidParameter`] naming `probability` or
/// [`Error::NonFinite`] for a model whose outcomes break [`TransitionModel::outcomes`]'
/// contract; [`Error::NothingToLearn`] when the model knows no pair;
/// [`Error::Qlearn`] when a Q-value is not finite (rewards so large that r + gamma Q overflows).
pub fn prioritized_sweeping<M: TransitionModel + ?Sized>(
    model: &M,
    gamma: f64,
    theta: f64,
    max_updates: u64,
    unvisited: Unvisited,
) -> Result<(QTable, Report)> {
    let gamma = discount(gamma)?;
    if !(theta > 0.0 && theta.is_finite()) {
        return Err(Error::InvalidParameter {
            name: "theta",
            value: theta,
            expected: "a finite threshold > 0",
        });
    }
    let unvisited = unvisited.check()?;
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
    Ok((QTable::from_values(na, 0.0, q)?, report))
}
