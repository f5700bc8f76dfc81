//! How a sample is compared with a unit's weights to find the winner.

use crate::Float;
use crate::kernels;

/// The dissimilarity used to find the best-matching unit.
///
/// Training always moves weights by eq. 2, whatever the distance; the distance only decides the
/// winner. Batch training computes Euclidean distances as a matrix product; the other distances
/// are computed directly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Distance {
    /// ||x - w||_2, the papers' eq. 1 (the default).
    #[default]
    Euclidean,
    /// ||x - w||_1.
    Manhattan,
    /// max_k |x_k - w_k| (with the absolute value, which MiniSom 2.3.6 forgets).
    Chebyshev,
    /// 1 - x.w / (||x|| ||w||); a zero vector is at distance 1 from everything (orthogonal),
    /// where MiniSom adds 1e-8 to the denominator.
    Cosine,
}

impl Distance {
    /// The distance between `x` and `w` (equally long).
    ///
    /// ```
    /// use som_core::Distance;
    /// let (x, w) = ([1.0f64, 0.0], [0.0, -2.0]);
    /// assert_eq!(Distance::Euclidean.between(&x, &w), 5f64.sqrt());
    /// assert_eq!(Distance::Manhattan.between(&x, &w), 3.0);
    /// assert_eq!(Distance::Chebyshev.between(&x, &w), 2.0);
    /// assert_eq!(Distance::Cosine.between(&x, &w), 1.0);
    /// ```
    pub fn between<T: Float>(self, x: &[T], w: &[T]) -> f64 {
        match self {
            Distance::Euclidean => kernels::squared_euclidean(x, w).as_f64().sqrt(),
            _ => self.rank(x, w),
        }
    }

    /// A value that orders units as the distance does (squared for Euclidean, to skip the root).
    #[inline]
    pub(crate) fn rank<T: Float>(self, x: &[T], w: &[T]) -> f64 {
        match self {
            Distance::Euclidean => kernels::squared_euclidean(x, w).as_f64(),
            Distance::Manhattan => x
                .iter()
                .zip(w)
                .map(|(a, b)| (a.as_f64() - b.as_f64()).abs())
                .sum(),
            Distance::Chebyshev => x
                .iter()
                .zip(w)
                .map(|(a, b)| (a.as_f64() - b.as_f64()).abs())
                .fold(0.0, f64::max),
            Distance::Cosine => {
                let (mut dot, mut nx, mut nw) = (0.0, 0.0, 0.0);
                for (a, b) in x.iter().zip(w) {
                    let (a, b) = (a.as_f64(), b.as_f64());
                    dot += a * b;
                    nx += a * a;
                    nw += b * b;
                }
                if nx.is_normal() && nw.is_normal() && dot.is_finite() {
                    1.0 - dot / (nx.sqrt() * nw.sqrt())
                } else {
                    cosine_scaled(x, w)
                }
            }
        }
    }
}

/// The cosine distance from `x` and `w` each divided by its largest magnitude (the cosine does
/// not change): the squares of components beyond 1e154 overflow `f64` and those below 1e-154
/// underflow, which the direct sums of [`Distance::rank`] would read as NaN or as a zero vector.
#[cold]
fn cosine_scaled<T: Float>(x: &[T], w: &[T]) -> f64 {
    cosine_scaled_pairs(x.iter().zip(w).map(|(a, b)| (a.as_f64(), b.as_f64())))
}

/// [`cosine_scaled`] of the vectors whose components `pairs` gives, (x_k, w_k) (the masked
/// cosine passes the present components only).
#[cold]
pub(crate) fn cosine_scaled_pairs(pairs: impl Iterator<Item = (f64, f64)> + Clone) -> f64 {
    let (sx, sw) = pairs.clone().fold((0.0f64, 0.0f64), |(mx, mw), (a, b)| {
        (mx.max(a.abs()), mw.max(b.abs()))
    });
    if sx == 0.0 || sw == 0.0 {
        return 1.0;
    }
    let (mut dot, mut nx, mut nw) = (0.0, 0.0, 0.0);
    for (a, b) in pairs {
        let (a, b) = (a / sx, b / sw);
        dot += a * b;
        nx += a * a;
        nw += b * b;
    }
    1.0 - dot / (nx.sqrt() * nw.sqrt())
}
