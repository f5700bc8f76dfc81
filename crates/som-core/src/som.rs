//! The map: a lattice, a codebook of weight vectors, a neighbourhood and a distance.

use crate::codebook::Codebook;
use crate::error::{Error, Result, check_finite};
use crate::neighborhood::separable_gaussian_axes;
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
///   the data (see [`BatchAccumulator`](crate::BatchAccumulator)); it ignores the
///   neighbourhood's learning rate (each unit goes to the neighbourhood-weighted mean).
///
/// Each `train_*` starts at step 0; `train_ordered_from`, `train_shuffled_from` and
/// `train_batch_from` continue from a given step and return the next, for training in chunks.
/// [`Som::builder`] builds a map from named, checked parameters.
///
/// ```
/// use som_core::{Dataset, Gaussian, Lattice, Som};
///
/// let data: Vec<[f64; 2]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64]).collect();
/// let data = Dataset::from_rows(&data)?;
/// let g = Gaussian::minisom(2.0, 0.5, 1000)?;
/// let mut som = Som::<f64>::new(Lattice::rectangular(5, 5)?, 2, g.into())?;
/// som.train_ordered(&data, 1000)?;
/// assert!(som.quantization_error(&data)? < 1.5);
/// let unit = som.best_matching_unit(&[0.0, 0.0])?;
/// assert!(unit < 25);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// Its `Debug` shows the lattice, dimension, neighbourhood and distance, not the codebook (a
/// 50 x 50 map of 100-dimensional vectors would print 250,000 numbers into a panic message):
/// read the weights with [`weights`](Som::weights).
#[derive(Clone)]
pub struct Som<T: Float, N = AnyNeighborhood> {
    pub(crate) lattice: Lattice,
    pub(crate) dim: usize,
    /// The units' weight vectors (rows padded for the kernels; see [`Codebook`]).
    pub(crate) weights: Codebook<T>,
    pub(crate) neighborhood: N,
    pub(crate) distance: Distance,
    /// An upper bound on every |weight| (exact after any write of the whole codebook, then
    /// grown by each step's bound), so that a step can show cheaply that its update cannot
    /// overflow; see [`Som::step`].
    weight_bound: f64,
    pub(crate) scratch: Scratch<T>,
}

/// Buffers reused by every online step, so that a step allocates nothing.
#[derive(Clone)]
pub(crate) struct Scratch<T> {
    pub(crate) h: Vec<f64>,
    rows: Vec<f64>,
    cols: Vec<f64>,
    /// Lattice offsets and distinct exponentials for [`separable_gaussian_axes`].
    offsets: Vec<usize>,
    table: Vec<f64>,
    /// Two samples laid out as codebook rows (aligned, zero-padded), so that the kernels read
    /// them whole, chunk for chunk with the rows: the current sample and the next one (a
    /// masked step keeps its sample with zeros for the missing components in the first, and
    /// its mask as 1 or 0 in the second).
    pub(crate) samples: Codebook<T>,
}

impl<T> std::fmt::Debug for Scratch<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
}

impl<T: Float> Scratch<T> {
    fn new(l: &Lattice, dim: usize) -> Option<Self> {
        use somrl_traits::__private::try_filled;
        Some(Self {
            h: try_filled(l.n_units(), 0.0)?,
            rows: try_filled(l.rows(), 0.0)?,
            cols: try_filled(l.cols(), 0.0)?,
            offsets: try_filled(l.rows().checked_add(l.cols())?, 0)?,
            table: try_filled(l.rows().max(l.cols()), 0.0)?,
            samples: Codebook::zeros(2, dim)?,
        })
    }
}

