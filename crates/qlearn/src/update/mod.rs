//! Update rules: how one transition changes Q.
//!
//! | rule | target y for Q(s, a), after a non-terminal step | |
//! |---|---|---|
//! | [`QLearning`] | r + gamma max_b Q(s', b) | VSAM eq. 6; the NXT study's form |
//! | [`Sarsa`] | r + gamma Q(s', a') with a' the action taken next | on-policy |
//! | [`ExpectedSarsa`] | r + gamma [(1 - eps) max_b Q(s', b) + eps mean_b Q(s', b)] | expectation under epsilon-greedy |
//! | [`DoubleQLearning`] | r + gamma Q_B(s', argmax_b Q_A(s', b)) (or A and B swapped) | van Hasselt 2010 |
//! | [`HystereticQLearning`] | as Q-learning; step alpha when y > Q(s, a), beta when below | Matignon, Laurent and Le Fort-Piat 2007 |
//! | [`MaxminQLearning`] | r + gamma max_b min_i Q_i(s', b), one of N estimates updated | Lan, Pan, Fyshe and White 2020 |
//! | [`WeightedQLearning`] | r + gamma sum_b w_b Q(s', b), w_b = P(b is the largest) under Gaussian estimates | D'Eramo, Restelli and Nuara 2016 |
//! | [`SpeedyQLearning`] | both r + gamma max_b Q(s', b) and the same of the previous table, step 1/(n + 1) | Azar, Munos, Ghavamzadeh and Kappen 2011 |
//! | [`RLearning`] | r - rho + max_b Q(s', b), rho the average reward (undiscounted) | Schwartz 1993 |
//!
//! After a step that `terminated` the target is r alone: a terminal state has no future. After a
//! step that was only `truncated` (a time limit) the rules bootstrap as usual, since the state
//! still has a future; treating truncation as termination biases Q downward. Every rule then
//! moves Q(s, a) toward y with step size alpha.

mod double;
mod expected_sarsa;
mod hysteretic;
mod maxmin;
mod q_learning;
mod r_learning;
pub(crate) mod sarsa;
mod speedy;
mod weighted;

pub use double::DoubleQLearning;
pub use expected_sarsa::ExpectedSarsa;
pub use hysteretic::HystereticQLearning;
pub use maxmin::{MaxminQLearning, MaxminQLearningBuilder};
pub use q_learning::{QLearning, QLearningForm};
pub use r_learning::{RLearning, RhoUpdate};
pub use sarsa::Sarsa;
pub use speedy::{SpeedyPrevious, SpeedyQLearning, SpeedyQLearningBuilder, SpeedyStepSize};
pub use weighted::{VarianceWeights, WeightedQLearning, WeightedQLearningBuilder};

use crate::QTable;
use crate::error::{Error, Result};
use rand::Rng;
use somrl_traits::{ActionId, Transition, param};

/// A tabular update rule.
///
/// ```
/// use qlearn::{QLearning, QTable, UpdateRule};
/// use somrl_traits::{ActionId, StateId, Transition};
/// let mut q = QTable::new(2, 2, 0.0)?;
/// let mut rule = QLearning::default();
/// let t = Transition::new(StateId::new(0), ActionId::new(1), 1.0, StateId::new(1), false);
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let td = rule.update(&mut q, &t, None, 0.5, 0.9, 0, &mut rng)?;
/// assert_eq!(td, 1.0);
/// assert_eq!(q.get(StateId::new(0), ActionId::new(1))?, 0.5);
/// # Ok::<(), qlearn::Error>(())
/// ```
pub trait UpdateRule {
    /// Whether the target uses the next action actually taken (SARSA): the agent then chooses
    /// a' before it updates.
    fn needs_next_action(&self) -> bool {
        false
    }

