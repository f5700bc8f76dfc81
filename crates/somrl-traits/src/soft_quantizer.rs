//! Turning an observation into a degree of membership in every state (a soft encoding).

use crate::{Quantizer, StateId};

/// A [`Quantizer`] that also says how much an observation belongs to every state: a soft
/// encoding, so that a learner can share what it learns between neighbouring states (soft
/// state aggregation, Singh, Jaakkola and Jordan 1995; the memberships of fuzzy Q-learning,
/// Glorennec and Jouffe 1997).
///
/// [`memberships`](SoftQuantizer::memberships) writes one value per state into a caller's
/// buffer (so that an encoding allocates nothing); the values are finite, at least 0, and sum
/// to 1 (up to rounding). It returns the hard state [`Quantizer::quantize`] would give, which
/// has the largest membership (ties: whichever the implementer documents).
///
/// Implemented by `som_core::SoftSom` (a map with a membership rule: a Gaussian of the lattice
/// distance around the winner, or normalized inverse distances).
///
/// # Example
///
/// Two states, "near" and "far", shared linearly between 10 and 30:
///
/// ```
/// use somrl_traits::{Quantizer, SoftQuantizer, StateId};
///
/// struct Ramp;
/// impl Quantizer<f64> for Ramp {
///     type Error = std::convert::Infallible;
///     fn n_states(&self) -> usize { 2 }
///     fn quantize(&self, x: &f64) -> Result<StateId, Self::Error> {
///         Ok(StateId::new(usize::from(*x >= 20.0)))
///     }
/// }
/// impl SoftQuantizer<f64> for Ramp {
///     fn memberships(&self, x: &f64, out: &mut [f64]) -> Result<StateId, Self::Error> {
///         let far = ((x - 10.0) / 20.0).clamp(0.0, 1.0);
///         out[0] = 1.0 - far;
///         out[1] = far;
///         self.quantize(x)
///     }
/// }
///
/// let mut m = [0.0; 2];
/// assert_eq!(Ramp.memberships(&15.0, &mut m).unwrap(), StateId::new(0));
/// assert_eq!(m, [0.75, 0.25]);
/// ```
pub trait SoftQuantizer<X: ?Sized>: Quantizer<X> {
    /// Writes the membership of `x` in every state into `out` (one value per state: `out` is
    /// [`n_states`](Quantizer::n_states) long) and returns the hard state of `x`.
    ///
    /// The values are finite, non-negative and sum to 1 for any `x` the quantizer accepts.
    ///
    /// # Errors
    ///
    /// `Self::Error` when `x` is malformed (as for [`Quantizer::quantize`]) or `out` is not
    /// `n_states` long; `out` may then hold anything.
    fn memberships(&self, x: &X, out: &mut [f64]) -> Result<StateId, Self::Error>;
}

impl<X: ?Sized, Q: SoftQuantizer<X> + ?Sized> SoftQuantizer<X> for &Q {
    fn memberships(&self, x: &X, out: &mut [f64]) -> Result<StateId, Self::Error> {
        (**self).memberships(x, out)
    }
}

impl<X: ?Sized, Q: SoftQuantizer<X> + ?Sized> SoftQuantizer<X> for &mut Q {
    fn memberships(&self, x: &X, out: &mut [f64]) -> Result<StateId, Self::Error> {
        (**self).memberships(x, out)
    }
}