/// The largest |v| of `values`, as `f64` (0 for none; a NaN is passed over). Eight running
/// maxima by compare-and-select, so that it vectorizes: a step calls it on every sample.
pub(crate) fn max_abs<T: Float>(values: &[T]) -> f64 {
    let mut m = [T::zero(); 8];
    let chunks = values.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for (mk, v) in m.iter_mut().zip(c) {
            let a = v.abs();
            *mk = if a > *mk { a } else { *mk };
        }
    }
    for v in rest {
        let a = v.abs();
        m[0] = if a > m[0] { a } else { m[0] };
    }
    m.iter().fold(0.0f64, |acc, v| acc.max(v.as_f64()))
}

/// The smallest and largest of 0 and the values of `h` (a NaN is passed over), eight running
/// extremes by compare-and-select, so that it vectorizes.
fn h_range(h: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = ([0.0f64; 8], [0.0f64; 8]);
    let chunks = h.chunks_exact(8);
    let rest = chunks.remainder();
    for c in chunks {
        for ((l, u), v) in lo.iter_mut().zip(hi.iter_mut()).zip(c) {
            *l = if *v < *l { *v } else { *l };
            *u = if *v > *u { *v } else { *u };
        }
    }
    for v in rest {
        lo[0] = if *v < lo[0] { *v } else { lo[0] };
        hi[0] = if *v > hi[0] { *v } else { hi[0] };
    }
    (
        lo.iter().fold(0.0f64, |a, v| a.min(*v)),
        hi.iter().fold(0.0f64, |a, v| a.max(*v)),
    )
}

