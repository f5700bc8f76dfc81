use super::Schedule;
use crate::error::Result;
use crate::param::non_negative;

/// A straight line from `start` at step 0 to `end` at step `steps`, then `end` for ever:
///
/// value(t) = start + (end - start) min(t, T) / T.
///
/// This is both of the VSAM paper's schedules: eq. 4, alpha(t) = alpha0 (1 - t/T), is
/// `LinearDecay::new(alpha0, 0.0, T)`; eq. 5, N_c = (d0 - 1)(1 - t/T) + 1, is
/// `LinearDecay::new(d0, 1.0, T)`. `end` may exceed `start` (a ramp up).
///
/// ```
/// use somrl_traits::{LinearDecay, Schedule};
/// // VSAM eq. 4 with alpha0 = 0.5, T = 200
/// let alpha = LinearDecay::new(0.5, 0.0, 200)?;
/// assert_eq!(alpha.value(0), 0.5);
/// assert_eq!(alpha.value(100), 0.25);
/// assert_eq!(alpha.value(200), 0.0);
/// assert_eq!(alpha.value(500), 0.0);
/// // VSAM eq. 5 with d0 = 5: N_c goes from 5 to 1
/// let n_c = LinearDecay::new(5.0, 1.0, 200)?;
/// assert_eq!(n_c.value(100), 3.0);
/// assert!(LinearDecay::new(0.5, 0.0, 0).is_err());
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "LinearDecayParams"))]
pub struct LinearDecay {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    start: f64,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    end: f64,
    steps: u64,
}

impl LinearDecay {
    /// A line from `start` to `end` over `steps` steps. Both values must be finite and at least
    /// 0; `steps` must be at least 1.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `start` or `end` when it is NaN, infinite or
    /// negative, or `steps` when it is 0.
    pub fn new(start: f64, end: f64, steps: u64) -> Result<Self> {
        let start = non_negative("start", start)?;
        let end = non_negative("end", end)?;
        if steps == 0 {
            return Err(
                crate::param::InvalidParameter::new("steps", 0.0, "at least 1 step").into(),
            );
        }
        Ok(Self { start, end, steps })
    }

    /// The number of steps T over which the value changes.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}

impl Schedule for LinearDecay {
    #[inline]
    fn value(&self, step: u64) -> f64 {
        let fraction = step.min(self.steps) as f64 / self.steps as f64;
        let value = self.start + (self.end - self.start) * fraction;
        // Rounding can take the interpolation an ulp past `end` (0.9 + (0.1 - 0.9) is
        // 0.09999999999999998): clamped, so that the value stays within `bounds`.
        value.clamp(self.start.min(self.end), self.start.max(self.end))
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        Some((self.start.min(self.end), self.start.max(self.end)))
    }
}

#[cfg(feature = "serde")]
super::validated_deserialize!(
    LinearDecay,
    LinearDecayParams {
        #[serde(with = "crate::serde_float::value")]
        start: f64,
        #[serde(with = "crate::serde_float::value")]
        end: f64,
        steps: u64
    },
    LinearDecay::new
);