    /// The action values the agent acts on in state `s`: the table's row itself, or for double
    /// Q-learning the sum of both tables, written into `scratch` (one value per action).
    ///
    /// # Panics
    ///
    /// May panic when `s` is not a state of `q` (and of the rule's own tables), or `scratch` is
    /// shorter than a row: the caller checks, as [`Agent`](crate::Agent) does.
    fn action_values<'a>(&'a self, q: &'a QTable, s: usize, scratch: &'a mut [f64]) -> &'a [f64] {
        let _ = scratch;
        q.row_unchecked(s)
    }

    /// Checks that any table of the rule's own has the shape of `q` (double Q-learning's
    /// second table).
    ///
    /// # Errors
    ///
    /// [`Error::ShapeMismatch`] when it does not.
    fn check_shape(&self, q: &QTable) -> Result<()> {
        let _ = q;
        Ok(())
    }

    /// Grows any table of the rule's own to `n_states` states (double Q-learning's second one).
    ///
    /// # Errors
    ///
    /// [`Error::TooManyStates`] when such a table cannot grow that far (more values than `usize`
    /// or the memory holds); the rule's tables are then left as they were.
    fn ensure_states(&mut self, _n_states: usize) -> Result<()> {
        Ok(())
    }

    /// Forgets what the rule keeps within an episode (the eligibility traces of
    /// [`SarsaLambda`](crate::SarsaLambda) and the other rules of [`traces`](crate::traces));
    /// [`Agent::start`](crate::Agent::start) calls it at the start of every episode. One-step
    /// rules keep nothing and do nothing.
    fn begin_episode(&mut self) {}

    /// Applies transition `t` with step size `alpha` and discount `gamma` at global step
    /// `step`, and returns the TD error y - Q(s, a). `next_action` is a' for rules that need it.
    /// Checks the states and action against the table, the reward, alpha and gamma, then runs
    /// [`update_checked`](UpdateRule::update_checked).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state or action beyond the
    /// table, [`Error::NonFinite`] for a NaN or infinite reward, [`Error::InvalidParameter`] for
    /// alpha outside (0, 1] or gamma outside [0, 1], and every error of
    /// [`update_checked`](UpdateRule::update_checked). On an error the table is unchanged.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn update<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        step: u64,
        rng: &mut R,
    ) -> Result<f64> {
        check(q, t, alpha, gamma)?;
        self.update_checked(q, t, next_action, alpha, gamma, step, rng)
    }

    /// The rule itself: [`update`](UpdateRule::update) without the checks `update` makes
    /// first (states and action within the table, a finite reward, alpha in (0, 1], gamma in
    /// [0, 1]), for a caller that has made them already, as [`Agent`](crate::Agent) has, so that
    /// its inner loop does not check twice. Checks of the rule's own (a next action for SARSA,
    /// epsilon for expected SARSA, the second table's shape) stay here. Calling it with
    /// unchecked input may panic on an index out of range.
    ///
    /// # Errors
    ///
    /// [`Error::Overflow`] when the target r + gamma (...), the TD error or the new value is not
    /// finite (rewards and values near f64::MAX); the rule's own checks:
    /// [`Error::NotStarted`] without a next action for SARSA, [`Error::ScheduleOutOfRange`] for
    /// an epsilon outside [0, 1] in expected SARSA, [`Error::ShapeMismatch`] for a second table
    /// of another shape in double Q-learning. On an error every table is unchanged.
    ///
    /// # Panics
    ///
    /// May panic when the checks of [`update`](UpdateRule::update) would have failed (a state
    /// or action beyond the table).
    #[allow(clippy::too_many_arguments)]
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        step: u64,
        rng: &mut R,
    ) -> Result<f64>;
}

/// Checks a transition against a table and the step size and discount; every rule's first step.
#[inline]
pub(crate) fn check(q: &QTable, t: &Transition, alpha: f64, gamma: f64) -> Result<()> {
    q.check_state(t.state)?;
    q.check_action(t.action)?;
    q.check_state(t.next_state)?;
    param::finite_value("reward", t.reward)?;
    check_alpha(alpha)?;
    check_discount(gamma)?;
    Ok(())
}

/// alpha must lie in (0, 1].
#[inline]
pub(crate) fn check_alpha(alpha: f64) -> Result<f64> {
    let ok = alpha > 0.0 && alpha <= 1.0;
    Ok(param::check("alpha", alpha, ok, "a step size in (0, 1]")?)
}

/// gamma must lie in [0, 1]: unlike offline planning ([`param::discount`], [0, 1)), an online
/// learner of episodic tasks may leave the future undiscounted.
#[inline]
pub(crate) fn check_discount(gamma: f64) -> Result<f64> {
    let ok = (0.0..=1.0).contains(&gamma);
    Ok(param::check("gamma", gamma, ok, "a discount in [0, 1]")?)
}

/// Q-learning's target: r after a terminal step, else r + gamma max_b Q(s', b); shared by
/// Q-learning, the rules built on it and Watkins's Q(lambda).
#[inline(always)]
pub(crate) fn q_target(q: &QTable, t: &Transition, gamma: f64) -> f64 {
    bootstrap(t, gamma, |s2| crate::table::max_of(q.row_unchecked(s2)))
}

/// Every bootstrapping rule's target: r after a terminal step, else r + gamma v(s'), with v(s')
/// what `next_value` gives for the next state's index. `next_value` is called only when the
/// step did not terminate, so a rule that draws to estimate v(s') draws nothing after a
/// terminal step.
#[inline(always)]
pub(crate) fn bootstrap(t: &Transition, gamma: f64, next_value: impl FnOnce(usize) -> f64) -> f64 {
    if t.terminated {
        t.reward
    } else {
        t.reward + gamma * next_value(t.next_state.index())
    }
}