/// The map's shape and parameters; the codebook as its size only.
impl<T: Float, N: std::fmt::Debug> std::fmt::Debug for Som<T, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Som")
            .field(
                "lattice",
                &format_args!(
                    "{} x {} {:?} {:?}",
                    self.lattice.rows(),
                    self.lattice.cols(),
                    self.lattice.topology(),
                    self.lattice.boundary()
                ),
            )
            .field("dim", &self.dim)
            .field("neighborhood", &self.neighborhood)
            .field("distance", &self.distance)
            .field(
                "weights",
                &format_args!(
                    "{} units x {} {}",
                    self.n_units(),
                    self.dim,
                    std::any::type_name::<T>()
                ),
            )
            .finish()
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
    ///
    /// # Errors
    ///
    /// [`Error::ZeroDimension`] for `dim` 0, [`Error::MapTooLarge`] when the codebook (units x
    /// dim weights) cannot be allocated.
    pub fn new(lattice: Lattice, dim: usize, neighborhood: N) -> Result<Self> {
        if dim == 0 {
            return Err(Error::ZeroDimension);
        }
        let too_large = Error::MapTooLarge {
            units: lattice.n_units(),
            dim,
        };
        let weights = Codebook::zeros(lattice.n_units(), dim).ok_or(too_large.clone())?;
        Ok(Self {
            lattice,
            dim,
            weights,
            neighborhood,
            distance: Distance::Euclidean,
            weight_bound: 0.0,
            scratch: Scratch::new(&lattice, dim).ok_or(too_large)?,
        })
    }

    /// A map with the given weights (unit by unit, `n_units * dim` values, all finite).
    ///
    /// # Errors
    ///
    /// As [`Som::new`] and [`Som::set_weights`].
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

    /// The number of states the map encodes as a quantizer: one per unit, as
    /// [`n_units`](Self::n_units). An inherent method, so that `som.n_states()` needs no type
    /// annotation although `Som` implements `somrl_traits::Quantizer` for several input types
    /// (slices, `Vec`s, nalgebra vectors, arrays).
    ///
    /// ```
    /// use som_core::{Lattice, Som, Touzet};
    /// use somrl_traits::Quantizer;
    ///
    /// let som = Som::<f64>::new(Lattice::rectangular(3, 4)?, 2, Touzet::default().into())?;
    /// assert_eq!(som.n_states(), 12);
    /// // Arrays quantize in place, without a Vec.
    /// assert_eq!(som.quantize(&[0.0, 0.0])?.index(), 0);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    pub fn n_states(&self) -> usize {
        self.n_units()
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

    /// All weights, unit by unit: `n_units * dim` values, unit j's at `j * dim..(j + 1) * dim`.
    ///
    /// The map stores each unit's weights padded with zeros to a multiple of 16 values when
    /// `dim` is 16 or more, so that every row starts on a cache line and every load and store
    /// of a step covers one line; so this is borrowed when no padding is needed (`dim < 16` or
    /// a multiple of 16) and a compact copy otherwise. To read without copying, use
    /// [`weights`](Self::weights) (a strided view) or [`unit_weights`](Self::unit_weights).
    ///
    /// ```
    /// use som_core::{Gaussian, Lattice, Som};
    ///
    /// let g = Gaussian::minisom(1.0, 0.5, 10)?;
    /// let weights: Vec<f32> = (0..4 * 20).map(|i| i as f32).collect();
    /// let som = Som::<f32>::with_weights(Lattice::rectangular(2, 2)?, 20, g.into(), &weights)?;
    /// assert_eq!(som.weights_flat()[..], weights[..]);
    /// assert_eq!(som.weights().column(1).iter().next(), Some(&20.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn weights_flat(&self) -> std::borrow::Cow<'_, [T]> {
        if self.weights.is_compact() {
            std::borrow::Cow::Borrowed(self.weights.padded())
        } else {
            std::borrow::Cow::Owned(self.weights.to_compact())
        }
    }

    /// The codebook as a `dim x n_units` nalgebra view: column j is unit j's weights (columns
    /// are a stride apart, see [`weights_flat`](Self::weights_flat); no copy).
    pub fn weights(&self) -> nalgebra::DMatrixView<'_, T> {
        use nalgebra::{Dyn, U1};
        nalgebra::DMatrixView::from_slice_with_strides_generic(
            self.weights.padded(),
            Dyn(self.dim),
            Dyn(self.n_units()),
            U1,
            Dyn(self.weights.stride()),
        )
    }

    /// Unit `unit`'s weight vector.
    ///
    /// # Errors
    ///
    /// [`Error::UnitOutOfRange`] if `unit >= n_units()`.
    pub fn unit_weights(&self, unit: usize) -> Result<&[T]> {
        if unit >= self.n_units() {
            return Err(Error::UnitOutOfRange {
                unit,
                units: self.n_units(),
            });
        }
        Ok(self.weights.row(unit))
    }

    /// Replaces every weight (`n_units * dim` values, unit by unit, all finite).
    ///
    /// # Errors
    ///
    /// [`Error::WeightShape`] for the wrong number of values, [`Error::NonFinite`] for a NaN
    /// or infinite one (the map unchanged either way).
    pub fn set_weights(&mut self, weights: &[T]) -> Result<()> {
        let expected = self.n_units() * self.dim;
        if weights.len() != expected {
            return Err(Error::WeightShape {
                expected,
                found: weights.len(),
                units: self.n_units(),
                dim: self.dim,
            });
        }
        check_finite("weights", weights)?;
        self.weights.copy_from_compact(weights);
        self.refresh_weight_bound();
        Ok(())
    }

    /// Sets the bound on |weight| to the exact largest magnitude; called after every write of
    /// the whole codebook.
    pub(crate) fn refresh_weight_bound(&mut self) {
        self.weight_bound = max_abs(self.weights.padded());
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
            let book = &self.weights;
            let (b1, _, b2, _) = kernels::best_two(book.padded(), book.stride(), x);
            return (b1, (b2 != usize::MAX).then_some(b2));
        }
        best_two_by(&self.weights, self.distance, x)
    }

    /// The winner for a checked sample: the first unit of
    /// [`best_two_unchecked`](Self::best_two_unchecked), found without tracking the runner-up.
    pub(crate) fn winner_unchecked(&self, x: &[T]) -> usize {
        if self.distance == Distance::Euclidean {
            return kernels::nearest(self.weights.padded(), self.weights.stride(), x);
        }
        self.best_two_unchecked(x).0
    }

    /// The best-matching unit c of eq. 1: the unit whose weights are nearest to `x` by the
    /// map's distance (ties: the lowest index).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `x` is not `dim` long, [`Error::NonFinite`] for a NaN or
    /// infinite component.
    pub fn best_matching_unit(&self, x: &[T]) -> Result<usize> {
        self.check_sample(x)?;
        Ok(self.winner_unchecked(x))
    }

    /// The best and second-best matching units of `x`; the second is `None` on a one-unit map.
    ///
    /// # Errors
    ///
    /// As [`Som::best_matching_unit`].
    pub fn best_two_units(&self, x: &[T]) -> Result<(usize, Option<usize>)> {
        self.check_sample(x)?;
        Ok(self.best_two_unchecked(x))
    }

    /// The best-matching unit of every sample: for each, exactly the unit
    /// [`best_matching_unit`](Self::best_matching_unit) gives.
    ///
    /// For the Euclidean distance the winners come from one matrix product per block of 256
    /// samples (data and codebook centred on the codebook's mean, which costs units x dim, not
    /// samples x dim), with every unit within the product's rounding bound of the best
    /// rechecked by the direct distance, as a batch epoch finds them; the blocks are spread
    /// over rayon's threads with the `parallel` feature. The bound grows with the samples'
    /// distance from that centre: data far from the whole codebook gets more rechecks, never
    /// another winner.
    /// Cost: samples x units x dim multiply-adds, plus the rechecks (rare unless units are
    /// nearly equidistant from a sample); memory: one block of 256 x units scores per thread
    /// and a centred copy of the codebook. Other distances scan each sample directly, the
    /// samples spread over the threads in the same pieces.
    ///
    /// ```
    /// use som_core::{Dataset, Lattice, Som, Touzet};
    /// let weights = [0.0f32, 0.0, 10.0, 10.0];
    /// let som = Som::<f32>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &weights)?;
    /// let data = Dataset::new(&[1.0f32, 2.0, 9.0, 8.0, 6.0, 5.0], 2)?;
    /// assert_eq!(som.quantize_all(&data)?, [0, 1, 1]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
    pub fn quantize_all(&self, data: &Dataset<'_, T>) -> Result<Vec<usize>> {
        self.check_data(data)?;
        if self.distance == Distance::Euclidean {
            return Ok(crate::gemm_winners::all_winners(&self.weights, data));
        }
        // The direct scan, sample by sample, in the same pieces over the threads.
        let (book, distance, dim) = (&self.weights, self.distance, self.dim);
        let mut out = vec![0usize; data.n_samples()];
        let mut scratch = Vec::new();
        crate::gemm_winners::in_pieces(
            &mut out,
            data.as_flat(),
            dim,
            &mut scratch,
            |chunk, _, found| {
                found.clear();
                found.extend(
                    chunk
                        .chunks_exact(dim)
                        .map(|x| best_two_by(book, distance, x).0),
                );
            },
        );
        Ok(out)
    }
}

