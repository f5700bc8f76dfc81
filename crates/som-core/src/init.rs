//! Initialization of the weights: zeros, uniform within the data's bounds, random samples, PCA.

use crate::error::{Error, Result};
use crate::{Dataset, Float, Som};
use rand::{Rng, RngExt};

impl<T: Float, N> Som<T, N> {
    /// Every weight 0: the NXT study's initialization (and that of [`Som::new`]).
    pub fn init_zeros(&mut self) {
        self.weights.rows_mut().for_each(|w| w.fill(T::zero()));
        self.refresh_weight_bound();
    }

    /// Each weight drawn uniformly between the minimum and maximum of its dimension in `data`:
    /// lo + (hi - lo) u, or (1 - u) lo + u hi where hi - lo overflows (data spanning more than
    /// the float type's range), so that every weight is finite and within [lo, hi].
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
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
                let span = hi[k] - lo[k];
                *wk = T::of(if span.is_finite() {
                    lo[k] + span * u
                } else {
                    lo[k] * (1.0 - u) + hi[k] * u
                });
            }
        }
        self.refresh_weight_bound();
        Ok(())
    }

    /// Each unit's weights a copy of a sample drawn (with replacement) from `data`, as
    /// MiniSom's `random_weights_init`.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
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
        self.refresh_weight_bound();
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
    ///
    /// Cost: the full covariance matrix and its eigendecomposition, O(n dim^2) time for the
    /// covariance, O(dim^2) memory (8 dim^2 bytes) and O(dim^3) time for the eigenvectors; so it
    /// accepts dimensions up to [`Som::PCA_MAX_DIM`] (a 32 MiB covariance, a few seconds).
    /// For larger dimensions (a raw camera image) use
    /// [`init_pca_subspace`](Self::init_pca_subspace), O(n dim) per iteration.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's,
    /// [`Error::TooFewSamples`] with fewer than 2 samples, [`Error::InvalidParameter`] when the
    /// dimension exceeds [`Som::PCA_MAX_DIM`], and [`Error::NonFiniteUpdate`] (the map
    /// unchanged) when a weight on the plane would overflow the float type (data spanning
    /// nearly its whole range).
    pub fn init_pca(&mut self, data: &Dataset<'_, T>) -> Result<()> {
        self.check_data(data)?;
        let n = check_pca_samples(data)?;
        let dim = self.dim;
        if dim > Self::PCA_MAX_DIM {
            return Err(Error::InvalidParameter(
                somrl_traits::InvalidParameter::new(
                    "dim",
                    dim as f64,
                    "at most Som::PCA_MAX_DIM = 2048 for the exact PCA: use init_pca_subspace",
                ),
            ));
        }
        let (mean, scale) = mean_and_scale(data);
        let mut cov = nalgebra::DMatrix::<f64>::zeros(dim, dim);
        let mut centred = vec![0.0; dim];
        for x in data.samples() {
            centre(x, &mean, scale, &mut centred);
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
            scaled_component(
                eig.eigenvectors.column(k).iter().copied(),
                eig.eigenvalues[k],
                scale,
            )
        };
        let (pc1, pc2) = (component(0), component(1));
        self.place_on_plane(&mean, &pc1, &pc2)
    }

    /// The largest dimension [`init_pca`](Self::init_pca) accepts.
    pub const PCA_MAX_DIM: usize = 2048;

    /// The largest number of iterations [`init_pca_subspace`](Self::init_pca_subspace) accepts.
    pub const PCA_MAX_ITERATIONS: usize = 10_000;

    /// [`init_pca`](Self::init_pca) for any dimension: the two leading principal components by
    /// `iterations` steps of subspace (block power) iteration, then a Rayleigh-Ritz rotation,
    /// never forming the covariance matrix.
    ///
    /// Each iteration multiplies a dim x 2 basis by the covariance through the data, O(n dim)
    /// time, O(dim) memory; the error in the plane shrinks like (l3 / l2)^iterations, so 20 to
    /// 100 iterations are usually plenty (more where l2 and l3 are close). The start is
    /// deterministic: the centred sample of largest norm, and the one farthest from its line.
    /// On data where both leading eigenvalues stand apart from the rest, the weights agree with
    /// `init_pca`'s to rounding; where an eigenvalue repeats, the plane is the same but its
    /// axes within it may differ.
    ///
    /// # Errors
    ///
    /// As [`init_pca`](Self::init_pca) (but no dimension limit), and
    /// [`Error::InvalidParameter`] for `iterations` of 0 or beyond [`Som::PCA_MAX_ITERATIONS`].
    pub fn init_pca_subspace(&mut self, data: &Dataset<'_, T>, iterations: usize) -> Result<()> {
        self.check_data(data)?;
        let n = check_pca_samples(data)?;
        if iterations == 0 || iterations > Self::PCA_MAX_ITERATIONS {
            return Err(Error::InvalidParameter(
                somrl_traits::InvalidParameter::new(
                    "iterations",
                    iterations as f64,
                    "between 1 and Som::PCA_MAX_ITERATIONS = 10000",
                ),
            ));
        }
        let dim = self.dim;
        let (mean, scale) = mean_and_scale(data);
        let mut c = vec![0.0; dim];
        // The start: the centred sample of largest norm, then the one farthest from its line.
        let mut q1 = vec![0.0; dim];
        let mut best = -1.0;
        for x in data.samples() {
            centre(x, &mean, scale, &mut c);
            let norm = dot(&c, &c);
            if norm > best {
                best = norm;
                q1.clone_from(&c);
            }
        }
        normalize(&mut q1);
        let mut q2 = vec![0.0; dim];
        best = -1.0;
        for x in data.samples() {
            centre(x, &mean, scale, &mut c);
            let p = dot(&c, &q1);
            c.iter_mut().zip(&q1).for_each(|(v, q)| *v -= p * q);
            let norm = dot(&c, &c);
            if norm > best {
                best = norm;
                q2.clone_from(&c);
            }
        }
        orthonormalize(&q1, &mut q2);
        let (mut z1, mut z2) = (vec![0.0; dim], vec![0.0; dim]);
        for _ in 0..iterations {
            covariance_times(
                data,
                &mean,
                scale,
                n,
                [&q1, &q2],
                [&mut z1, &mut z2],
                &mut c,
            );
            (q1, z1) = (z1, q1);
            (q2, z2) = (z2, q2);
            normalize(&mut q1);
            orthonormalize(&q1, &mut q2);
        }
        // Rayleigh-Ritz: the 2 x 2 covariance on the plane, diagonalized.
        covariance_times(
            data,
            &mean,
            scale,
            n,
            [&q1, &q2],
            [&mut z1, &mut z2],
            &mut c,
        );
        let (a, b, d) = (dot(&q1, &z1), dot(&q1, &z2), dot(&q2, &z2));
        let eig = nalgebra::SymmetricEigen::new(nalgebra::Matrix2::new(a, b, b, d));
        let (k1, k2) = if eig.eigenvalues[0] >= eig.eigenvalues[1] {
            (0, 1)
        } else {
            (1, 0)
        };
        let axis = |k: usize| {
            let (u, v) = (eig.eigenvectors[(0, k)], eig.eigenvectors[(1, k)]);
            let dir = q1.iter().zip(&q2).map(move |(p, q)| u * p + v * q);
            scaled_component(dir, eig.eigenvalues[k], scale)
        };
        let (pc1, pc2) = (axis(k1), axis(k2));
        self.place_on_plane(&mean, &pc1, &pc2)
    }

    /// Unit (r, c) at mean + a_r pc1 + b_c pc2, checked finite in `T` before any weight is
    /// written.
    fn place_on_plane(&mut self, mean: &[f64], pc1: &[f64], pc2: &[f64]) -> Result<()> {
        let spread = |i: usize, len: usize| {
            if len == 1 {
                0.0
            } else {
                -1.0 + 2.0 * i as f64 / (len - 1) as f64
            }
        };
        let (rows, cols) = (self.lattice.rows(), self.lattice.cols());
        let value = |u: usize, k: usize| {
            let (a, b) = (spread(u / cols, rows), spread(u % cols, cols));
            T::of(mean[k] + a * pc1[k] + b * pc2[k])
        };
        for u in 0..self.n_units() {
            for k in 0..self.dim {
                let v = value(u, k);
                if !v.is_finite_value() {
                    return Err(Error::NonFiniteUpdate {
                        unit: u,
                        index: k,
                        value: v.as_f64(),
                    });
                }
            }
        }
        for (u, w) in self.weights.rows_mut().enumerate() {
            for (k, wk) in w.iter_mut().enumerate() {
                *wk = value(u, k);
            }
        }
        self.refresh_weight_bound();
        Ok(())
    }
}

