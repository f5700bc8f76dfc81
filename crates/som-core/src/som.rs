//! The map: a lattice, a codebook of weight vectors, a neighbourhood and a distance.

use crate::error::{Error, Result, check_finite};
use crate::neighborhood::gaussian;
use crate::{AnyNeighborhood, Dataset, Distance, Float, Lattice, Neighborhood, kernels};

/// A Kohonen self-organizing map.
///
/// A map is a [`Lattice`] of units, each with a weight vector of dimension [`dim`](Som::dim)
/// (the codebook), a [`Neighborhood`] h_ci(t) that holds the learning rate, and a [`Distance`]
/// that picks the winner. `T` is `f32` or `f64`.
///
/// New maps start with all weights at zero (the NXT study's initialization); see the `init_*`
/// methods for the others. Training:
///
/// - [`step`](Som::step): one online step of eq. 2 on one sample at step t;
/// - [`train_ordered`](Som::train_ordered): online over a data set, sample t mod N at step t
///   (MiniSom's `train(data, T, random_order=False)`);
/// - [`train_shuffled`](Som::train_shuffled): online, each epoch in a new random order;
/// - [`train_batch`](Som::train_batch): Kohonen's batch map, deterministic for any split of
///   the data (see [`BatchAccumulator`](crate::BatchAccumulator)).
///
/// ```
/// use som_core::{Dataset, Gaussian, Lattice, Som};
///
/// let data: Vec<[f64; 2]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64]).collect();
/// let data = Dataset::from_rows(&data)?;
/// let g = Gaussian::minisom(0.5, 2.0, 1000)?;
/// let mut som = Som::<f64>::new(Lattice::rectangular(5, 5)?, 2, g.into())?;
/// som.train_ordered(&data, 1000)?;
/// assert!(som.quantization_error(&data)? < 1.5);
/// let unit = som.best_matching_unit(&[0.0, 0.0])?;
/// assert!(unit < 25);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Som<T: Float, N = AnyNeighborhood> {
    pub(crate) lattice: Lattice,
    pub(crate) dim: usize,
    /// Unit j's weights at `j * dim .. (j + 1) * dim`.
    pub(crate) weights: Vec<T>,
    pub(crate) neighborhood: N,
    pub(crate) distance: Distance,
    scratch: Scratch,
}

/// Buffers reused by every online step, so that a step allocates nothing.
#[derive(Clone, Default)]
struct Scratch {
    h: Vec<f64>,
    rows: Vec<f64>,
    cols: Vec<f64>,
}

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
}

impl Scratch {
    fn for_lattice(l: &Lattice) -> Option<Self> {
        use somrl_traits::memory::try_filled;
        Some(Self {
            h: try_filled(l.n_units(), 0.0)?,
            rows: try_filled(l.rows(), 0.0)?,
            cols: try_filled(l.cols(), 0.0)?,
        })
    }
}

impl<T: Float, N> PartialEq for Som<T, N>
where
    N: PartialEq,
{
    fn eq(&self, other: &Self) -> bool {
        self.lattice == other.lattice
            && self.dim == other.dim
            && self.weights == other.weights
            && self.neighborhood == other.neighborhood
            && self.distance == other.distance
    }
}

impl<T: Float, N> Som<T, N> {
    /// A map on `lattice` for vectors of dimension `dim`, all weights zero, Euclidean winner.
    ///
    /// The neighbourhood may be any type implementing [`Neighborhood`]; pass `.into()` of one
    /// of this crate's to get the default [`AnyNeighborhood`] type.
    pub fn new(lattice: Lattice, dim: usize, neighborhood: N) -> Result<Self> {
        if dim == 0 {
            return Err(Error::ZeroDimension);
        }
        let n = lattice
            .n_units()
            .checked_mul(dim)
            .filter(|n| *n <= isize::MAX as usize / std::mem::size_of::<T>())
            .ok_or(Error::LatticeTooLarge {
                rows: lattice.rows(),
                cols: lattice.cols(),
            })?;
        let too_large = Error::LatticeTooLarge {
            rows: lattice.rows(),
            cols: lattice.cols(),
        };
        let weights = somrl_traits::memory::try_filled(n, T::zero()).ok_or(too_large.clone())?;
        Ok(Self {
            lattice,
            dim,
            weights,
            neighborhood,
            distance: Distance::Euclidean,
            scratch: Scratch::for_lattice(&lattice).ok_or(too_large)?,
        })
    }

    /// A map with the given weights (unit by unit, `n_units * dim` values, all finite).
    pub fn with_weights(
        lattice: Lattice,
        dim: usize,
        neighborhood: N,
        weights: &[T],
    ) -> Result<Self> {
        let mut som = Self::new(lattice, dim, neighborhood)?;
        som.set_weights(weights)?;
        Ok(som)
    }

