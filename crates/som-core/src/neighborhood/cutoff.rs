use super::Neighborhood;
use crate::error::Result;
use somrl_traits::param::non_negative;

/// Any neighbourhood, set to 0 beyond a fixed lattice distance: a Gaussian that only moves
/// units within 3 sigma, say, which also makes training faster on large maps.
///
/// ```
/// use som_core::{Cutoff, Gaussian, Neighborhood};
/// use somrl_traits::Constant;
/// let g = Gaussian::new(Constant::new(1.0)?, Constant::new(2.0)?);
/// let c = Cutoff::new(g, 1.5)?;
/// let h = c.kernel(0);
/// assert!(h(1.0) > 0.0);
/// assert_eq!(h(4.0), 0.0); // d = 2 > 1.5
/// assert!(Cutoff::new(c.inner().clone(), -1.0).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(
        try_from = "CutoffParams<N>",
        bound(deserialize = "N: serde::Deserialize<'de>")
    )
)]
pub struct Cutoff<N> {
    inner: N,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    radius: f64,
}

impl<N> Cutoff<N> {
    /// `inner` within `radius` (finite, at least 0), 0 beyond.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if `radius` is negative,
    /// NaN or infinite.
    pub fn new(inner: N, radius: f64) -> Result<Self> {
        Ok(Self {
            inner,
            radius: non_negative("radius", radius)?,
        })
    }

    /// The neighbourhood being cut.
    pub fn inner(&self) -> &N {
        &self.inner
    }

    /// The cut-off radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl<N: Neighborhood> Neighborhood for Cutoff<N> {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let inner = self.inner.kernel(step);
        let r2 = self.radius * self.radius;
        move |d2| if d2 <= r2 { inner(d2) } else { 0.0 }
    }

    fn support(&self, step: u64) -> Option<f64> {
        Some(match self.inner.support(step) {
            Some(r) => r.min(self.radius),
            None => self.radius,
        })
    }

    fn check_parameters(&self) -> std::result::Result<(), somrl_traits::InvalidParameter> {
        self.inner.check_parameters()
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CutoffParams<N> {
    inner: N,
    #[serde(with = "somrl_traits::serde_float::value")]
    radius: f64,
}

#[cfg(feature = "serde")]
impl<N> TryFrom<CutoffParams<N>> for Cutoff<N> {
    type Error = crate::Error;
    fn try_from(p: CutoffParams<N>) -> Result<Self> {
        Cutoff::new(p.inner, p.radius)
    }
}
