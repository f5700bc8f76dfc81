//! Touzet's second map: what each action does to the input, from each situation.

use crate::error::{Error, Result};
use crate::model::checked_pairs;
use somrl_traits::param;
use somrl_traits::{ActionId, StateId};

/// The relation between actions and transitions of Touzet's goal-directed learning (Touzet
/// 2006, "Modeling and simulation of elementary robot behaviors using associative memories";
/// the NXT study's "a second SOM encodes a relationship between actions and transitions"):
/// one unit per (situation, action) pair whose ideal input is the input predicted after the
/// action from the situation.
///
/// A unit learns by Kohonen's rule with the pair as its winner and no neighbourhood:
/// `w += rate (x' - w)` with `rate = max(1/n, min_rate)`, `n` the times the pair was seen. The
/// first `1/n` steps make `w` the running mean of the inputs that followed (the maximum-likelihood
/// prediction while the first map is still moving little), the floor `min_rate` keeps it
/// following a first map that still learns. A unit never seen predicts nothing
/// ([`MoveMap::predict`] is `None`).
///
/// Chosen here, where Touzet's text gives the idea and not the data structure: the winner is
/// the (situation, action) pair itself, not the unit nearest a (situation, next situation,
/// action) vector of a free-standing SOM; with as many units as pairs the two coincide once
/// each unit has specialized, and this form needs no partial-match recall.
///
/// ```
/// use somrl_traits::{ActionId, StateId};
/// use vsam::MoveMap;
/// let mut m = MoveMap::new(2, 3, 2, 0.1)?;
/// let (s, a) = (StateId::new(1), ActionId::new(2));
/// assert_eq!(m.predict(s, a)?, None);
/// m.learn(s, a, &[10.0, 0.0])?;
/// m.learn(s, a, &[20.0, 0.0])?;
/// assert_eq!(m.predict(s, a)?, Some(&[15.0, 0.0][..])); // the mean so far
/// assert_eq!(m.count(s, a)?, 2);
/// assert!(m.learn(s, a, &[f64::NAN, 0.0]).is_err());
/// assert!(m.learn(s, a, &[1.0]).is_err());              // wrong dimension
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MoveMap {
    n_states: usize,
    n_actions: usize,
    dim: usize,
    min_rate: f64,
    weights: Vec<f64>,
    counts: Vec<u64>,
}