    /// The same map comparing samples with units by `distance`.
    pub fn with_distance(mut self, distance: Distance) -> Self {
        self.distance = distance;
        self
    }

    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// The dimension of the weight vectors and of the samples.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The number of units.
    pub fn n_units(&self) -> usize {
        self.lattice.n_units()
    }

    /// The distance used to find the winner.
    pub fn distance(&self) -> Distance {
        self.distance
    }

    /// The neighbourhood.
    pub fn neighborhood(&self) -> &N {
        &self.neighborhood
    }

    /// The neighbourhood, to change its parameters between training phases.
    pub fn neighborhood_mut(&mut self) -> &mut N {
        &mut self.neighborhood
    }

    /// All weights, unit by unit.
    pub fn weights_flat(&self) -> &[T] {
        &self.weights
    }

    /// The codebook as a `dim x n_units` nalgebra view: column j is unit j's weights.
    pub fn weights(&self) -> nalgebra::DMatrixView<'_, T> {
        nalgebra::DMatrixView::from_slice(&self.weights, self.dim, self.n_units())
    }

    /// Unit `unit`'s weight vector.
    pub fn unit_weights(&self, unit: usize) -> Result<&[T]> {
        if unit >= self.n_units() {
            return Err(Error::UnitOutOfRange {
                unit,
                units: self.n_units(),
            });
        }
        Ok(&self.weights[unit * self.dim..(unit + 1) * self.dim])
    }

    /// Replaces every weight (`n_units * dim` values, unit by unit, all finite).
    pub fn set_weights(&mut self, weights: &[T]) -> Result<()> {
        if weights.len() != self.weights.len() {
            return Err(Error::WeightShape {
                expected: self.weights.len(),
                found: weights.len(),
                units: self.n_units(),
                dim: self.dim,
            });
        }
        check_finite("weights", weights)?;
        self.weights.copy_from_slice(weights);
        Ok(())
    }

    /// Checks that a sample has the map's dimension and finite values.
    pub(crate) fn check_sample(&self, x: &[T]) -> Result<()> {
        if x.len() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: x.len(),
            });
        }
        check_finite("sample", x)
    }

    /// Checks that a data set has the map's dimension.
    pub(crate) fn check_data(&self, data: &Dataset<'_, T>) -> Result<()> {
        if data.dim() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: data.dim(),
            });
        }
        Ok(())
    }

    /// The winner and runner-up for a checked sample (runner-up `None` on a one-unit map).
    pub(crate) fn best_two_unchecked(&self, x: &[T]) -> (usize, Option<usize>) {
        if self.distance == Distance::Euclidean {
            let (b1, _, b2, _) = kernels::best_two(&self.weights, x);
            return (b1, (b2 != usize::MAX).then_some(b2));
        }
        let mut best: Option<(usize, f64)> = None;
        let mut second: Option<(usize, f64)> = None;
        for (j, w) in self.weights.chunks_exact(self.dim).enumerate() {
            let d = self.distance.rank(x, w);
            match best {
                Some((_, bd)) if d >= bd => {
                    if second.is_none_or(|(_, sd)| d < sd) {
                        second = Some((j, d));
                    }
                }
                _ => {
                    second = best;
                    best = Some((j, d));
                }
            }
        }
        (best.map_or(0, |b| b.0), second.map(|s| s.0))
    }

    /// The best-matching unit c of eq. 1: the unit whose weights are nearest to `x` by the
    /// map's distance (ties: the lowest index).
    pub fn best_matching_unit(&self, x: &[T]) -> Result<usize> {
        self.check_sample(x)?;
        Ok(self.best_two_unchecked(x).0)
    }

    /// The best and second-best matching units of `x`; the second is `None` on a one-unit map.
    pub fn best_two_units(&self, x: &[T]) -> Result<(usize, Option<usize>)> {
        self.check_sample(x)?;
        Ok(self.best_two_unchecked(x))
    }

    /// The best-matching unit of every sample.
    pub fn quantize_all(&self, data: &Dataset<'_, T>) -> Result<Vec<usize>> {
        self.check_data(data)?;
        Ok(data
            .samples()
            .map(|x| self.best_two_unchecked(x).0)
            .collect())
    }
}

impl<T: Float, N: Neighborhood> Som<T, N> {
    /// One online step of eq. 2 at step `t`: finds the winner c of `x`, then moves every unit
    /// i by m_i += h_ci(t) (x - m_i). Returns c. Allocates nothing.
    ///
    /// To train on a data set, prefer [`train_ordered`](Self::train_ordered) or
    /// [`train_shuffled`](Self::train_shuffled): they give exactly the weights of `step` on each
    /// sample in turn, and on CPUs with AVX-512 they fuse each update with the next sample's
    /// winner search (one pass over an `f32` codebook instead of two: 5.5 us against 6.4 us a
    /// step for a 20 x 20 map of 100-dimensional vectors on the project's reference machine,
    /// `cargo bench -p somrl-benches --bench som`).
    pub fn step(&mut self, x: &[T], t: u64) -> Result<usize> {
        self.check_sample(x)?;
        let c = self.best_two_unchecked(x).0;
        self.update_unchecked(x, c, t);
        Ok(c)
    }

