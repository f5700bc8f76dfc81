//! Range checks of schedules at construction: a schedule's [`Schedule::bounds`] against the
//! range its use needs, so that an epsilon of 1.5 or a step size of 2.0 fails where it is given,
//! not at the first step. A schedule without bounds (one of the user's own) passes here and is
//! still checked at every step ([`Error::ScheduleOutOfRange`](crate::Error::ScheduleOutOfRange)).

use somrl_traits::{InvalidParameter, Schedule};

/// The range a schedule's values must lie in: [0, `max`], and above 0 if `positive` (the bounds
/// are the values the schedule actually takes, so a decay that reaches 0 is refused).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Range {
    pub(crate) max: f64,
    pub(crate) positive: bool,
    pub(crate) expected: &'static str,
}

/// Probabilities: epsilon.
pub(crate) const PROBABILITY: Range = Range {
    max: 1.0,
    positive: false,
    expected: "a schedule whose every value is in [0, 1]",
};

/// Step sizes: alpha in (0, 1].
pub(crate) const STEP_SIZE: Range = Range {
    max: 1.0,
    positive: true,
    expected: "a schedule whose every value is in (0, 1]",
};

/// Temperatures: finite and > 0.
pub(crate) const TEMPERATURE: Range = Range {
    max: f64::MAX,
    positive: true,
    expected: "a schedule whose every value is finite and > 0",
};

/// Checks that the bounds of `schedule`, when it has any, lie in `range`; the error names
/// `name` and the end of the bounds that is out of range.
pub(crate) fn check_schedule<S: Schedule + ?Sized>(
    name: &'static str,
    schedule: &S,
    range: Range,
) -> Result<(), InvalidParameter> {
    let Some((low, high)) = schedule.bounds() else {
        return Ok(());
    };
    // Written so that NaN ends fail.
    let (low_ok, high_ok) = (
        low >= 0.0 && (!range.positive || low > 0.0),
        high <= range.max,
    );
    if !low_ok {
        Err(InvalidParameter::new(name, low, range.expected))
    } else if !high_ok {
        Err(InvalidParameter::new(name, high, range.expected))
    } else {
        Ok(())
    }
}

/// Gives a type holding schedules a serde `Deserialize` that runs its checking constructor,
/// through a plain mirror of its fields, so that a saved file cannot hold an epsilon of 1.5.
#[cfg(feature = "serde")]
macro_rules! checked_deserialize {
    ($ty:ident, $raw:ident { $field:ident }) => {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct $raw<S> {
            $field: S,
        }

        impl<S: somrl_traits::Schedule> TryFrom<$raw<S>> for $ty<S> {
            type Error = crate::Error;
            fn try_from(raw: $raw<S>) -> crate::Result<Self> {
                Self::new(raw.$field)
            }
        }
    };
}
#[cfg(feature = "serde")]
pub(crate) use checked_deserialize;

#[cfg(test)]
mod tests {
    use super::*;
    use somrl_traits::{Constant, InverseTime, LinearDecay};

    #[test]
    fn decaying_schedules_pass_and_out_of_range_ends_fail() {
        let lr = InverseTime::new(1.0, 100.0).unwrap();
        assert!(check_schedule("alpha", &lr, STEP_SIZE).is_ok());
        assert!(check_schedule("t", &lr, TEMPERATURE).is_ok());
        let e = check_schedule("alpha", &Constant::new(2.0).unwrap(), STEP_SIZE).unwrap_err();
        assert_eq!((e.name, e.value), ("alpha", 2.0));
        let e = check_schedule("alpha", &Constant::new(0.0).unwrap(), STEP_SIZE).unwrap_err();
        assert_eq!(e.value, 0.0);
        assert!(check_schedule("eps", &Constant::new(0.0).unwrap(), PROBABILITY).is_ok());
        let e = check_schedule("eps", &LinearDecay::new(1.5, 0.1, 10).unwrap(), PROBABILITY);
        assert_eq!(e.unwrap_err().value, 1.5);
    }
}
