//! Initialization of the weights: zeros, uniform within the data's bounds, random samples, PCA.

use crate::error::{Error, Result};
use crate::{Dataset, Float, Som};
use rand::{Rng, RngExt};

impl<T: Float, N> Som<T, N> {
    /// Every weight 0: the NXT study's initialization (and that of [`Som::new`]).
    pub fn init_zeros(&mut self) {
        self.weights.rows_mut().for_each(|w| w.fill(T::zero()));
    }

    /// Each weight drawn uniformly between the minimum and maximum of its dimension in `data`.
    pub fn init_uniform<R: Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        rng: &mut R,
    ) -> Result<()> {
        self.check_data(data)?;
        let mut lo = vec![f64::INFINITY; self.dim];
        let mut hi = vec![f64::NEG_INFINITY; self.dim];
        for x in data.samples() {
            for (k, v) in x.iter().enumerate() {
                lo[k] = lo[k].min(v.as_f64());
                hi[k] = hi[k].max(v.as_f64());
            }
        }
        for w in self.weights.rows_mut() {
            for (k, wk) in w.iter_mut().enumerate() {
                let u: f64 = rng.random();
                *wk = T::of(lo[k] + (hi[k] - lo[k]) * u);
            }
        }
        Ok(())
    }

    /// Each unit's weights a copy of a sample drawn (with replacement) from `data`, as
    /// MiniSom's `random_weights_init`.
    pub fn init_random_samples<R: Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        rng: &mut R,
    ) -> Result<()> {
        self.check_data(data)?;
        let n = data.n_samples();
        for w in self.weights.rows_mut() {
            w.copy_from_slice(data.sample(rng.random_range(0..n)));
        }
        Ok(())
    }

    /// Weights on the plane of the data's first two principal components, scaled by the square
    /// roots of their eigenvalues (one standard deviation along each), centred on the mean:
    /// unit (r, c) gets mean + a_r sqrt(l1) v1 + b_c sqrt(l2) v2 with a_r and b_c evenly spaced in
    /// [-1, 1] over the rows and columns (0 for a single row or column). MiniSom 2.3.6 forgets the
    /// eigenvalue scaling, so its initial map spans unit vectors whatever the data's spread.
    ///
    /// Deterministic: each eigenvector's sign is fixed so that its largest component is positive.
    /// With one-dimensional data only the first component is used. Needs at least 2 samples.
    pub fn init_pca(&mut self, data: &Dataset<'_, T>) -> Result<()> {
        self.check_data(data)?;
        let n = data.n_samples();
        if n < 2 {
            return Err(Error::TooFewSamples {
                operation: "PCA initialization",
                needed: 2,
                found: n,
            });
        }
        let dim = self.dim;
        let mut mean = vec![0.0; dim];
        for x in data.samples() {
            for (m, v) in mean.iter_mut().zip(x) {
                *m += v.as_f64();
            }
        }
        mean.iter_mut().for_each(|m| *m /= n as f64);
        let mut cov = nalgebra::DMatrix::<f64>::zeros(dim, dim);
        let mut centred = vec![0.0; dim];
        for x in data.samples() {
            for ((c, v), m) in centred.iter_mut().zip(x).zip(&mean) {
                *c = v.as_f64() - m;
            }
            for i in 0..dim {
                for j in 0..=i {
                    cov[(i, j)] += centred[i] * centred[j];
                }
            }
        }
        for i in 0..dim {
            for j in 0..=i {
                let v = cov[(i, j)] / (n - 1) as f64;
                cov[(i, j)] = v;
                cov[(j, i)] = v;
            }
        }
        let eig = nalgebra::SymmetricEigen::new(cov);
        let mut order: Vec<usize> = (0..dim).collect();
        order.sort_by(|a, b| eig.eigenvalues[*b].total_cmp(&eig.eigenvalues[*a]));
        let component = |rank: usize| -> Vec<f64> {
            let Some(&k) = order.get(rank) else {
                return vec![0.0; dim];
            };
            let v = eig.eigenvectors.column(k);
            let pivot = v
                .iter()
                .copied()
                .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
            let sign = if pivot < 0.0 { -1.0 } else { 1.0 };
            let scale = eig.eigenvalues[k].max(0.0).sqrt() * sign;
            v.iter().map(|x| x * scale).collect()
        };
        let (pc1, pc2) = (component(0), component(1));
        let spread = |i: usize, len: usize| {
            if len == 1 {
                0.0
            } else {
                -1.0 + 2.0 * i as f64 / (len - 1) as f64
            }
        };
        let (rows, cols) = (self.lattice.rows(), self.lattice.cols());
        for (u, w) in self.weights.rows_mut().enumerate() {
            let (a, b) = (spread(u / cols, rows), spread(u % cols, cols));
            for (k, wk) in w.iter_mut().enumerate() {
                *wk = T::of(mean[k] + a * pc1[k] + b * pc2[k]);
            }
        }
        Ok(())
    }
}
