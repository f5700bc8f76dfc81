use crate::error::{Error, Result};
use rand::Rng;
use somrl_traits::{ActionId, Environment, InvalidParameter, Step};

/// Cuts episodes off after `max_steps` steps, as Gymnasium's `TimeLimit`: the step that reaches
/// the limit is `truncated` (the state still has a future), never `terminated`; `terminated`
/// is the inner world's. As in Gymnasium, a step that both ends in a terminal state and reaches
/// the limit is both (a learner treats it as terminal: there is nothing after it).
///
/// The count restarts at every [`reset`](Environment::reset). Steps past the limit (without a
/// reset) go on to the inner world, truncated. Errors are the inner world's, unchanged.
///
/// ```
/// use qlearn::{Chain, TimeLimit};
/// use somrl_traits::{ActionId, Environment};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// let mut env = TimeLimit::new(Chain::new(10, 1.0)?, 3)?;
/// let mut rng = StdRng::seed_from_u64(0);
/// env.reset(&mut rng)?;
/// let steps: Vec<_> = (0..3).map(|_| env.step(ActionId::new(0), &mut rng)).collect::<Result<_, _>>()?;
/// assert_eq!(steps.iter().map(|s| s.truncated).collect::<Vec<_>>(), [false, false, true]);
/// assert!(steps.iter().all(|s| !s.terminated));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TimeLimit<E> {
    env: E,
    max_steps: u64,
    elapsed: u64,
}

impl<E: Environment> TimeLimit<E> {
    /// `env` with episodes of at most `max_steps` steps (at least 1).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for 0 steps.
    pub fn new(env: E, max_steps: u64) -> Result<Self> {
        if max_steps == 0 {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "max_steps",
                0.0,
                "a time limit of at least 1 step",
            )));
        }
        Ok(Self {
            env,
            max_steps,
            elapsed: 0,
        })
    }

    /// The limit.
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// The steps taken since the last reset.
    pub fn elapsed(&self) -> u64 {
        self.elapsed
    }
}

wrapper!(TimeLimit);

impl<E: Environment> super::Hooks<E> for TimeLimit<E> {
    fn after_reset<R: Rng + ?Sized>(
        &mut self,
        _first: &mut E::Observation,
        _rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.elapsed = 0;
        Ok(())
    }

    fn after_step<R: Rng + ?Sized>(
        &mut self,
        _executed: ActionId,
        step: &mut Step<E::Observation>,
        _rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.elapsed = self.elapsed.saturating_add(1);
        step.truncated |= self.elapsed >= self.max_steps;
        Ok(())
    }
}
