use super::{UpdateRule, move_toward, q_target, scheduled};
use crate::QTable;
use crate::bounds::{PROBABILITY, check_schedule};
use crate::error::Result;
use rand::Rng;
use somrl_traits::{ActionId, AnySchedule, Schedule, Transition};

/// Hysteretic Q-learning (Matignon, Laurent and Le Fort-Piat, 2007): Q-learning's target
/// r + gamma max_b Q(s', b), approached with the agent's step size alpha when the TD error
/// y - Q(s, a) is >= 0 and with a second rate beta = beta(t) when it is below 0.
///
/// With beta < alpha (the paper's alpha = 0.1, beta = 0.01) bad outcomes lower Q less than good
/// ones raise it: an agent among other learners, or a robot whose sensors and motors are noisy,
/// does not unlearn a good action because of the occasional bad result that the noise (or the
/// others' exploration) gives it. beta = alpha is Q-learning (bit for bit); beta = 0 never lowers a
/// value (Lauer and Riedmiller's distributed Q-learning, for deterministic tasks). The paper
/// wants beta < alpha but the rule does not enforce it: beta > alpha is the pessimistic mirror
/// image, a choice of the user's.
///
/// ```
/// use qlearn::{HystereticQLearning, QTable, UpdateRule};
/// use somrl_traits::{ActionId, Constant, StateId, Transition};
/// # use rand::SeedableRng;
/// let mut rule = HystereticQLearning::new(Constant::new(0.01)?)?;
/// let mut q = QTable::new(2, 1, 0.0)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// let (s, a) = (StateId::new(0), ActionId::new(0));
/// rule.update(&mut q, &Transition::new(s, a, 1.0, s, true), None, 0.1, 0.9, 0, &mut rng)?;
/// assert_eq!(q.get(s, a)?, 0.1); // up with alpha
/// rule.update(&mut q, &Transition::new(s, a, -1.0, s, true), None, 0.1, 0.9, 1, &mut rng)?;
/// assert_eq!(q.get(s, a)?, 0.1 + 0.01 * (-1.0 - 0.1)); // down with beta
/// assert!(HystereticQLearning::new(Constant::new(1.5)?).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "HystereticQLearningRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct HystereticQLearning<S = AnySchedule> {
    /// beta(t), in [0, 1]. Private, so that a checked schedule cannot be swapped for one out of
    /// range.
    beta: S,
}

impl<S: Schedule> HystereticQLearning<S> {
    /// Hysteretic Q-learning whose decrease rate is `beta(t)`; the increase rate is the agent's
    /// step size. Every value the schedule can take must be in [0, 1]: checked here with
    /// [`Schedule::bounds`] (a schedule without bounds is checked at every step instead).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `beta` when the
    /// schedule's bounds leave [0, 1].
    pub fn new(beta: S) -> Result<Self> {
        check_schedule("beta", &beta, PROBABILITY)?;
        Ok(Self { beta })
    }

    /// The schedule of the decrease rate beta(t).
    ///
    /// ```
    /// use somrl_traits::{Constant, Schedule};
    /// let rule = qlearn::HystereticQLearning::new(Constant::new(0.01)?)?;
    /// assert_eq!(rule.beta().value(0), 0.01);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn beta(&self) -> &S {
        &self.beta
    }
}

#[cfg(feature = "serde")]
crate::bounds::checked_deserialize!(HystereticQLearning, HystereticQLearningRaw { beta });

impl<S: Schedule> UpdateRule for HystereticQLearning<S> {
    /// # Errors
    ///
    /// Besides [`UpdateRule::update_checked`]'s: [`Error::ScheduleOutOfRange`](crate::Error::ScheduleOutOfRange)
    /// for a beta(t) outside [0, 1] (a schedule without bounds).
    #[inline]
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
        let target = q_target(q, t, gamma);
        let td = target - q.row_unchecked(t.state.index())[t.action.index()];
        // A NaN TD error (an overflow) takes alpha and is refused by `move_toward`.
        let rate = if td < 0.0 {
            scheduled("beta", &self.beta, step, false, "a rate in [0, 1]")?
        } else {
            alpha
        };
        move_toward(q, t, target, rate)
    }
}