/// The number of samples, at least the 2 a PCA needs.
fn check_pca_samples<T: Float>(data: &Dataset<'_, T>) -> Result<usize> {
    let n = data.n_samples();
    if n < 2 {
        return Err(Error::TooFewSamples {
            operation: "PCA initialization",
            needed: 2,
            found: n,
        });
    }
    Ok(n)
}

/// The mean of the data and a power of two to divide centred values by: 1 unless the
/// products of centred values could overflow (data beyond 1e140), so that ordinary data
/// gets exactly the arithmetic it always had; division by a power of two is exact.
fn mean_and_scale<T: Float>(data: &Dataset<'_, T>) -> (Vec<f64>, f64) {
    let n = data.n_samples() as f64;
    let mut mean = vec![0.0; data.dim()];
    let mut big = false;
    for x in data.samples() {
        for (m, v) in mean.iter_mut().zip(x) {
            *m += v.as_f64();
            big |= v.as_f64().abs() > 1e140;
        }
    }
    if big || mean.iter().any(|m| !m.is_finite()) {
        // Sum x / n instead: no overflow.
        mean.fill(0.0);
        for x in data.samples() {
            for (m, v) in mean.iter_mut().zip(x) {
                *m += v.as_f64() / n;
            }
        }
        (mean, 2f64.powi(600))
    } else {
        mean.iter_mut().for_each(|m| *m /= n);
        (mean, 1.0)
    }
}

