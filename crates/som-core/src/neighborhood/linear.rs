use super::Neighborhood;
use somrl_traits::{AnySchedule, Schedule};

/// The VSAM paper's linear neighbourhood, eq. 3:
///
/// h_ci(t) = alpha(t) (N_c(t) + 1 - d) / N_c(t) for units within N_c(t) of the winner, 0 beyond,
///
/// with alpha(t) = alpha0 (1 - t/T) (eq. 4) and N_c(t) = (d0 - 1)(1 - t/T) + 1 (eq. 5), both
/// [`LinearDecay`](somrl_traits::LinearDecay)s; [`Linear::vsam`] builds exactly that.
///
/// As written, h at the winner is alpha (N_c + 1) / N_c, more than alpha, and more than 1 when
/// alpha > N_c / (N_c + 1): the winner then overshoots the sample. [`Linear::clamped`] caps h at
/// 1 (the winner lands on the sample and never past it). When N_c(t) is 0 only the winner moves,
/// with h = alpha, and so when N_c(t) is so small that 1 / N_c(t) overflows (the formula's h
/// would be infinite). A tiny positive N_c gives a huge h at the winner, as the formula says;
/// a step whose update would then overflow returns an error (see [`Som::step`](crate::Som::step)).
///
/// ```
/// use som_core::{Linear, Neighborhood};
/// let n = Linear::vsam(0.5, 4.0, 200)?;
/// let h = n.kernel(0); // alpha = 0.5, N_c = 4
/// assert_eq!(h(0.0), 0.5 * 5.0 / 4.0);
/// assert_eq!(h(16.0), 0.5 * 1.0 / 4.0); // d = 4 = N_c
/// assert_eq!(h(17.0), 0.0);
/// assert_eq!(n.support(100), Some(2.5)); // N_c(100) = 3 * 0.5 + 1
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Linear<L = AnySchedule, R = AnySchedule> {
    /// alpha(t). Online training only: batch training ignores it (it cancels in the
    /// weighted mean; see the [module docs](super)).
    pub learning_rate: L,
    /// N_c(t), the radius of the neighbourhood set, in lattice units.
    pub radius: R,
    /// Cap h at 1 (off as written in the paper).
    pub clamp: bool,
}

impl<L, R> Linear<L, R> {
    /// Eq. 3 as written, with the given alpha(t) and N_c(t).
    pub fn new(learning_rate: L, radius: R) -> Self {
        Self {
            learning_rate,
            radius,
            clamp: false,
        }
    }

    /// The same with h capped at 1.
    pub fn clamped(mut self) -> Self {
        self.clamp = true;
        self
    }
}

impl Linear {
    /// Eq. 3-5 of the VSAM paper: alpha(t) = alpha0 (1 - t/T), N_c(t) = (d0 - 1)(1 - t/T) + 1.
    ///
    /// # Errors
    ///
    /// The schedule's [`somrl_traits::Error`] if `alpha0` or `d0` is negative, NaN or infinite,
    /// or `steps` is 0.
    pub fn vsam(alpha0: f64, d0: f64, steps: u64) -> somrl_traits::Result<Self> {
        Ok(Self::new(
            somrl_traits::LinearDecay::new(alpha0, 0.0, steps)?.into(),
            somrl_traits::LinearDecay::new(d0, 1.0, steps)?.into(),
        ))
    }
}

impl<L: Schedule, R: Schedule> Neighborhood for Linear<L, R> {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let alpha = self.learning_rate.value(step);
        let n_c = self.radius.value(step);
        let clamp = self.clamp;
        move |d2| {
            // A radius so small that 1 / N_c overflows (below about 5.6e-309) is taken as
            // N_c = 0: the formula's h would be infinite.
            let h = if n_c > 0.0 && (1.0 / n_c).is_finite() {
                let d = d2.sqrt();
                if d <= n_c {
                    alpha * (n_c + 1.0 - d) / n_c
                } else {
                    0.0
                }
            } else if d2 == 0.0 {
                alpha
            } else {
                0.0
            };
            if clamp { h.min(1.0) } else { h }
        }
    }

    fn support(&self, step: u64) -> Option<f64> {
        Some(self.radius.value(step))
    }

    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        super::check_schedule("learning_rate", &self.learning_rate)?;
        super::check_schedule("radius", &self.radius)
    }
}
