//! Value iteration on a transition model.

use crate::compiled::Compiled;
use crate::error::{Error, Result, discount};
use crate::{Report, TransitionModel, Unvisited};
use qlearn::QTable;

/// Value iteration: sweeps Q(s, a) <- sum_j p_ij(a) (r + gamma max_b Q(j, b)) over every known
/// pair, state by state in place (Gauss-Seidel), until the largest change in a sweep is below
/// `tolerance`, or `max_sweeps` sweeps. gamma must lie in [0, 1); `tolerance` must be > 0.
///
/// ```
/// use vsam::{ExplicitModel, Outcome, Unvisited, value_iteration};
/// use somrl_traits::{ActionId, StateId};
/// // One state, one action, reward 1 for ever: Q = 1 / (1 - gamma).
/// let mut m = ExplicitModel::new(1, 1)?;
/// m.set(StateId::new(0), ActionId::new(0), vec![Outcome { next: StateId::new(0), probability: 1.0, reward: 1.0, terminal: false }])?;
/// let (q, report) = value_iteration(&m, 0.9, 1e-10, 10_000, Unvisited::Ignore)?;
/// assert!((q.values()[0] - 10.0).abs() < 1e-8);
/// assert!(report.converged);
/// # Ok::<(), vsam::Error>(())
/// ```
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `gamma` outside [0, 1) or `tolerance` not
/// finite and > 0, [`Error::NonFinite`] for a NaN or infinite [`Unvisited::Fixed`] value;
/// [`Error::EmptyModel`] or [`Error::InvalidParameter`] naming `n_states` for a model whose
/// sizes overflow, whose memory cannot be reserved, or with more than 2^32 states;
/// [`Error::StateOutOfRange`], [`Error::InvalidParameter`] naming `probability` or
/// [`Error::NonFinite`] for a model whose outcomes break [`TransitionModel::outcomes`]'
/// contract; [`Error::NothingToLearn`] when the model knows no pair;
/// [`Error::Qlearn`] when a Q-value is not finite (rewards so large that r + gamma Q overflows).
pub fn value_iteration<M: TransitionModel + ?Sized>(
    model: &M,
    gamma: f64,
    tolerance: f64,
    max_sweeps: u64,
    unvisited: Unvisited,
) -> Result<(QTable, Report)> {
    let gamma = discount(gamma)?;
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(Error::InvalidParameter {
            name: "tolerance",
            value: tolerance,
            expected: "a finite tolerance > 0",
        });
    }
    let unvisited = unvisited.check()?;
    let c = Compiled::new(model)?;
    if c.n_known() == 0 {
        return Err(Error::NothingToLearn(
            "the model knows no (state, action) pair",
        ));
    }
    let na = c.n_actions;
    let mut q: Vec<f64> = c.known.iter().map(|k| unvisited.initial(*k)).collect();
    let mut v: Vec<f64> = (0..c.n_states)
        .map(|s| unvisited.state_value(&q[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na]))
        .collect();
    let mut report = Report {
        sweeps: 0,
        updates: 0,
        last_max_change: f64::INFINITY,
        converged: false,
    };
    while report.sweeps < max_sweeps {
        let mut delta: f64 = 0.0;
        for s in 0..c.n_states {
            for a in 0..na {
                let p = s * na + a;
                if c.known[p] {
                    let new = c.backup(p, gamma, &v);
                    delta = delta.max((new - q[p]).abs());
                    q[p] = new;
                    report.updates += 1;
                }
            }
            v[s] = unvisited.state_value(&q[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na]);
        }
        report.sweeps += 1;
        report.last_max_change = delta;
        if delta < tolerance {
            report.converged = true;
            break;
        }
    }
    Ok((QTable::from_values(na, 0.0, q)?, report))
}