/// The TD error y - Q(s, a) and the new value Q(s, a) + alpha (y - Q(s, a)) of an entry whose
/// value is `old`, checked by [`check_update`] but not written: for a rule with more to check
/// (or to update) before it writes; [`move_toward`] for one without.
#[inline(always)]
pub(crate) fn toward(old: f64, target: f64, alpha: f64) -> Result<(f64, f64)> {
    let td = target - old;
    let new = old + alpha * td;
    // One test instead of check_update's two: for a finite alpha (every caller's is checked or
    // a product of checked values), a TD error that is infinite or NaN makes alpha * td
    // infinite or NaN (0 * inf is NaN), and so `new`. The error is the same as check_update's.
    if new.is_finite() {
        Ok((td, new))
    } else {
        Err(overflow(target, td, new))
    }
}

/// A schedule's value at `step`, checked against [lo, hi] (`positive`: above lo): a schedule of
/// the user's own has no bounds checked at construction, so every value is checked as it is used.
#[inline]
pub(crate) fn scheduled<S: somrl_traits::Schedule + ?Sized>(
    name: &'static str,
    schedule: &S,
    step: u64,
    positive: bool,
    expected: &'static str,
) -> Result<f64> {
    let v = schedule.value(step);
    let ok = v <= 1.0 && if positive { v > 0.0 } else { v >= 0.0 };
    if ok {
        Ok(v)
    } else {
        Err(Error::ScheduleOutOfRange {
            name,
            step,
            value: v,
            expected,
        })
    }
}

/// Refuses an update whose TD error or new value is not finite: finite inputs can still
/// overflow (a reward of f64::MAX plus a discounted Q-value of the same size), and an infinite
/// Q-value would turn into NaN at the next update and into `null` in a saved table. A finite TD
/// error implies a finite target (Q(s, a) is finite), so two checks cover all three; they are
/// combined into one branch for the hot loop, and the error names the first that overflowed.
#[inline(always)]
pub(crate) fn check_update(target: f64, td: f64, new: f64) -> Result<()> {
    if td.is_finite() & new.is_finite() {
        Ok(())
    } else {
        Err(overflow(target, td, new))
    }
}

#[cold]
#[inline(never)]
fn overflow(target: f64, td: f64, new: f64) -> Error {
    let (what, value) = if !target.is_finite() {
        ("target", target)
    } else if !td.is_finite() {
        ("TD error", td)
    } else {
        ("new Q-value", new)
    };
    Error::Overflow { what, value }
}

/// Q(s, a) += alpha (y - Q(s, a)); returns y - Q(s, a). The TD error and the new value are
/// checked before anything is written, so that an overflow leaves the table as it was.
#[inline(always)]
pub(crate) fn move_toward(q: &mut QTable, t: &Transition, target: f64, alpha: f64) -> Result<f64> {
    let e = q.entry_mut(t.state.index(), t.action.index());
    let (td, new) = toward(*e, target, alpha)?;
    *e = new;
    Ok(td)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `toward` tests the new value alone: it must accept and refuse exactly what the two
    /// tests of `check_update` do, with the same error, for any old value, target and finite
    /// alpha (tiny, subnormal and zero among them), extreme values included.
    #[test]
    fn toward_agrees_with_check_update() {
        let values = [
            0.0,
            1.0,
            -1.0,
            1e4,
            -1e4 - 0.5,
            1e300,
            -1e300,
            f64::MAX,
            -f64::MAX,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let alphas = [1.0, 0.5, 1e-4, 1e-300, 5e-324, 0.0, f64::MAX];
        let mut refused = 0;
        for &old in &values {
            for &target in &values {
                for &alpha in &alphas {
                    let td = target - old;
                    let new = old + alpha * td;
                    let direct = check_update(target, td, new).map(|()| (td, new));
                    match (toward(old, target, alpha), direct) {
                        (Ok(a), Ok(b)) => {
                            assert_eq!(a.0.to_bits(), b.0.to_bits());
                            assert_eq!(a.1.to_bits(), b.1.to_bits());
                        }
                        (
                            Err(Error::Overflow { what, value }),
                            Err(Error::Overflow { what: w, value: v }),
                        ) => {
                            refused += 1;
                            assert_eq!((what, value.to_bits()), (w, v.to_bits()));
                        }
                        (a, b) => panic!("old {old}, target {target}, alpha {alpha}: {a:?} {b:?}"),
                    }
                }
            }
        }
        assert!(refused > 0);
    }
}
