use super::{Neighborhood, gaussian};
use somrl_traits::{AnySchedule, Schedule};

/// The Gaussian neighbourhood h = alpha(t) exp(-d^2 / (2 sigma(t)^2)) of Smith's QSOM and of
/// MiniSom.
///
/// Every unit moves (set a [`Cutoff`](super::Cutoff) to limit it). With sigma(t) = 0 only the
/// winner moves, and so with a sigma so small that 2 sigma(t)^2 underflows to 0 (about 1.5e-162).
///
/// ```
/// use som_core::{Gaussian, Neighborhood};
/// use somrl_traits::{Constant, InverseTime};
/// // The NXT study's QSOM: lr = 1/(1+t/100), radius = 3 lr.
/// let lr = InverseTime::new(1.0, 100.0)?;
/// let g = Gaussian::new(lr, somrl_traits::Scaled::new(lr, 3.0)?);
/// let h = g.kernel(0); // alpha 1, sigma 3
/// assert_eq!(h(0.0), 1.0);
/// assert!((h(9.0) - (-0.5f64).exp()).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Gaussian<L = AnySchedule, S = AnySchedule> {
    /// alpha(t). Online training only: batch training ignores it (it cancels in the
    /// weighted mean; see the [module docs](super)).
    pub learning_rate: L,
    /// sigma(t), in lattice units.
    pub sigma: S,
}

impl<L, S> Gaussian<L, S> {
    /// alpha(t) exp(-d^2 / (2 sigma(t)^2)).
    pub fn new(learning_rate: L, sigma: S) -> Self {
        Self {
            learning_rate,
            sigma,
        }
    }
}

impl Gaussian {
    /// MiniSom's default Gaussian for a run of `steps` iterations: sigma and learning rate both
    /// with `asymptotic_decay`, x / (1 + t / (steps / 2)). The arguments come in MiniSom's order,
    /// `MiniSom(x, y, input_len, sigma, learning_rate)`: sigma first.
    ///
    /// ```
    /// use som_core::{Gaussian, Neighborhood};
    /// let g = Gaussian::minisom(2.0, 0.5, 100)?; // sigma 2, learning rate 0.5
    /// assert_eq!(g.separable_gaussian(0), Some((0.5, 2.0)));
    /// # Ok::<(), somrl_traits::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`somrl_traits::Error::InvalidParameter`] naming `sigma` or `learning_rate` when it is
    /// negative, NaN or infinite, or `steps` when it is 0.
    pub fn minisom(sigma: f64, learning_rate: f64, steps: u64) -> somrl_traits::Result<Self> {
        // Checked here so that the error names the parameter the caller gave (the schedules'
        // own checks would name `initial` and `k`).
        use somrl_traits::param;
        let sigma = param::non_negative("sigma", sigma)?;
        let learning_rate = param::non_negative("learning_rate", learning_rate)?;
        Ok(Self::new(
            somrl_traits::InverseTime::minisom(learning_rate, steps)?.into(),
            somrl_traits::InverseTime::minisom(sigma, steps)?.into(),
        ))
    }
}

impl<L: Schedule, S: Schedule> Neighborhood for Gaussian<L, S> {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let alpha = self.learning_rate.value(step);
        let sigma = self.sigma.value(step);
        move |d2| alpha * gaussian(d2, sigma)
    }

    fn support(&self, step: u64) -> Option<f64> {
        (self.sigma.value(step) == 0.0).then_some(0.0)
    }

    fn separable_gaussian(&self, step: u64) -> Option<(f64, f64)> {
        Some((self.learning_rate.value(step), self.sigma.value(step)))
    }

    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        super::check_schedule("learning_rate", &self.learning_rate)?;
        super::check_schedule("sigma", &self.sigma)
    }
}
