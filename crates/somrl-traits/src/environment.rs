//! Environments with Gymnasium's reset/step semantics.

use crate::ActionId;
use rand::Rng;

/// What one [`Environment::step`] returns.
///
/// As in Gymnasium, `terminated` and `truncated` are kept apart: `terminated` means the episode
/// reached a terminal state (no future value after it), `truncated` means it was cut off from
/// outside, usually by a time limit, and the state still has a future. Treating truncation as
/// termination biases learned values downward.
///
/// Built with [`Step::new`]: the struct is `#[non_exhaustive]`, so that a field added later
/// (Gymnasium's `info`, say) breaks no user. A struct literal is refused outside this crate:
///
/// ```compile_fail,E0639
/// let step = somrl_traits::Step { observation: 0usize, reward: 0.0, terminated: false, truncated: false };
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Step<O> {
    /// The observation after the action.
    pub observation: O,
    /// The reward for the action.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    pub reward: f64,
    /// The episode ended in a terminal state.
    pub terminated: bool,
    /// The episode was cut off (time limit) in a non-terminal state.
    pub truncated: bool,
}

impl<O> Step<O> {
    /// A step's result, in Gymnasium's order: the observation, the reward, whether a terminal
    /// state was reached, whether the episode was cut off.
    ///
    /// ```
    /// use somrl_traits::Step;
    /// let step = Step::new(3usize, 1.0, true, false);
    /// assert_eq!((step.observation, step.reward), (3, 1.0));
    /// assert!(step.done());
    /// ```
    pub const fn new(observation: O, reward: f64, terminated: bool, truncated: bool) -> Self {
        Self {
            observation,
            reward,
            terminated,
            truncated,
        }
    }

    /// Whether the episode is over, for either reason.
    pub fn done(&self) -> bool {
        self.terminated || self.truncated
    }
}

/// A world an agent acts in, with [`n_actions`](Environment::n_actions) discrete actions.
///
/// Implemented by robot-model's three worlds and by qlearn's reference MDPs (chain, gridworld,
/// cliff walking). All randomness (start states, sensor noise, slippage) is drawn from the `rng`
/// passed in, so a seeded rng makes an episode reproducible bit for bit.
///
/// # Example
///
/// A corridor of five cells: action 0 moves left, action 1 right, the right end is the goal.
///
/// ```
/// use somrl_traits::{ActionId, Environment, Rng, Step};
///
/// #[derive(Debug, PartialEq)]
/// struct BadAction(usize);
/// impl std::fmt::Display for BadAction {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
///         write!(f, "action {} out of range 0..2", self.0)
///     }
/// }
/// impl std::error::Error for BadAction {}
///
/// struct Corridor { pos: usize }
/// impl Environment for Corridor {
///     type Observation = usize;
///     type Error = BadAction;
///     fn n_actions(&self) -> usize { 2 }
///     fn reset<R: Rng + ?Sized>(&mut self, _rng: &mut R) -> Result<usize, BadAction> {
///         self.pos = 0;
///         Ok(0)
///     }
///     fn step<R: Rng + ?Sized>(&mut self, a: ActionId, _rng: &mut R)
///         -> Result<Step<usize>, BadAction> {
///         match a.index() {
///             0 => self.pos = self.pos.saturating_sub(1),
///             1 => self.pos += 1,
///             i => return Err(BadAction(i)),
///         }
///         let terminated = self.pos == 4;
///         Ok(Step::new(self.pos, if terminated { 1.0 } else { 0.0 }, terminated, false))
///     }
/// }
///
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let mut env = Corridor { pos: 0 };
/// env.reset(&mut rng).unwrap();
/// let mut last = None;
/// for _ in 0..4 { last = Some(env.step(ActionId::new(1), &mut rng).unwrap()); }
/// assert!(last.unwrap().terminated);
/// assert_eq!(env.step(ActionId::new(5), &mut rng), Err(BadAction(5)));
/// ```
pub trait Environment {
    /// What the agent observes: a state index, a sensor vector, an image.
    type Observation;
    /// What goes wrong: an action out of range, an environment used before `reset`.
    ///
    /// `Send + Sync + 'static` so that the episode runners (`qlearn::run_episode`,
    /// `vsam::record_random`) can carry it inside their own error, boxed, across threads.
    type Error: std::error::Error + Send + Sync + 'static;

    /// The number of discrete actions; valid actions are `0..n_actions()`.
    fn n_actions(&self) -> usize;

    /// Starts a new episode and returns its first observation.
    ///
    /// # Errors
    ///
    /// `Self::Error` when the environment cannot start an episode (e.g. an invalid
    /// configuration found only at run time, a sensor failure of a real robot).
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<Self::Observation, Self::Error>;

    /// Takes `action` and returns what followed.
    ///
    /// # Errors
    ///
    /// `Self::Error` when `action` is not below [`n_actions`](Environment::n_actions), or when
    /// the environment cannot take a step (e.g. used before [`reset`](Environment::reset)).
    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> Result<Step<Self::Observation>, Self::Error>;
}
