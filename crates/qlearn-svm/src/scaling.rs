//! How features are scaled before the kernel sees them: standardized from the training set, or
//! as given.

use crate::error::Result;
use somrl_traits::NonFinite;

/// How features are scaled before the kernel sees them (a part of [`SvmParams`](crate::SvmParams)).
///
/// The kernel's width ([`Kernel::Rbf`](crate::Kernel::Rbf)'s gamma) is measured in the scaled
/// units: standardizing makes one gamma suit features of any scale, `None` keeps the user's
/// own units (e.g. features already scaled to [0, 1], or a distance that matters as it is).
///
/// ```
/// use qlearn_svm::{BinarySvm, Kernel, Scaling, SvmParams};
/// let x = vec![vec![0.0], vec![1.0], vec![2.0], vec![3.0]];
/// let y = [false, false, true, true];
/// let p = SvmParams::new(10.0, Kernel::Rbf { gamma: 1.0 })?;
/// let standardized = BinarySvm::fit(&x, &y, p)?;
/// let raw = BinarySvm::fit(&x, &y, p.with_scaling(Scaling::None))?;
/// assert!(standardized.predict(&[2.5])? && raw.predict(&[2.5])?);
/// assert_ne!(standardized.decision(&[2.5])?, raw.decision(&[2.5])?);
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Scaling {
    /// Zero mean and unit variance per component, from the training set (components with no
    /// spread keep a scale of 1). The default, and what every version before the option did.
    #[default]
    Standardize,
    /// The features as given.
    None,
}

/// Per-component mean and standard deviation of a training set; components with no spread keep
/// a scale of 1.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Standardizer {
    mean: Vec<f64>,
    scale: Vec<f64>,
}

impl Standardizer {
    /// The mean and spread of `features` (at least one vector, equal lengths, finite: checked by
    /// the caller). Features spanning more than `f64` holds (values of both signs near
    /// f64::MAX) square to infinity in the plain variance: their spread is then computed on
    /// halved deviations scaled by the largest, so that finite features give a finite scale.
    pub fn fit<F: AsRef<[f64]>>(features: &[F]) -> Result<Self> {
        let (n, dim) = (features.len() as f64, features[0].as_ref().len());
        let mut mean = vec![0.0; dim];
        for f in features {
            for (m, v) in mean.iter_mut().zip(f.as_ref()) {
                *m += v / n;
            }
        }
        if let Some((j, m)) = mean.iter().enumerate().find(|(_, m)| !m.is_finite()) {
            return Err(NonFinite::at("mean of the feature components", j, *m).into());
        }
        let mut var = vec![0.0; dim];
        for f in features {
            for ((s, v), m) in var.iter_mut().zip(f.as_ref()).zip(&mean) {
                *s += (v - m) * (v - m) / n;
            }
        }
        let scale = var
            .into_iter()
            .enumerate()
            .map(|(j, v)| {
                if !v.is_finite() {
                    wide_spread(features, j, mean[j])
                } else if v > 1e-24 {
                    v.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        Ok(Self { mean, scale })
    }

    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(&self.mean)
            .zip(&self.scale)
            .map(|((v, m), s)| {
                let z = (v - m) / s;
                if z.is_finite() {
                    z
                } else {
                    // v - m overflowed (a component of wide spread): halve both first.
                    (v / 2.0 - m / 2.0) / (s / 2.0)
                }
            })
            .collect()
    }
}

/// The standard deviation of component `j` about `mean` when the plain variance overflows:
/// with d_i = x_i / 2 - mean / 2 (no overflow) and c = max |d_i|, it is
/// 2 c sqrt(mean((d_i / c)^2)), at most 2 c, which is finite.
fn wide_spread<F: AsRef<[f64]>>(features: &[F], j: usize, mean: f64) -> f64 {
    let n = features.len() as f64;
    let half = |f: &F| f.as_ref()[j] / 2.0 - mean / 2.0;
    let c = features.iter().map(|f| half(f).abs()).fold(0.0, f64::max);
    let ms: f64 = features.iter().map(|f| (half(f) / c).powi(2) / n).sum();
    2.0 * c * ms.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn features_of_both_signs_near_the_maximum_get_a_finite_scale() {
        // The plain variance of these is inf: every standardized feature was then 0 (x / inf).
        let f = vec![vec![f64::MAX], vec![-f64::MAX], vec![0.0]];
        let s = Standardizer::fit(&f).unwrap();
        assert!(
            s.scale[0].is_finite() && s.scale[0] > 1e307,
            "{:?}",
            s.scale
        );
        let z: Vec<f64> = f.iter().flat_map(|x| s.apply(x)).collect();
        assert!(z.iter().all(|v| v.is_finite()), "{z:?}");
        assert!(z[0] > 1.0 && z[1] < -1.0 && z[2].abs() < 1e-12, "{z:?}");
        // Ordinary features keep the plain computation's bits.
        let g = vec![vec![1.0, 5.0], vec![3.0, 5.0]];
        let s = Standardizer::fit(&g).unwrap();
        assert_eq!(s.scale, vec![1.0, 1.0]);
        assert_eq!(s.apply(&[3.0, 5.0]), vec![1.0, 0.0]);
    }
}