/// (x - mean) / scale into `out`.
fn centre<T: Float>(x: &[T], mean: &[f64], scale: f64, out: &mut [f64]) {
    for ((c, v), m) in out.iter_mut().zip(x).zip(mean) {
        *c = if scale == 1.0 {
            v.as_f64() - m
        } else {
            v.as_f64() / scale - m / scale
        };
    }
}

/// The eigenvector `v` times sqrt(eigenvalue) (of the scaled covariance) times `scale`, its
/// sign chosen so that its largest component is positive.
fn scaled_component(v: impl Iterator<Item = f64> + Clone, eigenvalue: f64, scale: f64) -> Vec<f64> {
    let pivot = v
        .clone()
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    let sign = if pivot < 0.0 { -1.0 } else { 1.0 };
    let s = eigenvalue.max(0.0).sqrt() * sign;
    v.map(|x| x * s * scale).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Scales `v` to unit length (leaves a zero vector zero).
fn normalize(v: &mut [f64]) {
    let norm = dot(v, v).sqrt();
    if norm > 0.0 {
        v.iter_mut().for_each(|x| *x /= norm);
    }
}

/// Makes `q2` orthogonal to the unit vector `q1` (twice, for accuracy) and of unit length.
fn orthonormalize(q1: &[f64], q2: &mut [f64]) {
    for _ in 0..2 {
        let p = dot(q1, q2);
        q2.iter_mut().zip(q1).for_each(|(v, q)| *v -= p * q);
    }
    normalize(q2);
}

/// z_k = Cov q_k for the two basis vectors, through the data: sum_i c_i (c_i . q_k) / (n - 1)
/// with c_i the centred (scaled) samples; `c` is scratch of length dim.
fn covariance_times<T: Float>(
    data: &Dataset<'_, T>,
    mean: &[f64],
    scale: f64,
    n: usize,
    q: [&[f64]; 2],
    z: [&mut Vec<f64>; 2],
    c: &mut [f64],
) {
    let [z1, z2] = z;
    z1.fill(0.0);
    z2.fill(0.0);
    for x in data.samples() {
        centre(x, mean, scale, c);
        let (t1, t2) = (dot(c, q[0]), dot(c, q[1]));
        for ((a, b), v) in z1.iter_mut().zip(z2.iter_mut()).zip(c.iter()) {
            *a += v * t1;
            *b += v * t2;
        }
    }
    let d = (n - 1) as f64;
    z1.iter_mut().chain(z2.iter_mut()).for_each(|v| *v /= d);
}
