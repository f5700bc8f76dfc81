//! Turning an observation into one of finitely many states.

use crate::StateId;

/// Maps an observation `X` to one of [`n_states`](Quantizer::n_states) discrete states.
///
/// Implemented by `som_core::Som` (the best-matching unit of a sensor vector or image) and by
/// qlearn's fixed discretizers (sonar bins and their products). `X` may be unsized, so a
/// quantizer can take `[f32]` slices directly.
///
/// Quantizing is fallible: an observation of the wrong length or with a NaN in it is an
/// error of the implementer's own type, never a panic.
///
/// # Example
///
/// A quantizer of one reading into "near" (0) and "far" (1):
///
/// ```
/// use somrl_traits::{Quantizer, StateId};
///
/// #[derive(Debug)]
/// struct NotFinite;
/// impl std::fmt::Display for NotFinite {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
///         write!(f, "reading is not finite")
///     }
/// }
/// impl std::error::Error for NotFinite {}
///
/// struct NearFar(f64);
/// impl Quantizer<f64> for NearFar {
///     type Error = NotFinite;
///     fn n_states(&self) -> usize { 2 }
///     fn quantize(&self, x: &f64) -> Result<StateId, NotFinite> {
///         if !x.is_finite() { return Err(NotFinite); }
///         Ok(StateId::new(usize::from(*x >= self.0)))
///     }
/// }
///
/// let q = NearFar(20.0);
/// assert_eq!(q.quantize(&5.0).unwrap(), StateId::new(0));
/// assert_eq!(q.quantize(&90.0).unwrap(), StateId::new(1));
/// assert!(q.quantize(&f64::NAN).is_err());
/// ```
pub trait Quantizer<X: ?Sized> {
    /// What goes wrong with a malformed observation.
    type Error: std::error::Error;

    /// How many states there are; every [`quantize`](Quantizer::quantize) result is below it.
    fn n_states(&self) -> usize;

    /// The state of observation `x`.
    ///
    /// # Errors
    ///
    /// `Self::Error` when `x` is malformed for this quantizer: wrong dimension, NaN or
    /// infinite values, or anything else the implementer cannot place in a state.
    fn quantize(&self, x: &X) -> Result<StateId, Self::Error>;
}

/// A [`Quantizer`] that learns while it quantizes, as the NXT study's online SOMs do: each
/// observation first adapts the quantizer (at learning step `step`), then its state is returned.
///
/// Implemented by `som_core::Som` (one online step of Kohonen's rule, then the winner).
///
/// # Example
///
/// A running-mean threshold that splits readings into below and above the mean so far:
///
/// ```
/// use somrl_traits::{AdaptiveQuantizer, Quantizer, StateId};
///
/// struct MeanSplit { mean: f64, n: u64 }
/// impl Quantizer<f64> for MeanSplit {
///     type Error = std::convert::Infallible;
///     fn n_states(&self) -> usize { 2 }
///     fn quantize(&self, x: &f64) -> Result<StateId, Self::Error> {
///         Ok(StateId::new(usize::from(*x >= self.mean)))
///     }
/// }
/// impl AdaptiveQuantizer<f64> for MeanSplit {
///     fn adapt(&mut self, x: &f64, _step: u64) -> Result<StateId, Self::Error> {
///         self.n += 1;
///         self.mean += (x - self.mean) / self.n as f64;
///         self.quantize(x)
///     }
/// }
///
/// let mut q = MeanSplit { mean: 0.0, n: 0 };
/// q.adapt(&10.0, 0).unwrap();
/// assert_eq!(q.adapt(&0.0, 1).unwrap(), StateId::new(0)); // mean is now 5
/// assert_eq!(q.quantize(&7.0).unwrap(), StateId::new(1));
/// ```
pub trait AdaptiveQuantizer<X: ?Sized>: Quantizer<X> {
    /// Adapts to `x` at learning step `step`, then returns the state of `x`.
    ///
    /// # Errors
    ///
    /// `Self::Error` when `x` is malformed (as for [`Quantizer::quantize`]) or the
    /// adaptation would make the quantizer invalid; the quantizer is then left unchanged.
    fn adapt(&mut self, x: &X, step: u64) -> Result<StateId, Self::Error>;
}

impl<X: ?Sized, Q: Quantizer<X> + ?Sized> Quantizer<X> for &Q {
    type Error = Q::Error;
    fn n_states(&self) -> usize {
        (**self).n_states()
    }
    fn quantize(&self, x: &X) -> Result<StateId, Self::Error> {
        (**self).quantize(x)
    }
}

impl<X: ?Sized, Q: Quantizer<X> + ?Sized> Quantizer<X> for &mut Q {
    type Error = Q::Error;
    fn n_states(&self) -> usize {
        (**self).n_states()
    }
    fn quantize(&self, x: &X) -> Result<StateId, Self::Error> {
        (**self).quantize(x)
    }
}

impl<X: ?Sized, Q: AdaptiveQuantizer<X> + ?Sized> AdaptiveQuantizer<X> for &mut Q {
    fn adapt(&mut self, x: &X, step: u64) -> Result<StateId, Self::Error> {
        (**self).adapt(x, step)
    }
}
