use super::{UpdateRule, scheduled, toward};
use crate::QTable;
use crate::bounds::{STEP_SIZE, check_schedule};
use crate::error::{Error, Result};
use crate::table::max_of;
use rand::Rng;
use somrl_traits::{ActionId, AnySchedule, Schedule, Transition, param};

/// When R-learning updates its average reward rho.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum RhoUpdate {
    /// When Q(s, a), after its update, is the largest value of state s; then
    /// rho += beta (r - rho + max_b Q(s', b) - max_b Q(s, b)) with the updated row. Sutton and
    /// Barto's statement (1998, section 6.7) and mushroom-rl's `RLearning`.
    #[default]
    AfterUpdate,
    /// When the action taken was greedy before the update (Schwartz's "the action was not an
    /// exploratory one"), with the values before the update.
    BeforeUpdate,
}

/// R-learning (Schwartz, 1993): Q-learning for the average reward per step of a task that never
/// ends, such as obstacle avoidance. With rho the estimated average reward, the TD error is
/// delta = r - rho + max_b Q(s', b) - Q(s, a) (no discount; after a terminal step the max is 0),
/// Q(s, a) += alpha delta with the agent's step size, and on greedy steps (see [`RhoUpdate`])
/// rho moves with its own step size beta(t). Q then holds relative values: how much better than
/// average it is to start with (s, a); a greedy policy on them maximizes the average reward.
///
/// The rule needs the agent's gamma to be 1: [`update`](UpdateRule::update) refuses any other.
///
/// ```
/// use qlearn::{QTable, RLearning, RhoUpdate, UpdateRule};
/// use somrl_traits::{ActionId, Constant, StateId, Transition};
/// # use rand::SeedableRng;
/// let mut rule = RLearning::new(Constant::new(0.1)?)?.with_rho_update(RhoUpdate::AfterUpdate);
/// let mut q = QTable::new(1, 1, 0.0)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let (s, a) = (StateId::new(0), ActionId::new(0));
/// // A state with one action and reward 2 a step: rho -> 2.
/// for t in 0..500 {
///     rule.update(&mut q, &Transition::new(s, a, 2.0, s, false), None, 0.1, 1.0, t, &mut rng)?;
/// }
/// assert!((rule.rho() - 2.0).abs() < 1e-6);
/// assert!(rule.update(&mut q, &Transition::new(s, a, 2.0, s, false), None, 0.1, 0.9, 0, &mut rng).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "RLearningRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct RLearning<S = AnySchedule> {
    /// beta(t), in (0, 1].
    beta: S,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    rho: f64,
    rho_update: RhoUpdate,
}

impl<S: Schedule> RLearning<S> {
    /// R-learning whose average reward starts at 0 and moves with step size `beta(t)`, updated
    /// [`RhoUpdate::AfterUpdate`]. Every value the schedule can take must be in (0, 1]: checked
    /// here with [`Schedule::bounds`] (a schedule without bounds is checked at every step
    /// instead).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `beta` when the schedule's bounds leave (0, 1].
    pub fn new(beta: S) -> Result<Self> {
        check_schedule("beta", &beta, STEP_SIZE)?;
        Ok(Self {
            beta,
            rho: 0.0,
            rho_update: RhoUpdate::default(),
        })
    }

    /// The same rule with the average reward starting at `rho` (a prior guess).
    ///
    /// ```
    /// let rule = qlearn::RLearning::new(somrl_traits::Constant::new(0.1)?)?.with_rho(-1.0)?;
    /// assert_eq!(rule.rho(), -1.0);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a NaN or infinite rho.
    pub fn with_rho(mut self, rho: f64) -> Result<Self> {
        self.rho = param::finite_value("rho", rho)?;
        Ok(self)
    }

    /// The same rule with rho updated as `rho_update` says.
    pub fn with_rho_update(mut self, rho_update: RhoUpdate) -> Self {
        self.rho_update = rho_update;
        self
    }

    /// The average reward per step learned so far.
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// When rho is updated.
    pub fn rho_update(&self) -> RhoUpdate {
        self.rho_update
    }

    /// The schedule of rho's step size beta(t).
    pub fn beta(&self) -> &S {
        &self.beta
    }
}

impl<S: Schedule> UpdateRule for RLearning<S> {
    /// # Errors
    ///
    /// Besides [`UpdateRule::update_checked`]'s: [`Error::InvalidParameter`] naming `gamma` for a
    /// gamma other than 1, [`Error::ScheduleOutOfRange`] for a beta(t) outside (0, 1] (a schedule
    /// without bounds); [`Error::Overflow`] also when rho's new value would not be finite. On an
    /// error the table and rho are unchanged.
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        step: u64,
        _rng: &mut R,
    ) -> Result<f64> {
        param::check(
            "gamma",
            gamma,
            gamma == 1.0,
            "1: R-learning learns the average reward, undiscounted",
        )?;
        let (s, a) = (t.state.index(), t.action.index());
        let next = if t.terminated {
            0.0
        } else {
            max_of(q.row_unchecked(t.next_state.index()))
        };
        let row = q.row_unchecked(s);
        let (old, max_before) = (row[a], max_of(row));
        let target = t.reward - self.rho + next;
        let (td, new) = toward(old, target, alpha)?;
        // The row's max after Q(s, a) takes `new`.
        let max_after = if new >= max_before {
            new
        } else if old < max_before {
            max_before
        } else {
            super::speedy::max_of_with(row, a, new)
        };
        let greedy_max = match self.rho_update {
            RhoUpdate::AfterUpdate => (new == max_after).then_some(max_after),
            RhoUpdate::BeforeUpdate => (old == max_before).then_some(max_before),
        };
        let rho = match greedy_max {
            Some(m) => {
                let beta = scheduled("beta", &self.beta, step, true, "a step size in (0, 1]")?;
                let d = t.reward - self.rho + next - m;
                let rho = self.rho + beta * d;
                if !(d.is_finite() && rho.is_finite()) {
                    return Err(Error::Overflow {
                        what: "average reward rho",
                        value: if d.is_finite() { rho } else { d },
                    });
                }
                rho
            }
            None => self.rho,
        };
        *q.entry_mut(s, a) = new;
        self.rho = rho;
        Ok(td)
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RLearningRaw<S> {
    beta: S,
    #[serde(with = "somrl_traits::serde_float::value")]
    rho: f64,
    rho_update: RhoUpdate,
}

#[cfg(feature = "serde")]
impl<S: Schedule> TryFrom<RLearningRaw<S>> for RLearning<S> {
    type Error = Error;
    fn try_from(raw: RLearningRaw<S>) -> Result<Self> {
        Ok(Self::new(raw.beta)?
            .with_rho(raw.rho)?
            .with_rho_update(raw.rho_update))
    }
}
