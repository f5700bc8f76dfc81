//! [`Policy`] behind `dyn`: a policy chosen at run time, boxed.

use crate::{ActionId, Policy, Rng};

/// The dyn-compatible face of every [`Policy`], so that a policy chosen at run time can be
/// held as a `Box<dyn DynPolicy<Error = ..>>`.
///
/// [`Policy::choose`] is generic over the rng, which a trait object cannot carry; this takes
/// `&mut dyn Rng` instead. Every `Policy` is a `DynPolicy` (a blanket impl), and a `Box` of one
/// is a `Policy` again, so a boxed policy goes wherever a `Policy` goes (a qlearn `Agent`). The
/// choices are the same as the unboxed policy's for the same seed.
///
/// # Example
///
/// ```
/// use somrl_traits::{ActionId, DynPolicy, Error, Policy, Rng};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// struct First;
/// impl Policy for First {
///     type Error = Error;
///     fn choose<R: Rng + ?Sized>(&self, v: &[f64], _: u64, _: &mut R) -> Result<ActionId, Error> {
///         if v.is_empty() { Err(Error::NoActions) } else { Ok(ActionId::new(0)) }
///     }
/// }
/// struct Last;
/// impl Policy for Last {
///     type Error = Error;
///     fn choose<R: Rng + ?Sized>(&self, v: &[f64], _: u64, _: &mut R) -> Result<ActionId, Error> {
///         v.len().checked_sub(1).map(ActionId::new).ok_or(Error::NoActions)
///     }
/// }
///
/// let last = true; // known only at run time
/// let policy: Box<dyn DynPolicy<Error = Error>> = if last { Box::new(Last) } else { Box::new(First) };
/// let mut rng = StdRng::seed_from_u64(0);
/// assert_eq!(policy.choose(&[0.0, 1.0, 2.0], 0, &mut rng)?, ActionId::new(2));
/// # Ok::<(), Error>(())
/// ```
pub trait DynPolicy {
    /// [`Policy::Error`].
    type Error: std::error::Error;

    /// [`Policy::choose`] with a dyn rng.
    ///
    /// # Errors
    ///
    /// As [`Policy::choose`].
    fn dyn_choose(
        &self,
        values: &[f64],
        step: u64,
        rng: &mut dyn Rng,
    ) -> Result<ActionId, Self::Error>;
}

impl<P: Policy> DynPolicy for P {
    type Error = P::Error;

    fn dyn_choose(
        &self,
        values: &[f64],
        step: u64,
        rng: &mut dyn Rng,
    ) -> Result<ActionId, P::Error> {
        self.choose(values, step, rng)
    }
}

/// A boxed policy (`Box<dyn DynPolicy<..>>`, with or without `+ Send`) is a [`Policy`].
impl<T: DynPolicy + ?Sized> Policy for Box<T> {
    type Error = T::Error;

    fn choose<R: Rng + ?Sized>(
        &self,
        values: &[f64],
        step: u64,
        mut rng: &mut R,
    ) -> Result<ActionId, T::Error> {
        // `&mut R` is a sized rng even when `R` is not, so it coerces to `&mut dyn Rng`.
        (**self).dyn_choose(values, step, &mut rng)
    }
}
