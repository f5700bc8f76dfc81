//! The step size alpha of an update: from a schedule of the global step, or from visit counts.

use crate::bounds::{STEP_SIZE, check_schedule};
use crate::error::{Error, Result};
use somrl_traits::{AnySchedule, Schedule, param};

/// Where the step size alpha of each update comes from.
///
/// - [`StepSize::Global`]: alpha = schedule(t) at global learning step t. The NXT study's
///   1/(1 + t/100) is `StepSize::Global(InverseTime::new(1.0, 100.0)?.into())`; QT's fixed 0.9 a
///   [`Constant`](somrl_traits::Constant).
/// - [`StepSize::VisitCount`]: alpha = 1 / n(s, a)^w after the n-th update of (s, a), with w in
///   (0, 1]; w = 1 is the sample average, w in (0.5, 1] satisfies the Robbins-Monro conditions.
///
/// Every alpha must lie in (0, 1]; a schedule that leaves that range at some step gives
/// [`Error::ScheduleOutOfRange`] at that step.
///
/// ```
/// use qlearn::StepSize;
/// use somrl_traits::InverseTime;
/// let nxt: StepSize = StepSize::Global(InverseTime::new(1.0, 100.0)?.into());
/// assert_eq!(nxt.alpha(100, 1)?, 0.5);
/// let avg: StepSize = StepSize::visit_count(1.0)?;
/// assert_eq!(avg.alpha(0, 4)?, 0.25);
/// assert!(StepSize::visit_count(0.0).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "StepSizeRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
#[non_exhaustive]
pub enum StepSize<S = AnySchedule> {
    /// alpha = schedule(t).
    Global(S),
    /// alpha = 1 / n(s, a)^exponent.
    VisitCount {
        /// w, in (0, 1].
        #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
        exponent: f64,
    },
}

impl StepSize {
    /// alpha = 1 / n(s, a)^exponent, with `exponent` in (0, 1].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for an exponent outside (0, 1].
    pub fn visit_count(exponent: f64) -> Result<Self> {
        Ok(Self::VisitCount {
            exponent: check_exponent(exponent)?,
        })
    }
}

impl<S> StepSize<S> {
    /// The same step size with its schedule borrowed (as `Option::as_ref`), for code that
    /// needs a `StepSize` without giving up or cloning its own.
    ///
    /// ```
    /// use qlearn::StepSize;
    /// use somrl_traits::Constant;
    /// let owned = StepSize::Global(Constant::new(0.5)?);
    /// let borrowed: StepSize<&Constant> = owned.as_ref();
    /// assert_eq!(borrowed, StepSize::Global(&Constant::new(0.5)?));
    /// # Ok::<(), somrl_traits::Error>(())
    /// ```
    pub fn as_ref(&self) -> StepSize<&S> {
        match self {
            Self::Global(schedule) => StepSize::Global(schedule),
            Self::VisitCount { exponent } => StepSize::VisitCount {
                exponent: *exponent,
            },
        }
    }
}

impl<S: Schedule> StepSize<S> {
    /// alpha = `schedule(t)`, whose every value must lie in (0, 1]: checked here with
    /// [`Schedule::bounds`]. (The variant [`StepSize::Global`] itself takes any schedule; the
    /// agent's builder checks it with [`check`](StepSize::check).)
    ///
    /// ```
    /// use qlearn::StepSize;
    /// use somrl_traits::{Constant, InverseTime};
    /// assert!(StepSize::global(InverseTime::new(1.0, 100.0)?).is_ok());
    /// assert!(StepSize::global(Constant::new(2.0)?).is_err()); // a step size of 2.0
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `step_size` when the schedule's bounds leave (0, 1].
    pub fn global(schedule: S) -> Result<Self> {
        let s = Self::Global(schedule);
        s.check()?;
        Ok(s)
    }

