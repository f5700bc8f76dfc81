//! The SVM's parameters: the soft-margin constant C and the kernel.

use crate::error::{Error, Result};

/// The kernel k(x, x') of the dual problem (Ko et al.'s eq. 7).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Kernel {
    /// k(x, x') = exp(-gamma ||x - x'||^2), gamma > 0 (the width: sigma = 1 / sqrt(2 gamma)).
    Rbf {
        /// The inverse width.
        #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
        gamma: f64,
    },
    /// k(x, x') = x . x'.
    Linear,
}

/// Soft-margin SVM parameters: C > 0 trades the margin against violations (eq. 6), and the
/// kernel. Features are standardized (zero mean, unit variance per component, from the training
/// set) before the kernel sees them, so one gamma suits features of any scale.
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
}

impl SvmParams {
    /// The largest soft-margin constant C, 1e6. On standardized features a larger C is a hard
    /// margin in all but name, and it is what makes the solver slow: with C = 1e308 and a nearly
    /// constant kernel, four samples took 1.6 s to fit (and a crafted four-row generalizer file
    /// 4.4 s to load), against no measurable time at C <= 1e6.
    pub const MAX_C: f64 = 1e6;

    /// C (in (0, [`MAX_C`](Self::MAX_C)]) and a kernel (RBF gamma finite, > 0).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a C outside (0, 1e6] or a gamma that is not finite and
    /// positive.
    pub fn new(c: f64, kernel: Kernel) -> Result<Self> {
        if !(c > 0.0 && c <= Self::MAX_C) {
            return Err(Error::InvalidParameter {
                name: "c",
                value: c,
                expected: "a soft-margin constant in (0, 1e6] (SvmParams::MAX_C)",
            });
        }
        if let Kernel::Rbf { gamma } = kernel
            && !(gamma.is_finite() && gamma > 0.0)
        {
            return Err(Error::InvalidParameter {
                name: "gamma",
                value: gamma,
                expected: "a finite RBF gamma > 0",
            });
        }
        Ok(Self { c, kernel })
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
}

#[cfg(feature = "serde")]
impl TryFrom<SvmParamsRaw> for SvmParams {
    type Error = Error;
    fn try_from(r: SvmParamsRaw) -> Result<Self> {
        SvmParams::new(r.c, r.kernel)
    }
}
