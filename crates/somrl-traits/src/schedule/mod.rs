//! Schedules: a value as a function of the learning step, for learning rates, neighbourhood
//! radii, exploration rates and temperatures.
//!
//! | schedule | value at step t | the papers' and anchors' uses |
//! |---|---|---|
//! | [`Constant`] | c | QT's fixed learning rate 0.9 |
//! | [`LinearDecay`] | start + (end - start) min(t, T) / T | VSAM eq. 4 (alpha) and eq. 5 (N_c) |
//! | [`InverseTime`] | a0 / (1 + t / k) | the NXT study's 1/(1+t/100); MiniSom's asymptotic decay (k = T/2) |
//! | [`Exponential`] | a0 exp(-t / tau) | Kohonen's and somoclu's exponential cooling |
//! | [`Scaled`] | factor x inner(t) | the NXT study's radius = 3 lr and epsilon = lr / 4 |
//! | [`AnySchedule`] | any of the above | one serializable type, so a saved agent keeps its schedules' kinds |
//!
//! Every constructor checks its parameters and returns [`Error::InvalidParameter`] naming the
//! one that is NaN, infinite, negative or zero where it must not be; a deserialized schedule
//! goes through the same check.
//!
//! ```
//! use somrl_traits::{InverseTime, Scaled, Schedule};
//!
//! // The NXT study: lr = 1/(1 + t/100), SOM radius = 3 lr, epsilon = lr / 4.
//! let lr = InverseTime::new(1.0, 100.0)?;
//! let radius = Scaled::new(lr, 3.0)?;
//! let epsilon = Scaled::new(lr, 0.25)?;
//! assert_eq!(lr.value(100), 0.5);
//! assert_eq!(radius.value(100), 1.5);
//! assert_eq!(epsilon.value(0), 0.25);
//! # Ok::<(), somrl_traits::Error>(())
//! ```
//!
//! [`Error::InvalidParameter`]: crate::Error::InvalidParameter

mod any;
mod constant;
mod exponential;
mod inverse_time;
mod linear;
mod scaled;

pub use any::AnySchedule;
pub use constant::Constant;
pub use exponential::Exponential;
pub use inverse_time::InverseTime;
pub use linear::LinearDecay;
pub use scaled::Scaled;

/// A value that depends on the learning step `t = 0, 1, 2, ...`.
///
/// Implemented by the schedules of this module; implement it for a schedule of your own and
/// every learner in somrl takes it.
///
/// ```
/// use somrl_traits::Schedule;
///
/// /// Halves every 10 steps.
/// struct Halving;
/// impl Schedule for Halving {
///     fn value(&self, step: u64) -> f64 { 0.5f64.powi((step / 10) as i32) }
/// }
/// assert_eq!(Halving.value(25), 0.25);
/// ```
pub trait Schedule {
    /// The value at step `step`.
    fn value(&self, step: u64) -> f64;

    /// The least and the greatest value the schedule takes, as computed, at any step from 0 to
    /// `u64::MAX`, when the schedule knows them; `None` (the default) when it cannot say.
    ///
    /// Every schedule of this module knows them (each is monotone in the step, so they are its
    /// values at step 0 and at its last step, `u64::MAX` for those that never stop changing), so
    /// a learner checks a schedule's whole range once, when it is built: an exploration rate that
    /// would leave [0, 1] at step 10,000, or a step size that reaches 0 (a linear decay to 0, an
    /// exponential that underflows to 0 near step 745 time constants), fails at `build()`. Only a
    /// schedule that returns `None` is checked at each use.
    ///
    /// ```
    /// use somrl_traits::{Exponential, InverseTime, LinearDecay, Schedule};
    /// assert_eq!(LinearDecay::new(0.9, 0.1, 100)?.bounds(), Some((0.1, 0.9)));
    /// // a0 / (1 + t / k) falls towards 0 and is still above it at the last step.
    /// let (low, high) = InverseTime::new(1.0, 100.0)?.bounds().unwrap();
    /// assert!(low > 0.0 && low < 1e-16 && high == 1.0);
    /// // exp(-t / tau) underflows to 0.
    /// assert_eq!(Exponential::new(1.0, 10.0)?.bounds(), Some((0.0, 1.0)));
    /// # Ok::<(), somrl_traits::Error>(())
    /// ```
    fn bounds(&self) -> Option<(f64, f64)> {
        None
    }
}

impl<S: Schedule + ?Sized> Schedule for &S {
    fn value(&self, step: u64) -> f64 {
        (**self).value(step)
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        (**self).bounds()
    }
}

impl<S: Schedule + ?Sized> Schedule for Box<S> {
    fn value(&self, step: u64) -> f64 {
        (**self).value(step)
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        (**self).bounds()
    }
}

/// Gives a schedule type a serde `Deserialize` that runs the checking constructor, through a
/// plain mirror of its fields, so that a saved file cannot smuggle in a NaN rate.
#[cfg(feature = "serde")]
macro_rules! validated_deserialize {
    ($ty:ident, $raw:ident { $($(#[$attr:meta])* $field:ident : $fty:ty),* $(,)? }, $ctor:path) => {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct $raw { $($(#[$attr])* $field: $fty),* }

        impl TryFrom<$raw> for $ty {
            type Error = crate::Error;
            fn try_from(raw: $raw) -> crate::Result<Self> {
                $ctor($(raw.$field),*)
            }
        }
    };
}
#[cfg(feature = "serde")]
pub(crate) use validated_deserialize;
