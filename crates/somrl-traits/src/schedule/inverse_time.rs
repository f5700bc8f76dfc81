use super::Schedule;
use crate::error::Result;
use crate::param::{non_negative, positive};

/// Inverse-time decay: value(t) = a0 / (1 + t / k).
///
/// The NXT study's learning rate 1/(1 + t/100) is `InverseTime::new(1.0, 100.0)`. MiniSom's
/// default `asymptotic_decay`, a0 / (1 + t / (T/2)) for `T` training steps, is
/// [`InverseTime::minisom`].
///
/// ```
/// use somrl_traits::{InverseTime, Schedule};
/// let lr = InverseTime::new(1.0, 100.0)?;
/// assert_eq!(lr.value(0), 1.0);
/// assert_eq!(lr.value(300), 0.25);
/// let sigma = InverseTime::minisom(2.0, 1000)?; // k = 500
/// assert_eq!(sigma.value(500), 1.0);
/// assert!(InverseTime::new(1.0, 0.0).is_err());
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "InverseTimeParams"))]
pub struct InverseTime {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    initial: f64,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    k: f64,
}

impl InverseTime {
    /// a0 / (1 + t / k): `initial` (a0) finite and at least 0, `k` finite and above 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `initial` when it is
    /// NaN, infinite or negative, or `k` when it is NaN, infinite, 0 or negative.
    pub fn new(initial: f64, k: f64) -> Result<Self> {
        Ok(Self {
            initial: non_negative("initial", initial)?,
            k: positive("k", k)?,
        })
    }

    /// MiniSom's `asymptotic_decay` for a run of `steps` iterations: k = steps / 2, computed
    /// in floating point as Python 3 does (so an odd `steps` gives a half-integer k).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `initial` when it is
    /// NaN, infinite or negative, or `steps` when it is 0.
    pub fn minisom(initial: f64, steps: u64) -> Result<Self> {
        if steps == 0 {
            // Named as the caller gave it, not as the k = 0 it would make.
            return Err(
                crate::param::InvalidParameter::new("steps", 0.0, "at least 1 step").into(),
            );
        }
        Self::new(initial, steps as f64 / 2.0)
    }
}

impl Schedule for InverseTime {
    #[inline]
    fn value(&self, step: u64) -> f64 {
        self.initial / (1.0 + step as f64 / self.k)
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        // Non-increasing in the step, also as computed: each operation is monotone.
        Some((self.value(u64::MAX), self.value(0)))
    }
}

#[cfg(feature = "serde")]
super::validated_deserialize!(
    InverseTime,
    InverseTimeParams {
        #[serde(with = "crate::serde_float::value")]
        initial: f64,
        #[serde(with = "crate::serde_float::value")]
        k: f64
    },
    InverseTime::new
);