    /// The update of eq. 2 with a given winner, as MiniSom's `update` (and its fixed points).
    pub fn update(&mut self, x: &[T], winner: usize, t: u64) -> Result<()> {
        self.check_sample(x)?;
        if winner >= self.n_units() {
            return Err(Error::UnitOutOfRange {
                unit: winner,
                units: self.n_units(),
            });
        }
        self.update_unchecked(x, winner, t);
        Ok(())
    }

    /// h_ci(t) for every unit i, given the winner c, into `h`.
    pub(crate) fn neighborhood_row(&mut self, winner: usize, t: u64) {
        let Scratch { h, rows, cols } = &mut self.scratch;
        if let Some((alpha, sigma)) = self.neighborhood.separable_gaussian(t)
            && self.lattice.axis_squared_offsets(winner, rows, cols)
        {
            // exp(-(dr^2 + dc^2) / 2s^2) = exp(-dr^2 / 2s^2) exp(-dc^2 / 2s^2): rows + cols
            // exponentials instead of rows x cols, multiplied in MiniSom's order.
            for r in rows.iter_mut() {
                *r = gaussian(*r, sigma);
            }
            for c in cols.iter_mut() {
                *c = gaussian(*c, sigma);
            }
            for (hr, gr) in h.chunks_exact_mut(cols.len()).zip(rows.iter()) {
                for (hj, gc) in hr.iter_mut().zip(cols.iter()) {
                    *hj = (gr * gc) * alpha;
                }
            }
            return;
        }
        let kernel = self.neighborhood.kernel(t);
        let r2 = self
            .neighborhood
            .support(t)
            .map_or(f64::INFINITY, |r| r * r);
        for (j, hj) in h.iter_mut().enumerate() {
            let d2 = self.lattice.squared_distance(winner, j);
            *hj = if d2 > r2 { 0.0 } else { kernel(d2) };
        }
    }

    pub(crate) fn update_unchecked(&mut self, x: &[T], winner: usize, t: u64) {
        self.neighborhood_row(winner, t);
        kernels::move_toward_all(&mut self.weights, x, &self.scratch.h);
    }

    /// Online training for `steps` steps, in order: at step t, sample t mod N (MiniSom's
    /// `train(data, steps, random_order=False)`).
    pub fn train_ordered(&mut self, data: &Dataset<'_, T>, steps: u64) -> Result<()> {
        self.check_data(data)?;
        let n = data.n_samples() as u64;
        self.train_sequence(data, (0..steps).map(|t| (t % n) as usize));
        Ok(())
    }

    /// Online training for `steps` steps in shuffled order: each pass over the data visits
    /// every sample once, in a fresh random order drawn from `rng` (Fisher-Yates) when the pass
    /// begins.
    pub fn train_shuffled<R: rand::Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        steps: u64,
        rng: &mut R,
    ) -> Result<()> {
        use rand::seq::SliceRandom;
        self.check_data(data)?;
        let mut order: Vec<usize> = (0..data.n_samples()).collect();
        let mut next = order.len();
        let sequence = (0..steps).map(|_| {
            if next == order.len() {
                order.shuffle(rng);
                next = 0;
            }
            next += 1;
            order[next - 1]
        });
        self.train_sequence(data, sequence);
        Ok(())
    }

    /// Online steps t = 0, 1, ... on the samples whose indices `indices` gives (the data
    /// checked, the indices in range): exactly [`Som::step`] on each in turn. With the
    /// Euclidean distance each update is handed the next sample, so that on AVX-512 it is fused
    /// with that sample's winner search (one pass over the codebook instead of two, the same
    /// weights and winners).
    fn train_sequence(&mut self, data: &Dataset<'_, T>, mut indices: impl Iterator<Item = usize>) {
        let Some(first) = indices.next() else {
            return;
        };
        let mut x = data.sample(first);
        let mut c = self.best_two_unchecked(x).0;
        for t in 0.. {
            let Some(next) = indices.next() else {
                self.update_unchecked(x, c, t);
                return;
            };
            let y = data.sample(next);
            if self.distance == Distance::Euclidean {
                self.neighborhood_row(c, t);
                c = kernels::update_then_best_two(&mut self.weights, x, &self.scratch.h, y).0;
            } else {
                self.update_unchecked(x, c, t);
                c = self.best_two_unchecked(y).0;
            }
            x = y;
        }
    }
}
