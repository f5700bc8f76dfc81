use super::{Bubble, Cutoff, Gaussian, Linear, MexicanHat, Neighborhood, Touzet};

/// Any of this crate's neighbourhoods as one type: the default neighbourhood type of a
/// [`Som`](crate::Som), so that maps with different neighbourhoods share a type and a saved
/// map keeps its neighbourhood.
///
/// ```
/// use som_core::{AnyNeighborhood, Neighborhood, Touzet};
/// let n: AnyNeighborhood = Touzet::default().into();
/// assert_eq!(n.kernel(0)(1.0), 0.4);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum AnyNeighborhood {
    /// See [`Gaussian`].
    Gaussian(Gaussian),
    /// See [`Linear`].
    Linear(Linear),
    /// See [`Touzet`].
    Touzet(Touzet),
    /// See [`Bubble`].
    Bubble(Bubble),
    /// See [`MexicanHat`].
    MexicanHat(MexicanHat),
    /// See [`Cutoff`].
    Cutoff(Box<Cutoff<AnyNeighborhood>>),
}

impl AnyNeighborhood {
    /// This neighbourhood, 0 beyond `radius` (finite, at least 0).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if `radius` is negative,
    /// NaN or infinite.
    pub fn with_cutoff(self, radius: f64) -> crate::Result<Self> {
        Ok(Self::Cutoff(Box::new(Cutoff::new(self, radius)?)))
    }
}

/// The kernel of whichever variant is inside, as one closure type.
enum AnyKernel<A, B, C, D, E> {
    Gaussian(A),
    Linear(B),
    Touzet(C),
    Bubble(D),
    MexicanHat(E),
}

impl AnyNeighborhood {
    /// The innermost neighbourhood below any cut-offs, and the smallest cut-off radius among
    /// them (nested cut-offs compose as their minimum).
    fn uncut(&self) -> (&AnyNeighborhood, Option<f64>) {
        let mut n = self;
        let mut radius: Option<f64> = None;
        while let Self::Cutoff(c) = n {
            radius = Some(radius.map_or(c.radius(), |r| r.min(c.radius())));
            n = c.inner();
        }
        (n, radius)
    }
}

impl Neighborhood for AnyNeighborhood {
    fn kernel(&self, step: u64) -> impl Fn(f64) -> f64 {
        let (base, radius) = self.uncut();
        let r2 = radius.map_or(f64::INFINITY, |r| r * r);
        let k = match base {
            Self::Gaussian(n) => AnyKernel::Gaussian(n.kernel(step)),
            Self::Linear(n) => AnyKernel::Linear(n.kernel(step)),
            Self::Touzet(n) => AnyKernel::Touzet(n.kernel(step)),
            Self::Bubble(n) => AnyKernel::Bubble(n.kernel(step)),
            Self::MexicanHat(n) => AnyKernel::MexicanHat(n.kernel(step)),
            Self::Cutoff(_) => unreachable!("uncut() strips every cut-off"),
        };
        move |d2| {
            if d2 > r2 {
                return 0.0;
            }
            match &k {
                AnyKernel::Gaussian(f) => f(d2),
                AnyKernel::Linear(f) => f(d2),
                AnyKernel::Touzet(f) => f(d2),
                AnyKernel::Bubble(f) => f(d2),
                AnyKernel::MexicanHat(f) => f(d2),
            }
        }
    }

    fn support(&self, step: u64) -> Option<f64> {
        match self {
            Self::Gaussian(n) => n.support(step),
            Self::Linear(n) => n.support(step),
            Self::Touzet(n) => n.support(step),
            Self::Bubble(n) => n.support(step),
            Self::MexicanHat(n) => n.support(step),
            Self::Cutoff(n) => n.support(step),
        }
    }

    fn separable_gaussian(&self, step: u64) -> Option<(f64, f64)> {
        match self {
            Self::Gaussian(n) => n.separable_gaussian(step),
            _ => None,
        }
    }

    fn check_parameters(&self) -> Result<(), somrl_traits::InvalidParameter> {
        match self {
            Self::Gaussian(n) => n.check_parameters(),
            Self::Linear(n) => n.check_parameters(),
            Self::Touzet(n) => n.check_parameters(),
            Self::Bubble(n) => n.check_parameters(),
            Self::MexicanHat(n) => n.check_parameters(),
            Self::Cutoff(n) => n.check_parameters(),
        }
    }
}

macro_rules! from_neighborhood {
    ($($ty:ident),*) => {$(
        impl From<$ty> for AnyNeighborhood {
            fn from(n: $ty) -> Self {
                Self::$ty(n)
            }
        }
    )*};
}
from_neighborhood!(Gaussian, Linear, Touzet, Bubble, MexicanHat);

impl From<Cutoff<AnyNeighborhood>> for AnyNeighborhood {
    fn from(n: Cutoff<AnyNeighborhood>) -> Self {
        Self::Cutoff(Box::new(n))
    }
}
