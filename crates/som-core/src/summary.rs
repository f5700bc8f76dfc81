//! One pass over a data set for what batch training and the Euclidean filter need of it: each
//! dimension's largest magnitude (the fixed-point grid, the range check) and mean (the filter's
//! centre).
//!
//! The pass is split into at most 64 blocks of whole samples, fixed by the number of samples
//! alone, spread over threads (feature `parallel`) and combined in block order, so the result
//! is the same for any thread count; before, three serial passes per batch epoch were the part
//! a second thread could not share.

use crate::{Dataset, Float};

/// Per-dimension largest magnitude and mean of a data set.
pub(crate) struct Summary {
    pub(crate) max_abs: Vec<f64>,
    pub(crate) mean: Vec<f64>,
}

/// Blocks a pass is split into, at most: enough for any thread count this crate expects, few
/// enough that the per-block results stay small (2 x 64 x dim values).
const MAX_BLOCKS: usize = 64;

impl Summary {
    /// The summary of `data` (finite values, as a `Dataset` holds). The mean sums x / n rather
    /// than x, so that data near `f64::MAX` cannot overflow it.
    pub(crate) fn of<T: Float>(data: &Dataset<'_, T>) -> Self {
        let (n, dim) = (data.n_samples(), data.dim());
        let inv = 1.0 / n as f64;
        let per_block = n.div_ceil(MAX_BLOCKS).max(1);
        let block = |rows: &[T]| {
            let (mut max_abs, mut sum) = (vec![0.0f64; dim], vec![0.0f64; dim]);
            for x in rows.chunks_exact(dim) {
                for ((m, s), v) in max_abs.iter_mut().zip(sum.iter_mut()).zip(x) {
                    let v = v.as_f64();
                    *m = m.max(v.abs());
                    *s += v * inv;
                }
            }
            (max_abs, sum)
        };
        let flat = data.as_flat();
        #[cfg(feature = "parallel")]
        let blocks: Vec<(Vec<f64>, Vec<f64>)> = {
            use rayon::prelude::*;
            flat.par_chunks(per_block * dim).map(block).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let blocks: Vec<(Vec<f64>, Vec<f64>)> = flat.chunks(per_block * dim).map(block).collect();
        let (mut max_abs, mut mean) = (vec![0.0f64; dim], vec![0.0f64; dim]);
        for (m, s) in &blocks {
            for ((a, b), (c, d)) in max_abs.iter_mut().zip(mean.iter_mut()).zip(m.iter().zip(s)) {
                *a = a.max(*c);
                *b += d;
            }
        }
        Self { max_abs, mean }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blocks_give_the_serial_maxima_and_a_mean_within_rounding() {
        for n in [1usize, 2, 63, 64, 65, 1000] {
            let flat: Vec<f64> = (0..n * 3)
                .map(|i| ((i * 7919) % 1013) as f64 * if i % 5 == 0 { -1.0 } else { 1e-3 })
                .collect();
            let data = Dataset::new(&flat, 3).unwrap();
            let s = Summary::of(&data);
            for d in 0..3 {
                let col: Vec<f64> = data.samples().map(|x| x[d]).collect();
                let max = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert_eq!(s.max_abs[d], max);
                let mean = col.iter().sum::<f64>() / n as f64;
                assert!(
                    (s.mean[d] - mean).abs() <= 1e-12 * max.max(1.0),
                    "n {n} dim {d}"
                );
            }
        }
        // Near the largest float the mean stays finite.
        let big = [f64::MAX, f64::MAX, -f64::MAX, f64::MAX];
        let s = Summary::of(&Dataset::new(&big, 1).unwrap());
        assert_eq!(s.mean[0], f64::MAX / 2.0);
    }
}
