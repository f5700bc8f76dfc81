use super::Schedule;
use crate::error::Result;
use crate::param::non_negative;

/// Another schedule times a constant: the NXT study's SOM radius = 3 x learning rate and
/// epsilon = learning rate / 4, which follow the learning rate step for step.
///
/// ```
/// use somrl_traits::{InverseTime, Scaled, Schedule};
/// let lr = InverseTime::new(1.0, 100.0)?;
/// let epsilon = Scaled::new(lr, 0.25)?;
/// assert_eq!(epsilon.value(100), 0.125);
/// assert_eq!(epsilon.inner(), &lr);
/// assert!(Scaled::new(lr, -1.0).is_err());
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "ScaledParams<S>",
        bound(deserialize = "S: serde::Deserialize<'de>")
    )
)]
pub struct Scaled<S> {
    pub(super) inner: S,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    pub(super) factor: f64,
}

impl<S> Scaled<S> {
    /// `factor` x `inner`; `factor` must be finite and at least 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `factor` when it is NaN, infinite or negative.
    pub fn new(inner: S, factor: f64) -> Result<Self> {
        Ok(Self {
            inner,
            factor: non_negative("factor", factor)?,
        })
    }

    /// The schedule being scaled.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The constant factor.
    pub fn factor(&self) -> f64 {
        self.factor
    }
}

impl<S: Schedule> Schedule for Scaled<S> {
    #[inline]
    fn value(&self, step: u64) -> f64 {
        self.factor * self.inner.value(step)
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        // The factor is >= 0, so the order of the ends is kept.
        self.inner
            .bounds()
            .map(|(low, high)| (self.factor * low, self.factor * high))
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScaledParams<S> {
    inner: S,
    #[serde(with = "crate::serde_float::value")]
    factor: f64,
}

#[cfg(feature = "serde")]
impl<S> TryFrom<ScaledParams<S>> for Scaled<S> {
    type Error = crate::Error;
    fn try_from(raw: ScaledParams<S>) -> Result<Self> {
        Self::new(raw.inner, raw.factor)
    }
}
