use super::Neighborhood;
use crate::error::Result;
use somrl_traits::param::non_negative;

/// Touzet's neighbourhood as the NXT study describes it: the winner moves with a constant rate
/// of 0.9, each of its Manhattan neighbours (lattice distance 1: 4 in a rectangular lattice, 6
/// in a hexagonal one) with 0.4, no other unit. Both rates are configurable.
///
/// ```
/// use som_core::{Neighborhood, Touzet};
/// let touzet = Touzet::default();
/// let h = touzet.kernel(123);
/// assert_eq!((h(0.0), h(1.0), h(2.0)), (0.9, 0.4, 0.0)); // diagonal (d^2 = 2): no update
/// assert!(Touzet::new(0.9, f64::NAN).is_err());
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "TouzetParams"))]
pub struct Touzet {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    winner: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    neighbor: f64,
}

impl Touzet {
    /// Rates for the winner and for its neighbours, each finite and at least 0.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `winner` or
    /// `neighbor` if that rate is negative, NaN or infinite.
    pub fn new(winner: f64, neighbor: f64) -> Result<Self> {
        Ok(Self {
            winner: non_negative("winner", winner)?,
            neighbor: non_negative("neighbor", neighbor)?,
        })
    }

    /// The winner's rate.
    pub fn winner(&self) -> f64 {
        self.winner
    }

    /// The neighbours' rate.
    pub fn neighbor(&self) -> f64 {
        self.neighbor
    }
}

impl Default for Touzet {
    /// 0.9 for the winner, 0.4 for its neighbours.
    fn default() -> Self {
        Self {
            winner: 0.9,
            neighbor: 0.4,
        }
    }
}

impl Neighborhood for Touzet {
    fn kernel(&self, _step: u64) -> impl Fn(f64) -> f64 {
        let (w, n) = (self.winner, self.neighbor);
        move |d2| {
            if d2 == 0.0 {
                w
            } else if d2 == 1.0 {
                n
            } else {
                0.0
            }
        }
    }

    fn support(&self, _step: u64) -> Option<f64> {
        Some(1.0)
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct TouzetParams {
    #[serde(with = "somrl_traits::serde_float::value")]
    winner: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    neighbor: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<TouzetParams> for Touzet {
    type Error = crate::Error;
    fn try_from(p: TouzetParams) -> Result<Self> {
        Touzet::new(p.winner, p.neighbor)
    }
}