    /// Checks that every alpha this step size can give lies in (0, 1]: the schedule's
    /// [`bounds`](Schedule::bounds) for [`StepSize::Global`] (a schedule without bounds passes,
    /// and is checked at every step), the exponent for [`StepSize::VisitCount`].
    ///
    /// ```
    /// use qlearn::StepSize;
    /// use somrl_traits::Constant;
    /// assert!(StepSize::Global(Constant::new(2.0)?).check().is_err());
    /// assert!(StepSize::<Constant>::VisitCount { exponent: 0.0 }.check().is_err());
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `step_size` or `exponent`.
    pub fn check(&self) -> Result<()> {
        match self {
            Self::Global(s) => check_schedule("step_size", s, STEP_SIZE)?,
            Self::VisitCount { exponent } => {
                check_exponent(*exponent)?;
            }
        }
        Ok(())
    }
}

impl<S> StepSize<S> {
    /// Whether visit counts must be kept.
    pub fn needs_counts(&self) -> bool {
        matches!(self, Self::VisitCount { .. })
    }
}

impl<S: Schedule> StepSize<S> {
    /// alpha at global step `step` for the `visits`-th update of a pair (visits >= 1).
    ///
    /// # Errors
    ///
    /// [`Error::ScheduleOutOfRange`] when the value is outside (0, 1] (a schedule that leaves
    /// that range, a loaded exponent outside (0, 1]).
    #[inline]
    pub fn alpha(&self, step: u64, visits: u64) -> Result<f64> {
        let a = match self {
            Self::Global(s) => s.value(step),
            Self::VisitCount { exponent } => {
                let n = visits.max(1) as f64;
                if *exponent == 1.0 {
                    1.0 / n
                } else {
                    n.powf(-exponent)
                }
            }
        };
        // a in (0, 1] in one integer comparison: the bits of a float with the sign bit clear
        // order as the float does, +0 is 0 (wrapping to the largest bits by the subtraction)
        // and a negative number or a NaN has bits above 1.0's; so the bits minus one are
        // below 1.0's exactly for the floats from the smallest subnormal to 1.
        if a.to_bits().wrapping_sub(1) < 1.0f64.to_bits() {
            Ok(a)
        } else {
            Err(Error::ScheduleOutOfRange {
                name: "step size",
                step,
                value: a,
                expected: "a step size in (0, 1]",
            })
        }
    }
}

impl<S> From<S> for StepSize<S>
where
    S: Schedule,
{
    fn from(s: S) -> Self {
        Self::Global(s)
    }
}

/// The exponent w of a visit-count step size, in (0, 1].
fn check_exponent(exponent: f64) -> Result<f64> {
    let ok = exponent > 0.0 && exponent <= 1.0;
    Ok(param::check(
        "exponent",
        exponent,
        ok,
        "a number in (0, 1]",
    )?)
}

/// A step size as saved, checked on load as [`StepSize::global`] and
/// [`StepSize::visit_count`] check it.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(rename_all = "snake_case")]
enum StepSizeRaw<S> {
    Global(S),
    VisitCount {
        #[serde(with = "somrl_traits::serde_float::value")]
        exponent: f64,
    },
}

#[cfg(feature = "serde")]
impl<S: Schedule> TryFrom<StepSizeRaw<S>> for StepSize<S> {
    type Error = Error;
    fn try_from(raw: StepSizeRaw<S>) -> Result<Self> {
        match raw {
            StepSizeRaw::Global(s) => Self::global(s),
            StepSizeRaw::VisitCount { exponent } => Ok(Self::VisitCount {
                exponent: check_exponent(exponent)?,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::StepSize;
    use somrl_traits::Schedule;

    /// A schedule that answers any value (a user's own could).
    struct AnyValue(f64);
    impl Schedule for AnyValue {
        fn value(&self, _step: u64) -> f64 {
            self.0
        }
    }

    #[test]
    fn alpha_accepts_exactly_zero_excluded_to_one() {
        let values = [
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            f64::MIN_POSITIVE,
            0.1,
            1.0 - f64::EPSILON / 2.0,
            1.0,
            1.0 + f64::EPSILON,
            -1.0,
            1e300,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for a in values {
            let direct = a > 0.0 && a <= 1.0;
            let got = StepSize::Global(AnyValue(a)).alpha(3, 1);
            assert_eq!(got.is_ok(), direct, "{a}");
            if let Ok(v) = got {
                assert_eq!(v.to_bits(), a.to_bits());
            }
        }
    }
}