impl MoveMap {
    /// An empty map of `n_states x n_actions` units of `dim` inputs each, with the learning
    /// rate's floor `min_rate` (in (0, 1]).
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] when a size is 0 or the map does not fit in memory,
    /// [`Error::InvalidParameter`] naming `dim` (0, or a codebook of more than 2^28 values) or
    /// `min_rate` (outside (0, 1]).
    pub fn new(n_states: usize, n_actions: usize, dim: usize, min_rate: f64) -> Result<Self> {
        let pairs = checked_pairs(n_states, n_actions)?;
        param::nonzero("dim", dim)?;
        let values = pairs
            .checked_mul(dim)
            .filter(|&v| v <= MAX_VALUES)
            .ok_or_else(|| {
                somrl_traits::InvalidParameter::new(
                    "dim",
                    dim as f64,
                    "a move map of at most 2^28 values (states x actions x dim)",
                )
            })?;
        let min_rate = param::check(
            "min_rate",
            min_rate,
            min_rate > 0.0 && min_rate <= 1.0,
            "a rate in (0, 1]",
        )?;
        use somrl_traits::__private::try_filled;
        let empty = || Error::EmptyModel {
            n_states,
            n_actions,
        };
        Ok(Self {
            n_states,
            n_actions,
            dim,
            min_rate,
            weights: try_filled(values, 0.0).ok_or_else(empty)?,
            counts: try_filled(pairs, 0).ok_or_else(empty)?,
        })
    }

    /// Situations (rows).
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// Actions per situation.
    pub fn n_actions(&self) -> usize {
        self.n_actions
    }

    /// Inputs per unit.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The learning rate's floor.
    pub fn min_rate(&self) -> f64 {
        self.min_rate
    }

    /// Moves the unit of (`state`, `action`) toward `next`, the input that followed.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`], [`Error::Inconsistent`] for a
    /// `next` of the wrong length, [`Error::NonFinite`] for a NaN or infinite value in it; the
    /// map is then unchanged. Finite inputs keep the map finite: the update is a convex
    /// combination of the unit and `next`.
    pub fn learn(&mut self, state: StateId, action: ActionId, next: &[f64]) -> Result<()> {
        let pair = self.pair(state, action)?;
        self.check_input(next)?;
        let n = self.counts[pair].saturating_add(1);
        let rate = (1.0 / n as f64).max(self.min_rate);
        for (w, &x) in self.weights[pair * self.dim..(pair + 1) * self.dim]
            .iter_mut()
            .zip(next)
        {
            // (1 - rate) w + rate x rather than w + rate (x - w): x - w overflows for inputs of
            // opposite signs near f64::MAX, the convex form never does.
            *w = (1.0 - rate) * *w + rate * x;
        }
        self.counts[pair] = n;
        Ok(())
    }

    /// The input predicted after `action` from `state` (`None` before the pair is first seen).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`].
    pub fn predict(&self, state: StateId, action: ActionId) -> Result<Option<&[f64]>> {
        let pair = self.pair(state, action)?;
        Ok((self.counts[pair] > 0).then(|| &self.weights[pair * self.dim..(pair + 1) * self.dim]))
    }

    /// How many times (`state`, `action`) was learned (saturating at `u64::MAX`).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`].
    pub fn count(&self, state: StateId, action: ActionId) -> Result<u64> {
        Ok(self.counts[self.pair(state, action)?])
    }

    /// Checks an input's length and values.
    pub(crate) fn check_input(&self, x: &[f64]) -> Result<()> {
        if x.len() != self.dim {
            return Err(Error::Inconsistent {
                what: "input length",
                found: x.len().to_string(),
                expected: self.dim.to_string(),
            });
        }
        param::all_finite("input", x)?;
        Ok(())
    }

    fn pair(&self, state: StateId, action: ActionId) -> Result<usize> {
        if state.index() >= self.n_states {
            return Err(Error::StateOutOfRange {
                state: state.index(),
                n_states: self.n_states,
            });
        }
        if action.index() >= self.n_actions {
            return Err(Error::ActionOutOfRange {
                action: action.index(),
                n_actions: self.n_actions,
            });
        }
        Ok(state.index() * self.n_actions + action.index())
    }
}

/// The largest codebook a move map holds (2^28 values, 2 GiB): a bound on what `new` reserves.
const MAX_VALUES: usize = 1 << 28;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rate_floor_tracks_a_moving_input_and_stays_finite_at_the_limits() {
        let mut m = MoveMap::new(1, 1, 1, 0.5).unwrap();
        let (s, a) = (StateId::new(0), ActionId::new(0));
        m.learn(s, a, &[0.0]).unwrap();
        m.learn(s, a, &[8.0]).unwrap(); // rate max(1/2, 0.5) = 0.5
        m.learn(s, a, &[8.0]).unwrap(); // rate max(1/3, 0.5) = 0.5
        assert_eq!(m.predict(s, a).unwrap(), Some(&[6.0][..]));
        let mut big = MoveMap::new(1, 1, 2, 0.1).unwrap();
        for x in [[f64::MAX, -f64::MAX], [-f64::MAX, f64::MAX]] {
            big.learn(s, a, &x).unwrap();
        }
        assert!(
            big.predict(s, a)
                .unwrap()
                .unwrap()
                .iter()
                .all(|v| v.is_finite())
        );
    }

    #[test]
    fn parameters_and_indices_are_checked() {
        assert!(MoveMap::new(0, 1, 1, 0.1).is_err());
        assert!(MoveMap::new(1, 1, 0, 0.1).is_err());
        assert!(MoveMap::new(1, 1, 1, 0.0).is_err());
        assert!(MoveMap::new(1, 1, 1, 1.5).is_err());
        assert!(MoveMap::new(1 << 20, 1 << 10, 1 << 10, 0.1).is_err());
        let m = MoveMap::new(2, 2, 1, 0.1).unwrap();
        assert!(matches!(
            m.predict(StateId::new(2), ActionId::new(0)),
            Err(Error::StateOutOfRange { .. })
        ));
        assert!(matches!(
            m.count(StateId::new(0), ActionId::new(2)),
            Err(Error::ActionOutOfRange { .. })
        ));
    }
}
