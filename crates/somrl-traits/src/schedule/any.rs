use super::{Constant, Exponential, InverseTime, LinearDecay, Scaled, Schedule};

/// Any of this crate's schedules as one type.
///
/// A learner that stores `AnySchedule`s can be saved and loaded without losing which kind of
/// schedule it had (the bug of mushroom-rl #76), and can be configured from a file.
///
/// ```
/// use somrl_traits::{AnySchedule, InverseTime, Schedule};
/// let lr: AnySchedule = InverseTime::new(1.0, 100.0)?.into();
/// let radius = lr.clone().scaled(3.0)?;
/// assert_eq!(radius.value(100), 1.5);
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum AnySchedule {
    /// See [`Constant`].
    Constant(Constant),
    /// See [`LinearDecay`].
    LinearDecay(LinearDecay),
    /// See [`InverseTime`].
    InverseTime(InverseTime),
    /// See [`Exponential`].
    Exponential(Exponential),
    /// See [`Scaled`].
    Scaled(Scaled<Box<AnySchedule>>),
}

impl AnySchedule {
    /// This schedule times `factor` (finite, at least 0).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `factor` when it is
    /// NaN, infinite or negative.
    pub fn scaled(self, factor: f64) -> crate::Result<Self> {
        Ok(Self::Scaled(Scaled::new(Box::new(self), factor)?))
    }
}

impl Schedule for AnySchedule {
    fn value(&self, step: u64) -> f64 {
        match self {
            Self::Constant(s) => s.value(step),
            Self::LinearDecay(s) => s.value(step),
            Self::InverseTime(s) => s.value(step),
            Self::Exponential(s) => s.value(step),
            Self::Scaled(s) => s.value(step),
        }
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        match self {
            Self::Constant(s) => s.bounds(),
            Self::LinearDecay(s) => s.bounds(),
            Self::InverseTime(s) => s.bounds(),
            Self::Exponential(s) => s.bounds(),
            Self::Scaled(s) => s.bounds(),
        }
    }
}

macro_rules! from_schedule {
    ($($ty:ident),*) => {$(
        impl From<$ty> for AnySchedule {
            fn from(s: $ty) -> Self {
                Self::$ty(s)
            }
        }
    )*};
}
from_schedule!(Constant, LinearDecay, InverseTime, Exponential);

impl<S: Into<AnySchedule>> From<Scaled<S>> for AnySchedule {
    fn from(s: Scaled<S>) -> Self {
        let factor = s.factor();
        let inner: AnySchedule = s.inner.into();
        // The factor was checked when `s` was built, so this cannot fail.
        Self::Scaled(Scaled {
            inner: Box::new(inner),
            factor,
        })
    }
}
