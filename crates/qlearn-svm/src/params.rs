//! The SVM's parameters: the soft-margin constant C, the kernel and the feature scaling.

use crate::Scaling;
use crate::error::Result;
use somrl_traits::param;

/// The kernel k(x, x') of the dual problem (Ko et al.'s eq. 7).
///
/// The kernel sees the features after [`Scaling`]: by default ([`Scaling::Standardize`]) each
/// component is standardized to zero mean and unit variance over the training set first, so
/// `Rbf`'s gamma is in standardized units and one gamma suits features of any scale; with
/// [`Scaling::None`] it applies to the features as given.
///
/// ```
/// use qlearn_svm::{Kernel, Scaling, SvmParams};
/// // gamma = 2 between standardized features (the default) ...
/// let standardized = SvmParams::new(10.0, Kernel::Rbf { gamma: 2.0 })?;
/// assert_eq!(standardized.scaling(), Scaling::Standardize);
/// // ... or between the raw ones.
/// let raw = standardized.with_scaling(Scaling::None);
/// assert_eq!(raw.kernel(), Kernel::Rbf { gamma: 2.0 });
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Kernel {
    /// k(x, x') = exp(-gamma ||x - x'||^2), gamma > 0 (the width: sigma = 1 / sqrt(2 gamma)),
    /// x and x' being the features after [`Scaling`] (standardized by default).
    Rbf {
        /// The inverse width.
        #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
        gamma: f64,
    },
    /// k(x, x') = x . x'.
    Linear,
}

/// Soft-margin SVM parameters: C > 0 trades the margin against violations (eq. 6), the kernel,
/// and the feature [`Scaling`]. By default features are standardized (zero mean, unit variance
/// per component, from the training set) before the kernel sees them, so one gamma suits
/// features of any scale.
///
/// ```
/// use qlearn_svm::{Kernel, SvmParams};
/// let p = SvmParams::new(10.0, Kernel::Rbf { gamma: 0.5 })?;
/// assert!(SvmParams::new(0.0, Kernel::Linear).is_err());
/// assert!(SvmParams::new(1.0, Kernel::Rbf { gamma: f64::NAN }).is_err());
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "SvmParamsRaw"))]
pub struct SvmParams {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    c: f64,
    kernel: Kernel,
    scaling: Scaling,
}

impl SvmParams {
    /// The largest soft-margin constant C, 1e6. On standardized features a larger C is a hard
    /// margin in all but name, and it is what makes the solver slow: with C = 1e308 and a nearly
    /// constant kernel, four samples took 1.6 s to fit (and a crafted four-row generalizer file
    /// 4.4 s to load), against no measurable time at C <= 1e6.
    pub const MAX_C: f64 = 1e6;

    /// C (in (0, [`MAX_C`](Self::MAX_C)]) and a kernel (RBF gamma finite, > 0), on
    /// standardized features ([`Scaling::Standardize`]; [`with_scaling`](Self::with_scaling)
    /// for another scaling).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a C outside (0, 1e6] or a
    /// gamma that is not finite and positive.
    pub fn new(c: f64, kernel: Kernel) -> Result<Self> {
        param::check(
            "c",
            c,
            c > 0.0 && c <= Self::MAX_C,
            "a soft-margin constant in (0, 1e6] (SvmParams::MAX_C)",
        )?;
        if let Kernel::Rbf { gamma } = kernel {
            param::check(
                "gamma",
                gamma,
                gamma.is_finite() && gamma > 0.0,
                "a finite RBF gamma > 0",
            )?;
        }
        Ok(Self {
            c,
            kernel,
            scaling: Scaling::Standardize,
        })
    }

    /// The same parameters with the features scaled by `scaling` before the kernel sees them.
    ///
    /// ```
    /// use qlearn_svm::{Scaling, SvmParams};
    /// let p = SvmParams::default().with_scaling(Scaling::None);
    /// assert_eq!(p.scaling(), Scaling::None);
    /// ```
    #[must_use]
    pub fn with_scaling(self, scaling: Scaling) -> Self {
        Self { scaling, ..self }
    }

    /// How features are scaled before the kernel sees them.
    pub fn scaling(&self) -> Scaling {
        self.scaling
    }

    /// C.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// The kernel.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }
}

impl Default for SvmParams {
    /// C = 10, RBF with gamma = 1 (on standardized features).
    fn default() -> Self {
        Self {
            c: 10.0,
            kernel: Kernel::Rbf { gamma: 1.0 },
            scaling: Scaling::Standardize,
        }
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SvmParamsRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    c: f64,
    kernel: Kernel,
    // Files saved before scaling was an option were all standardized.
    #[serde(default)]
    scaling: Scaling,
}

#[cfg(feature = "serde")]
impl TryFrom<SvmParamsRaw> for SvmParams {
    type Error = crate::Error;
    fn try_from(r: SvmParamsRaw) -> Result<Self> {
        Ok(SvmParams::new(r.c, r.kernel)?.with_scaling(r.scaling))
    }
}