/// The best and second-best units of `x` in `book` by a distance other than the Euclidean
/// (whose kernels scan faster): the lowest index among equals, the second `None` on a one-unit
/// map.
fn best_two_by<T: Float>(
    book: &Codebook<T>,
    distance: Distance,
    x: &[T],
) -> (usize, Option<usize>) {
    let mut best: Option<(usize, f64)> = None;
    let mut second: Option<(usize, f64)> = None;
    for (j, w) in book.rows().enumerate() {
        let d = distance.rank(x, w);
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

impl<T: Float, N: Neighborhood> Som<T, N> {
    /// One online step of eq. 2 at step `t`: finds the winner c of `x`, then moves every unit
    /// i by m_i += h_ci(t) (x - m_i). Returns c. Allocates nothing, except on the rare checked
    /// path below.
    ///
    /// To train on a data set, prefer [`train_ordered`](Self::train_ordered) or
    /// [`train_shuffled`](Self::train_shuffled): they give exactly the weights of `step` on each
    /// sample in turn, and on CPUs with AVX-512 they fuse each update with the next sample's
    /// winner search (one pass over an `f32` codebook instead of two; for the figures see
    /// `cargo bench -p somrl-benches --bench som` and docs/benchmarks.md).
    ///
    /// Finite in, finite out: a step whose update would make a weight infinite or NaN (samples
    /// and weights near the float type's limits, or a neighbourhood returning a huge or
    /// non-finite h) is refused and leaves the map unchanged. Most steps show their safety from
    /// a running bound on |w| at the cost of a pass over h; the others run on a copy of the
    /// codebook, checked before it replaces the map's (the same kernel, so the same bits).
    ///
    /// # Errors
    ///
    /// As [`Som::best_matching_unit`], and [`Error::NonFiniteUpdate`] (the map unchanged) for
    /// an update that would leave a weight non-finite.
    pub fn step(&mut self, x: &[T], t: u64) -> Result<usize> {
        self.check_sample(x)?;
        self.scratch.samples.set_row(0, x);
        let c = self.winner_of_loaded(0);
        self.update_loaded(0, c, t)?;
        Ok(c)
    }

    /// The update of eq. 2 with a given winner, as MiniSom's `update` (and its fixed points).
    ///
    /// # Errors
    ///
    /// As [`Som::step`], and [`Error::UnitOutOfRange`] if `winner >= n_units()`.
    pub fn update(&mut self, x: &[T], winner: usize, t: u64) -> Result<()> {
        self.check_sample(x)?;
        if winner >= self.n_units() {
            return Err(Error::UnitOutOfRange {
                unit: winner,
                units: self.n_units(),
            });
        }
        self.scratch.samples.set_row(0, x);
        self.update_loaded(0, winner, t)
    }

    /// h_ci(t) for every unit i, given the winner c, into `h`.
    pub(crate) fn neighborhood_row(&mut self, winner: usize, t: u64) {
        let Scratch {
            h,
            rows,
            cols,
            offsets,
            table,
            ..
        } = &mut self.scratch;
        if let Some((alpha, sigma)) = self.neighborhood.separable_gaussian(t)
            && separable_gaussian_axes(&self.lattice, winner, sigma, (offsets, table), rows, cols)
        {
            // exp(-(dr^2 + dc^2) / 2s^2) = exp(-dr^2 / 2s^2) exp(-dc^2 / 2s^2): at most
            // max(rows, cols) exponentials instead of rows x cols, multiplied in MiniSom's order.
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

    /// The winner of the sample in scratch slot `slot`. The Euclidean kernels read the sample
    /// with its zero padding, whole chunks from aligned memory, like the rows.
    fn winner_of_loaded(&self, slot: usize) -> usize {
        if self.distance == Distance::Euclidean {
            let x = self.scratch.samples.padded_row(slot);
            kernels::nearest(self.weights.padded(), self.weights.stride(), x)
        } else {
            self.winner_unchecked(self.scratch.samples.row(slot))
        }
    }

    /// The update of eq. 2 toward the sample in scratch slot `slot`.
    fn update_loaded(&mut self, slot: usize, winner: usize, t: u64) -> Result<()> {
        self.neighborhood_row(winner, t);
        if self.update_is_safe(slot) {
            let stride = self.weights.stride();
            let Scratch { h, samples, .. } = &self.scratch;
            kernels::move_toward_all(
                self.weights.padded_mut(),
                stride,
                samples.padded_row(slot),
                h,
            );
            Ok(())
        } else {
            self.update_checked(slot)
        }
    }

    /// Whether the update toward the sample in slot `slot` with the neighbourhood row in
    /// scratch provably stays finite (then the bound on |weight| becomes that of the result).
    ///
    /// With |w| <= M and |x| <= X, every intermediate of w + h (x - w) is at most
    /// (X + M)(1 + |h|) in magnitude and the result at most |1 - h| M + |h| X <= max(M, X) F
    /// with F = max_j (|1 - h_j| + |h_j|) (1 for h in [0, 1]), plus a few roundings. When the
    /// running bound is too loose to show it, the exact bound is computed and the test retried,
    /// so the answer depends only on the weights, never on the history of the bound.
    fn update_is_safe(&mut self, slot: usize) -> bool {
        let x_max = max_abs(self.scratch.samples.row(slot));
        self.update_is_safe_for(x_max)
    }

    /// [`Self::update_is_safe`] for a sample whose largest |component| is `x_max`.
    pub(crate) fn update_is_safe_for(&mut self, x_max: f64) -> bool {
        // Over every unit, moving or not (a negligible h only loosens the bound by nothing
        // measurable; `f64::max` passes over a NaN h, which the update skips too): the largest
        // and smallest h, two reductions without branches.
        let (lo, hi) = h_range(&self.scratch.h);
        let h_max = hi.max(-lo);
        let f = 1.0f64.max(2.0 * hi - 1.0).max(1.0 - 2.0 * lo);
        let limit = T::MAX / 4.0;
        let fits = |m: f64| {
            let reach = (x_max + m) * (1.0 + h_max);
            let next = x_max.max(m) * f * (1.0 + 8.0 * T::EPSILON);
            (reach <= limit && next <= limit).then_some(next.max(m))
        };
        if let Some(next) = fits(self.weight_bound) {
            self.weight_bound = next;
            return true;
        }
        self.refresh_weight_bound();
        match fits(self.weight_bound) {
            Some(next) => {
                self.weight_bound = next;
                true
            }
            None => false,
        }
    }

    /// The update toward the sample in slot `slot` on a copy of the codebook, committed only
    /// if every weight stays finite: the path of a step whose safety [`Self::update_is_safe`]
    /// could not show. The same kernel, so the same bits as the fast path.
    fn update_checked(&mut self, slot: usize) -> Result<()> {
        let mut copy = self.weights.clone();
        let stride = copy.stride();
        let Scratch { h, samples, .. } = &self.scratch;
        kernels::move_toward_all(copy.padded_mut(), stride, samples.padded_row(slot), h);
        self.commit_checked(copy)
    }

    /// An update by `apply(weights, stride, scratch)` with the neighbourhood row that
    /// [`Som::neighborhood_row`] last computed in `scratch.h`, for a sample whose largest
    /// |component| is `x_max`: in place when [`Self::update_is_safe_for`] shows it stays
    /// finite, else on a checked copy (the map unchanged if a weight would not be finite).
    pub(crate) fn update_with(
        &mut self,
        x_max: f64,
        apply: impl Fn(&mut [T], usize, &Scratch<T>),
    ) -> Result<()> {
        if self.update_is_safe_for(x_max) {
            let stride = self.weights.stride();
            apply(self.weights.padded_mut(), stride, &self.scratch);
            Ok(())
        } else {
            let mut copy = self.weights.clone();
            let stride = copy.stride();
            apply(copy.padded_mut(), stride, &self.scratch);
            self.commit_checked(copy)
        }
    }

    /// Replaces the codebook by `copy` (an updated copy of it) if every weight is finite, else
    /// leaves the map unchanged and names the first non-finite weight.
    fn commit_checked(&mut self, copy: Codebook<T>) -> Result<()> {
        for (unit, row) in copy.rows().enumerate() {
            if let Some(index) = row.iter().position(|v| !v.is_finite_value()) {
                return Err(Error::NonFiniteUpdate {
                    unit,
                    index,
                    value: row[index].as_f64(),
                });
            }
        }
        self.weights = copy;
        self.refresh_weight_bound();
        Ok(())
    }

    /// Online training for `steps` steps, in order: at step t, sample t mod N (MiniSom's
    /// `train(data, steps, random_order=False)`). Steps t = 0 to `steps - 1`: to continue
    /// training, use [`train_ordered_from`](Self::train_ordered_from).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's (nothing trained);
    /// [`Error::NonFiniteUpdate`] at the first step that [`Som::step`] would refuse: the steps
    /// before it stay applied, that one and the rest are not.
    pub fn train_ordered(&mut self, data: &Dataset<'_, T>, steps: u64) -> Result<()> {
        self.train_ordered_from(data, 0, steps).map(drop)
    }

    /// [`train_ordered`](Self::train_ordered) continued: steps t = `start` to
    /// `start + steps - 1`, sample t mod N at step t, the neighbourhood at step t. Returns the
    /// next step, `start + steps`, to pass to the next call: training in chunks gives exactly
    /// the weights of one run over all the steps, so a quality curve can be recorded between
    /// chunks.
    ///
    /// ```
    /// use som_core::{Dataset, Gaussian, Lattice, Som};
    ///
    /// let rows: Vec<[f64; 2]> = (0..100).map(|i| [(i % 10) as f64, (i / 10) as f64]).collect();
    /// let data = Dataset::from_rows(&rows)?;
    /// let steps = 1000;
    /// let g = Gaussian::minisom(2.0, 0.5, steps)?;
    /// let mut som = Som::<f64>::new(Lattice::rectangular(5, 5)?, 2, g.into())?;
    /// som.init_pca(&data)?;
    ///
    /// // The quantization error after every 100 steps.
    /// let mut t = 0;
    /// let curve = (0..10)
    ///     .map(|_| {
    ///         t = som.train_ordered_from(&data, t, 100)?;
    ///         som.quantization_error(&data)
    ///     })
    ///     .collect::<Result<Vec<f64>, _>>()?;
    /// assert_eq!(t, steps);
    /// assert!(curve[9] < curve[0]);
    ///
    /// // The same weights as one run of 1000 steps.
    /// let mut once = Som::<f64>::new(Lattice::rectangular(5, 5)?, 2, som.neighborhood().clone())?;
    /// once.init_pca(&data)?;
    /// once.train_ordered(&data, steps)?;
    /// assert_eq!(once.weights_flat(), som.weights_flat());
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`Som::train_ordered`], and [`Error::InvalidParameter`] naming `steps` when
    /// `start + steps` overflows `u64` (nothing trained).
    pub fn train_ordered_from(
        &mut self,
        data: &Dataset<'_, T>,
        start: u64,
        steps: u64,
    ) -> Result<u64> {
        self.check_data(data)?;
        let end = end_step("steps", start, steps)?;
        let n = data.n_samples() as u64;
        self.train_sequence(data, start, (start..end).map(|t| (t % n) as usize))?;
        Ok(end)
    }

    /// Online training for `steps` steps in shuffled order: each pass over the data visits
    /// every sample once, in a fresh random order drawn from `rng` (Fisher-Yates) when the pass
    /// begins. Steps t = 0 to `steps - 1`: to continue training, use
    /// [`train_shuffled_from`](Self::train_shuffled_from).
    ///
    /// # Errors
    ///
    /// As [`Som::train_ordered`].
    pub fn train_shuffled<R: rand::Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        steps: u64,
        rng: &mut R,
    ) -> Result<()> {
        self.train_shuffled_from(data, 0, steps, rng).map(drop)
    }

    /// [`train_shuffled`](Self::train_shuffled) continued: steps t = `start` to
    /// `start + steps - 1` with the neighbourhood at step t; returns the next step,
    /// `start + steps`.
    ///
    /// Each call begins a new pass over the data (the order of a pass is not kept between
    /// calls), so chunks of whole passes (multiples of N steps) visit every sample equally
    /// often; the weights differ from those of one long run, whose later passes shuffle the
    /// previous pass's order.
    ///
    /// ```
    /// use rand::SeedableRng;
    /// use som_core::{Dataset, Gaussian, Lattice, Som};
    ///
    /// let rows: Vec<[f64; 2]> = (0..50).map(|i| [(i % 7) as f64, (i % 5) as f64]).collect();
    /// let data = Dataset::from_rows(&rows)?;
    /// let g = Gaussian::minisom(1.5, 0.5, 500)?;
    /// let mut som = Som::<f64>::new(Lattice::rectangular(4, 4)?, 2, g.into())?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    /// let t = som.train_shuffled_from(&data, 0, 250, &mut rng)?;
    /// assert_eq!(som.train_shuffled_from(&data, t, 250, &mut rng)?, 500);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`Som::train_ordered_from`].
    pub fn train_shuffled_from<R: rand::Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        start: u64,
        steps: u64,
        rng: &mut R,
    ) -> Result<u64> {
        self.check_data(data)?;
        let end = end_step("steps", start, steps)?;
        let sequence = shuffled_passes(data.n_samples(), start, end, rng);
        self.train_sequence(data, start, sequence)?;
        Ok(end)
    }

    /// Online steps t = start, start + 1, ... on the samples whose indices `indices` gives (the
    /// data checked, the indices in range, at most u64::MAX - start of them): exactly [`Som::step`] on each in turn. With the
    /// Euclidean distance each update is handed the next sample, so that on AVX-512 it is fused
    /// with that sample's winner search (one pass over the codebook instead of two, the same
    /// weights and winners).
    fn train_sequence(
        &mut self,
        data: &Dataset<'_, T>,
        start: u64,
        mut indices: impl Iterator<Item = usize>,
    ) -> Result<()> {
        let Some(first) = indices.next() else {
            return Ok(());
        };
        // The current sample in scratch slot `x`, the next in the other.
        let mut x = 0;
        self.scratch.samples.set_row(x, data.sample(first));
        let mut c = self.winner_of_loaded(x);
        for t in start.. {
            let Some(next) = indices.next() else {
                return self.update_loaded(x, c, t);
            };
            let y = 1 - x;
            self.scratch.samples.set_row(y, data.sample(next));
            if self.distance == Distance::Euclidean && {
                self.neighborhood_row(c, t);
                self.update_is_safe(x)
            } {
                let stride = self.weights.stride();
                let Scratch { h, samples, .. } = &self.scratch;
                let (xs, ys) = (samples.padded_row(x), samples.padded_row(y));
                c = kernels::update_then_nearest(self.weights.padded_mut(), stride, xs, h, ys);
            } else {
                self.update_loaded(x, c, t)?;
                c = self.winner_of_loaded(y);
            }
            x = y;
        }
        Ok(())
    }
}

/// The sample indices of steps `start..end` of shuffled online training over `n` samples:
/// passes that each visit every sample once, in a fresh Fisher-Yates order drawn from `rng`
/// when the pass begins.
pub(crate) fn shuffled_passes<R: rand::Rng + ?Sized>(
    n: usize,
    start: u64,
    end: u64,
    rng: &mut R,
) -> impl Iterator<Item = usize> + '_ {
    use rand::seq::SliceRandom;
    let mut order: Vec<usize> = (0..n).collect();
    let mut next = order.len();
    (start..end).map(move |_| {
        if next == order.len() {
            order.shuffle(rng);
            next = 0;
        }
        next += 1;
        order[next - 1]
    })
}

/// The step after a run of `steps` steps from `start`: `start + steps`, if it fits in `u64`
/// (`name` is the caller's count parameter, for the error).
pub(crate) fn end_step(name: &'static str, start: u64, steps: u64) -> Result<u64> {
    start.checked_add(steps).ok_or_else(|| {
        // The value is reported as f64: only its magnitude matters in the message.
        somrl_traits::InvalidParameter::new(name, steps as f64, "start + steps at most u64::MAX")
            .into()
    })
}
