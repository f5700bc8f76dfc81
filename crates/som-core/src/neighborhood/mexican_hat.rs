use super::{Neighborhood, gaussian};
use somrl_traits::{AnySchedule, Schedule};

/// The Mexican hat (Ricker wavelet): h = alpha(t) exp(-d^2 / (2 sigma^2)) (1 - d^2 / sigma^2).
///
/// Units beyond sigma get a negative h and are pushed away from the sample, as in MiniSom's
/// `mexican_hat`. With sigma(t) = 0 only the winner moves, and so with a sigma whose square
/// underflows to 0.
///
/// ```
/// use som_core::{MexicanHat, Neighborhood};
/// use somrl_traits::Constant;
/// let m = MexicanHat::new(Constant::new(1.0)?, Constant::new(1.0)?);
/// let h = m.kernel(0);
/// assert_eq!(h(0.0), 1.0);
/// assert_eq!(h(1.0), 0.0);
/// assert!(h(4.0) < 0.0);
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct MexicanHat<L = AnySchedule, S = AnySchedule> {
    /// alpha(t). Online training only: batch training ignores it (it cancels in the
    /// weighted mean; see the [module docs](super)).
    pub learning_rate: L,
    /// sigma(t), in lattice units.
    pub sigma: S,
}

impl<L, S> MexicanHat<L, S> {
    /// alpha(t) exp(-d^2 / (2 sigma^2)) (1 - d^2 / sigma^2).
    pub fn new(learning_rate: L, sigma: S) -> Self {
        Self {
            learning_rate,
            sigma,
        }
    }
}

impl<L: Schedule, S: Schedule> Neighborhood for MexicanHat<L, S> {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let alpha = self.learning_rate.value(step);
        let sigma = self.sigma.value(step);
        move |d2| {
            let g = gaussian(d2, sigma);
            // sigma^2 = 0 (sigma 0, or so small that its square underflows) is the winner-only
            // limit; and where the Gaussian factor is 0, so is h (without it, 0 x -inf = NaN
            // once d^2 / sigma^2 overflows).
            if sigma * sigma > 0.0 {
                if g == 0.0 {
                    0.0
                } else {
                    alpha * g * (1.0 - d2 / (sigma * sigma))
                }
            } else if d2 == 0.0 {
                alpha
            } else {
                0.0
            }
        }
    }

    fn support(&self, step: u64) -> Option<f64> {
        (self.sigma.value(step) == 0.0).then_some(0.0)
    }

    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        super::check_schedule("learning_rate", &self.learning_rate)?;
        super::check_schedule("sigma", &self.sigma)
    }
}
