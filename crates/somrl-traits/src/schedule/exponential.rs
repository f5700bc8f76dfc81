use super::Schedule;
use crate::error::Result;
use crate::param::{non_negative, positive};

/// Exponential decay: value(t) = a0 exp(-t / tau).
///
/// [`Exponential::between`] gives the cooling "from `start` to `end` in `steps` steps" that
/// somoclu and Kohonen's SOM_PAK use: tau = steps / ln(start / end).
///
/// ```
/// use somrl_traits::{Exponential, Schedule};
/// let radius = Exponential::new(4.0, 100.0)?;
/// assert_eq!(radius.value(0), 4.0);
/// assert!((radius.value(100) - 4.0 / std::f64::consts::E).abs() < 1e-12);
/// let cool = Exponential::between(10.0, 1.0, 50)?;
/// assert!((cool.value(50) - 1.0).abs() < 1e-12);
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ExponentialParams"))]
pub struct Exponential {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    initial: f64,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_float::value"))]
    time_constant: f64,
}

impl Exponential {
    /// a0 exp(-t / tau): `initial` (a0) finite and at least 0, `time_constant` (tau) finite and
    /// above 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `initial` when it is NaN, infinite or negative, or
    /// `time_constant` when it is NaN, infinite, 0 or negative.
    pub fn new(initial: f64, time_constant: f64) -> Result<Self> {
        Ok(Self {
            initial: non_negative("initial", initial)?,
            time_constant: positive("time_constant", time_constant)?,
        })
    }

    /// The exponential that goes from `start` at step 0 to `end` at step `steps`; needs
    /// `start > end > 0` and `steps >= 1`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `start` or `end` when it is not finite and > 0,
    /// `end` when it is not below `start`, `steps` when it is 0, or `time_constant` when
    /// `start / end` overflows (e.g. 1e300 to 1e-300), which would give a time constant of 0.
    pub fn between(start: f64, end: f64, steps: u64) -> Result<Self> {
        let start = positive("start", start)?;
        let end = positive("end", end)?;
        if end >= start {
            return Err(crate::param::InvalidParameter::new(
                "end",
                end,
                "a value below `start` (an exponential decays)",
            )
            .into());
        }
        if steps == 0 {
            return Err(
                crate::param::InvalidParameter::new("steps", 0.0, "at least 1 step").into(),
            );
        }
        Self::new(start, steps as f64 / (start / end).ln())
    }
}

impl Schedule for Exponential {
    #[inline]
    fn value(&self, step: u64) -> f64 {
        self.initial * (-(step as f64) / self.time_constant).exp()
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        // Non-increasing in the step (exp is monotone): the ends are the first and last values.
        Some((self.value(u64::MAX), self.value(0)))
    }
}

#[cfg(feature = "serde")]
super::validated_deserialize!(
    Exponential,
    ExponentialParams {
        #[serde(with = "crate::serde_float::value")]
        initial: f64,
        #[serde(with = "crate::serde_float::value")]
        time_constant: f64
    },
    Exponential::new
);
