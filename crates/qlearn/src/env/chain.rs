use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, StateId, Step, param};

/// A chain of `n` states: the episode starts at state 0, action 0 moves left (not past 0),
/// action 1 right; reaching state `n - 1` gives `goal_reward` and ends the episode; every other
/// step gives 0. With `slip` > 0 the other action happens with that probability (a stochastic
/// MDP).
///
/// ```
/// use qlearn::Chain;
/// use somrl_traits::{ActionId, Environment, StateId};
/// let mut c = Chain::new(3, 1.0)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// c.reset(&mut rng)?;
/// c.step(ActionId::new(1), &mut rng)?;
/// let last = c.step(ActionId::new(1), &mut rng)?;
/// assert_eq!((last.observation, last.reward, last.terminated), (StateId::new(2), 1.0, true));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    n: usize,
    goal_reward: f64,
    slip: f64,
    pos: usize,
}

impl Chain {
    /// A deterministic chain of `n >= 2` states.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for fewer than 2 states, [`Error::NonFinite`] for a NaN or
    /// infinite reward.
    pub fn new(n: usize, goal_reward: f64) -> Result<Self> {
        param::check("n", n as f64, n >= 2, "at least 2 states")?;
        Ok(Self {
            n,
            goal_reward: param::finite_value("goal_reward", goal_reward)?,
            slip: 0.0,
            pos: 0,
        })
    }

    /// The same chain where the other action happens with probability `slip` in [0, 1].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a slip outside [0, 1].
    pub fn with_slip(mut self, slip: f64) -> Result<Self> {
        self.slip = param::probability("slip", slip)?;
        Ok(self)
    }

    /// The number of states.
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// The model: (next state, probability, reward, terminated) of each outcome of `a` in `s`.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state beyond the chain or
    /// an action other than 0 and 1.
    pub fn outcomes(&self, s: StateId, a: ActionId) -> Result<Vec<(StateId, f64, f64, bool)>> {
        if s.index() >= self.n {
            return Err(Error::StateOutOfRange {
                state: s.index(),
                n_states: self.n,
            });
        }
        let intended = self.check(a)?;
        let mut out = Vec::new();
        for (dir, p) in [(intended, 1.0 - self.slip), (1 - intended, self.slip)] {
            if p > 0.0 {
                let next = self.moved(s.index(), dir);
                let end = next == self.n - 1;
                out.push((
                    StateId::new(next),
                    p,
                    if end { self.goal_reward } else { 0.0 },
                    end,
                ));
            }
        }
        Ok(out)
    }

    fn check(&self, a: ActionId) -> Result<usize> {
        if a.index() < 2 {
            Ok(a.index())
        } else {
            Err(Error::ActionOutOfRange {
                action: a.index(),
                n_actions: 2,
            })
        }
    }

    fn moved(&self, s: usize, dir: usize) -> usize {
        if dir == 0 {
            s.saturating_sub(1)
        } else {
            (s + 1).min(self.n - 1)
        }
    }
}

impl Environment for Chain {
    type Observation = StateId;
    type Error = Error;

    fn n_actions(&self) -> usize {
        2
    }

    fn reset<R: Rng + ?Sized>(&mut self, _rng: &mut R) -> Result<StateId> {
        self.pos = 0;
        Ok(StateId::new(0))
    }

    fn step<R: Rng + ?Sized>(&mut self, a: ActionId, rng: &mut R) -> Result<Step<StateId>> {
        let mut dir = self.check(a)?;
        if self.slip > 0.0 && rng.random::<f64>() < self.slip {
            dir = 1 - dir;
        }
        self.pos = self.moved(self.pos, dir);
        let terminated = self.pos == self.n - 1;
        Ok(Step::new(
            StateId::new(self.pos),
            if terminated { self.goal_reward } else { 0.0 },
            terminated,
            false,
        ))
    }
}
