use super::check_values;
use crate::bounds::{TEMPERATURE, check_schedule};
use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, AnySchedule, Policy, Schedule};

/// Boltzmann exploration: P(a) = exp(Q(a) / tau(t)) / sum_b exp(Q(b) / tau(t)), computed with
/// the maximum subtracted so that large values do not overflow. tau(t) must be positive; small
/// tau approaches greedy, large tau uniform.
///
/// ```
/// use qlearn::Softmax;
/// use somrl_traits::{Constant, Policy};
/// let p = Softmax::new(Constant::new(1.0)?)?;
/// assert!(Softmax::new(Constant::new(0.0)?).is_err()); // tau must be > 0
/// let mut rng = rand::rngs::StdRng::seed_from_u64(2);
/// # use rand::SeedableRng;
/// let ones = (0..10_000).filter(|_| p.choose(&[0.0, 1.0], 0, &mut rng).unwrap().index() == 1).count();
/// // e / (1 + e) = 0.731
/// assert!((7000..7600).contains(&ones));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "SoftmaxRaw<S>",
        bound(deserialize = "S: Schedule + serde::Deserialize<'de>")
    )
)]
pub struct Softmax<S = AnySchedule> {
    /// tau(t) > 0. Private, so that a checked schedule cannot be swapped for one out of range.
    temperature: S,
}

impl<S: Schedule> Softmax<S> {
    /// Softmax with temperature `tau(t)`. Every value the schedule can take must be finite and > 0: checked here
    /// with [`Schedule::bounds`] (a schedule without bounds is checked at every step instead).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `temperature` when the schedule's bounds leave that range
    /// (a constant of 0).
    pub fn new(temperature: S) -> Result<Self> {
        check_schedule("temperature", &temperature, TEMPERATURE)?;
        Ok(Self { temperature })
    }

    /// The schedule temperature(t).
    ///
    /// ```
    /// use somrl_traits::{Constant, Schedule};
    /// let p = qlearn::Softmax::new(Constant::new(0.25)?)?;
    /// assert_eq!(p.temperature().value(0), 0.25);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn temperature(&self) -> &S {
        &self.temperature
    }
}

#[cfg(feature = "serde")]
crate::bounds::checked_deserialize!(Softmax, SoftmaxRaw { temperature });

impl<S: Schedule> Policy for Softmax<S> {
    type Error = Error;

    fn choose<R: Rng + ?Sized>(&self, values: &[f64], step: u64, rng: &mut R) -> Result<ActionId> {
        check_values(values)?;
        let tau = self.temperature.value(step);
        if !(tau > 0.0 && tau.is_finite()) {
            return Err(Error::ScheduleOutOfRange {
                name: "temperature",
                step,
                value: tau,
                expected: "a finite temperature > 0",
            });
        }
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let weight = |v: f64| {
            let d = v - max;
            // Values of both signs near f64::MAX: v - max overflows to -inf, and the weight to
            // 0, where exp((v - max) / tau) can be far from 0 for a large tau; halve first.
            let z = if d.is_finite() {
                d / tau
            } else {
                (v / 2.0 - max / 2.0) / (tau / 2.0)
            };
            z.exp()
        };
        let total: f64 = values.iter().map(|v| weight(*v)).sum();
        let mut u = rng.random::<f64>() * total;
        for (a, v) in values.iter().enumerate() {
            let w = weight(*v);
            if u < w {
                return Ok(ActionId::new(a));
            }
            u -= w;
        }
        // The maximum has weight 1 > 0, so rounding is the only way here: the last action
        // with a non-zero weight.
        let last = values.iter().rposition(|v| weight(*v) > 0.0).unwrap_or(0);
        Ok(ActionId::new(last))
    }
}
