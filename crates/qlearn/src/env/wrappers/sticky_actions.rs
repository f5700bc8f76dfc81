use crate::error::Result;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, Step, param};

/// Sticky actions (Machado et al. 2018, "Revisiting the Arcade Learning Environment", section
/// 5.2): at each step, with probability `p` the world repeats the action it executed last
/// instead of the agent's, so that a fixed sequence of actions no longer gives a fixed episode.
/// The paper uses p = 0.25.
///
/// The first step after a reset has no previous action: it takes the agent's, unless an
/// initial action is given ([`with_initial_action`](Self::with_initial_action); the ALE starts
/// from NOOP, action 0). One `f64` is drawn from the caller's rng per step that has a previous
/// action and an action in range (none when `p` is 0). An action out of range is passed to the inner world as it is,
/// so that its error is the inner world's; errors are the inner world's, unchanged.
///
/// ```
/// use qlearn::{Chain, StickyActions};
/// use somrl_traits::{ActionId, Environment, StateId};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// // With p = 1 every step repeats the first: right, right, right despite the lefts.
/// let mut env = StickyActions::new(Chain::new(10, 1.0)?, 1.0)?;
/// let mut rng = StdRng::seed_from_u64(0);
/// env.reset(&mut rng)?;
/// env.step(ActionId::new(1), &mut rng)?;
/// env.step(ActionId::new(0), &mut rng)?;
/// assert_eq!(env.step(ActionId::new(0), &mut rng)?.observation, StateId::new(3));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StickyActions<E> {
    env: E,
    p: f64,
    initial: Option<ActionId>,
    previous: Option<ActionId>,
}

impl<E: Environment> StickyActions<E> {
    /// `env` repeating its previous action with probability `p`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for `p` outside [0, 1].
    pub fn new(env: E, p: f64) -> Result<Self> {
        Ok(Self {
            env,
            p: param::probability("p", p)?,
            initial: None,
            previous: None,
        })
    }

    /// The action taken as the previous one at the first step of each episode (the ALE's NOOP),
    /// instead of none.
    ///
    /// ```
    /// use qlearn::{Chain, StickyActions};
    /// use somrl_traits::{ActionId, Environment, StateId};
    /// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
    /// let mut env = StickyActions::new(Chain::new(5, 1.0)?, 1.0)?.with_initial_action(ActionId::new(0))?;
    /// let mut rng = StdRng::seed_from_u64(0);
    /// env.reset(&mut rng)?;
    /// assert_eq!(env.step(ActionId::new(1), &mut rng)?.observation, StateId::new(0)); // left
    /// // Chain has 2 actions: an initial action 2 would be refused by the world at every step.
    /// assert!(StickyActions::new(Chain::new(5, 1.0)?, 1.0)?.with_initial_action(ActionId::new(2)).is_err());
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::ActionOutOfRange`](crate::Error::ActionOutOfRange) for an action beyond the
    /// world's: repeated with probability `p`, it would make that share of the steps fail.
    pub fn with_initial_action(mut self, action: ActionId) -> Result<Self> {
        let n_actions = self.env.n_actions();
        if action.index() >= n_actions {
            return Err(crate::Error::ActionOutOfRange {
                action: action.index(),
                n_actions,
            });
        }
        self.initial = Some(action);
        Ok(self)
    }

    /// The probability of repeating.
    pub fn p(&self) -> f64 {
        self.p
    }

    /// The action executed last (none before the first step of an episode, unless an initial
    /// action was given).
    pub fn previous(&self) -> Option<ActionId> {
        self.previous
    }
}

wrapper!(StickyActions);

impl<E: Environment> super::Hooks<E> for StickyActions<E> {
    fn after_reset<R: Rng + ?Sized>(
        &mut self,
        _first: &mut E::Observation,
        _rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.previous = self.initial;
        Ok(())
    }

    fn executed<R: Rng + ?Sized>(&mut self, action: ActionId, rng: &mut R) -> ActionId {
        match self.previous {
            Some(prev)
                if action.index() < self.env.n_actions()
                    && self.p > 0.0
                    && rng.random::<f64>() < self.p =>
            {
                prev
            }
            _ => action,
        }
    }

    fn after_step<R: Rng + ?Sized>(
        &mut self,
        executed: ActionId,
        _step: &mut Step<E::Observation>,
        _rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.previous = Some(executed);
        Ok(())
    }
}
