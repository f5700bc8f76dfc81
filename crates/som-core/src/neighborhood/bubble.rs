use super::Neighborhood;
use somrl_traits::{AnySchedule, Schedule};

/// The bubble neighbourhood: h = alpha(t) for every unit within radius(t) of the winner
/// (d <= radius, a disc in lattice distance), 0 beyond.
///
/// MiniSom's bubble is a square (|dx| < sigma and |dy| < sigma, strict); this one is round and
/// inclusive, the same in rectangular and hexagonal lattices.
///
/// ```
/// use som_core::{Bubble, Neighborhood};
/// use somrl_traits::Constant;
/// let b = Bubble::new(Constant::new(0.3)?, Constant::new(1.0)?);
/// let h = b.kernel(0);
/// assert_eq!((h(0.0), h(1.0), h(2.0)), (0.3, 0.3, 0.0));
/// # Ok::<(), somrl_traits::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Bubble<L = AnySchedule, R = AnySchedule> {
    /// alpha(t). Online training only: batch training ignores it (it cancels in the
    /// weighted mean; see the [module docs](super)).
    pub learning_rate: L,
    /// radius(t), in lattice units.
    pub radius: R,
}

impl<L, R> Bubble<L, R> {
    /// alpha(t) within radius(t).
    pub fn new(learning_rate: L, radius: R) -> Self {
        Self {
            learning_rate,
            radius,
        }
    }
}

impl<L: Schedule, R: Schedule> Neighborhood for Bubble<L, R> {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let alpha = self.learning_rate.value(step);
        let r = self.radius.value(step);
        let r2 = r * r;
        move |d2| if d2 <= r2 { alpha } else { 0.0 }
    }

    fn support(&self, step: u64) -> Option<f64> {
        Some(self.radius.value(step))
    }

    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        super::check_schedule("learning_rate", &self.learning_rate)?;
        super::check_schedule("radius", &self.radius)
    }
}
