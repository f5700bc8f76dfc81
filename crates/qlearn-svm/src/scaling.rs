//! Standardization of features from a training set.

use crate::error::{Error, Result};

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
    pub fn fit(features: &[Vec<f64>]) -> Result<Self> {
        let (n, dim) = (features.len() as f64, features[0].len());
        let mut mean = vec![0.0; dim];
        for f in features {
            for (m, v) in mean.iter_mut().zip(f) {
                *m += v / n;
            }
        }
        if let Some((j, m)) = mean.iter().enumerate().find(|(_, m)| !m.is_finite()) {
            return Err(Error::NonFinite {
                what: "mean of feature component",
                index: j,
                value: *m,
            });
        }
        let mut var = vec![0.0; dim];
        for f in features {
            for ((s, v), m) in var.iter_mut().zip(f).zip(&mean) {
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
fn wide_spread(features: &[Vec<f64>], j: usize, mean: f64) -> f64 {
    let n = features.len() as f64;
    let half = |f: &Vec<f64>| f[j] / 2.0 - mean / 2.0;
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
