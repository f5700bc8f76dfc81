use super::Schedule;
use crate::error::Result;
use crate::param::non_negative;

/// The same value at every step: QT's fixed learning rate 0.9 in the NXT study.
///
/// ```
/// use somrl_traits::{Constant, Schedule};
/// let lr = Constant::new(0.9)?;
/// assert_eq!(lr.value(0), 0.9);
/// assert_eq!(lr.value(1_000_000), 0.9);
/// assert!(Constant::new(f64::NAN).is_err());
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ConstantParams"))]
pub struct Constant {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    value: f64,
}

impl Constant {
    /// A constant schedule; `value` must be finite and at least 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `value` when it is
    /// NaN, infinite or negative.
    pub fn new(value: f64) -> Result<Self> {
        Ok(Self {
            value: non_negative("value", value)?,
        })
    }
}

impl Schedule for Constant {
    #[inline]
    fn value(&self, _step: u64) -> f64 {
        self.value
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        Some((self.value, self.value))
    }
}

#[cfg(feature = "serde")]
super::validated_deserialize!(
    Constant,
    ConstantParams {
        #[serde(with = "crate::serde_float::value")]
        value: f64
    },
    Constant::new
);
