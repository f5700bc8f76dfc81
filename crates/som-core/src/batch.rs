//! Kohonen's batch map, split into an accumulate step and a merge so that the data can be spread
//! over threads (the `parallel` feature) or machines, with a result that does not depend on the
//! split.
//!
//! One epoch: every sample x_i finds its winner c_i (for the Euclidean distance, through the
//! matrix product ||x||^2 - 2 x.w + ||w||^2 of all samples and units); each unit k sums the
//! samples it wins, S_k, and counts them, n_k (the Voronoi accumulation); then, once per epoch,
//! every unit moves to the neighbourhood-weighted mean
//!
//! m_j = sum_k h_kj(t) S_k / sum_k h_kj(t) n_k
//!
//! (a unit whose denominator is not positive keeps its weights; the learning rate inside h
//! cancels out, so a batch epoch depends only on the neighbourhood's shape and radius).
//!
//! Floating-point sums depend on the order of addition, so splitting the data differently would
//! change the last bits of S_k. The [`BatchAccumulator`] instead sums in 128-bit fixed point on a
//! per-dimension grid chosen from the largest magnitude in the data ([`FixedPointScale`]); integer
//! addition is exact and associative, so any split, merged in any order, gives the same bits. The
//! grid keeps 62 bits below the largest value of each dimension, more than an `f64` holds.

use crate::error::{Error, Result};
use crate::gemm_winners::{self, Block, GemmWinners, Scratch};
use crate::smoothing::{self, Smoothing};
use crate::summary::Summary;
use crate::{Dataset, Float, Neighborhood, Som};

/// The update's two buffers of units x (dim + counts) values, kept across a training's epochs,
/// so that no epoch depends on the allocator keeping freed memory mapped (one that hands it back
/// makes the next epoch fault every page in again; with glibc's defaults, `benches/compare/pair`
/// of 1,000-sample epochs measured 0% to 2% less time with the buffers kept).
#[derive(Default)]
pub(crate) struct Buffers {
    v: Vec<f64>,
    spare: Vec<f64>,
}

/// Samples whose winners are found before their sums are added (a buffer of this many unit
/// indices, whatever the data's size).
const WINNER_BLOCK: usize = 1 << 16;

/// Bits kept below the largest magnitude: values are scaled to below 2^62 before truncation.
const TOP_BIT: i32 = 62;
/// 2^63: scaled values must stay below it to convert to `i64`.
const I64_LIMIT: f64 = (1u64 << 63) as f64;
/// Shift bounds, so that 2^shift stays a finite `f64`.
const MAX_SHIFT: i32 = 1000;
const MIN_SHIFT: i32 = -1000;

/// The per-dimension fixed-point grid of a [`BatchAccumulator`].
///
/// Build it from all the data that will be accumulated ([`from_data`](Self::from_data)), or, when
/// the data is spread out, from each part and [`merge`](Self::merge) the parts' scales (the merge
/// takes the larger magnitude, so it is the same in any order); every accumulator that will be
/// merged must use the same scale.
///
/// ```
/// use som_core::{Dataset, FixedPointScale};
/// let a = FixedPointScale::from_data(&Dataset::new(&[1.0f32, -300.0], 2)?);
/// let b = FixedPointScale::from_data(&Dataset::new(&[5.0f32, 2.0], 2)?);
/// let all = FixedPointScale::from_data(&Dataset::new(&[1.0f32, -300.0, 5.0, 2.0], 2)?);
/// assert_eq!(a.merge(&b)?, all);
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawScale"))]
pub struct FixedPointScale {
    shifts: Vec<i32>,
}

/// A [`FixedPointScale`] as a file holds it, before its shifts are checked.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScale {
    shifts: Vec<i32>,
}

#[cfg(feature = "serde")]
impl TryFrom<RawScale> for FixedPointScale {
    type Error = Error;
    /// The shifts [`FixedPointScale::from_max_abs`] can produce: at least one, each within
    /// [-1000, 1000] (so that 2^shift is a finite, non-zero `f64`).
    fn try_from(raw: RawScale) -> Result<Self> {
        if raw.shifts.is_empty() {
            return Err(Error::ZeroDimension);
        }
        if let Some(s) = raw
            .shifts
            .iter()
            .find(|s| !(MIN_SHIFT..=MAX_SHIFT).contains(*s))
        {
            return Err(Error::InvalidParameter(
                somrl_traits::InvalidParameter::new(
                    "shifts",
                    f64::from(*s),
                    "shifts between -1000 and 1000, as FixedPointScale::from_max_abs makes",
                ),
            ));
        }
        Ok(Self { shifts: raw.shifts })
    }
}

impl FixedPointScale {
    /// The scale for `data`.
    pub fn from_data<T: Float>(data: &Dataset<'_, T>) -> Self {
        Self::from_summary(&Summary::of(data))
    }

    /// The scale for data with this summary.
    fn from_summary(summary: &Summary) -> Self {
        Self {
            shifts: summary.max_abs.iter().map(|m| shift_for(*m)).collect(),
        }
    }

    /// The scale for data whose largest magnitude in dimension d is `max_abs[d]` (finite, >= 0).
    ///
    /// # Errors
    ///
    /// [`Error::ZeroDimension`] for an empty slice, [`Error::NonFinite`] for a NaN or infinite
    /// magnitude, [`Error::InvalidParameter`] for a negative one.
    pub fn from_max_abs(max_abs: &[f64]) -> Result<Self> {
        if max_abs.is_empty() {
            return Err(Error::ZeroDimension);
        }
        somrl_traits::param::all_finite("max_abs", max_abs)?;
        if let Some(m) = max_abs.iter().find(|m| **m < 0.0) {
            return Err(Error::InvalidParameter(
                somrl_traits::InvalidParameter::new("max_abs", *m, "magnitudes >= 0"),
            ));
        }
        Ok(Self {
            shifts: max_abs.iter().map(|m| shift_for(*m)).collect(),
        })
    }

    /// The scale that fits the data of both `self` and `other`.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the two scales have different dimensions.
    pub fn merge(&self, other: &Self) -> Result<Self> {
        if self.shifts.len() != other.shifts.len() {
            return Err(Error::DimensionMismatch {
                expected: self.shifts.len(),
                found: other.shifts.len(),
            });
        }
        Ok(Self {
            shifts: self
                .shifts
                .iter()
                .zip(&other.shifts)
                .map(|(a, b)| *a.min(b))
                .collect(),
        })
    }

    /// The dimension.
    pub fn dim(&self) -> usize {
        self.shifts.len()
    }
}

/// The power of two that scales magnitudes up to `m` to below 2^62.
fn shift_for(m: f64) -> i32 {
    if m == 0.0 {
        return MAX_SHIFT;
    }
    // m < 2^e with e from the exponent bits (exact, unlike log2).
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i32;
    let e = biased.max(1) - 1023 + 1;
    (TOP_BIT - e).clamp(MIN_SHIFT, MAX_SHIFT)
}

/// The Voronoi sums and counts of one batch epoch, for some or all of the data.
///
/// ```
/// use som_core::{BatchAccumulator, Dataset, FixedPointScale, Gaussian, Lattice, Som};
/// use somrl_traits::Constant;
///
/// let flat: Vec<f64> = (0..200).map(|i| ((i * 37) % 101) as f64 / 10.0).collect();
/// let data = Dataset::new(&flat, 2)?;
/// let g = Gaussian::new(Constant::new(1.0)?, Constant::new(1.0)?);
/// let mut som = Som::new(Lattice::rectangular(3, 3)?, 2, g)?;
/// som.init_pca(&data)?;
///
/// // Accumulate two halves separately (on two machines, say), merge, apply once.
/// let scale = FixedPointScale::from_data(&data);
/// let mut a = BatchAccumulator::new(&som, scale.clone())?;
/// let mut b = BatchAccumulator::new(&som, scale)?;
/// let halves = data.split(2)?;
/// a.accumulate(&som, &halves[0])?;
/// b.accumulate(&som, &halves[1])?;
/// a.merge(&b)?;
/// let mut split = som.clone();
/// split.apply_batch(&a, 0)?;
///
/// // The same epoch on the whole data set gives the same bits.
/// som.batch_epoch(&data, 0)?;
/// assert_eq!(som.weights_flat(), split.weights_flat());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BatchAccumulator {
    pub(crate) units: usize,
    pub(crate) dim: usize,
    scale: FixedPointScale,
    pub(crate) multipliers: Vec<f64>,
    pub(crate) sums: Vec<i128>,
    pub(crate) counts: Vec<u64>,
    /// Empty, or (once samples with missing components have been accumulated, see
    /// [`BatchAccumulator::accumulate_masked`]) units x dim counts: how many of the samples
    /// each unit won have each component present.
    pub(crate) component_counts: Vec<u64>,
}

impl BatchAccumulator {
    /// An empty accumulator for `som`'s units and dimension, on `scale`'s grid.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the scale's dimension is not the map's.
    pub fn new<T: Float, N>(som: &Som<T, N>, scale: FixedPointScale) -> Result<Self> {
        if scale.dim() != som.dim() {
            return Err(Error::DimensionMismatch {
                expected: som.dim(),
                found: scale.dim(),
            });
        }
        let multipliers = scale.shifts.iter().map(|s| 2f64.powi(*s)).collect();
        Ok(Self {
            units: som.n_units(),
            dim: som.dim(),
            scale,
            multipliers,
            sums: vec![0; som.n_units() * som.dim()],
            counts: vec![0; som.n_units()],
            component_counts: Vec::new(),
        })
    }

    /// Empties the sums and counts, keeping the shape and scale.
    pub fn clear(&mut self) {
        self.sums.fill(0);
        self.counts.fill(0);
        self.component_counts.clear();
    }

    /// For each unit and component (units x dim values), how many of the samples the unit won
    /// have that component present; `None` until a sample with missing components has been
    /// accumulated (every component of every sample is present: [`counts`](Self::counts)
    /// says it all).
    pub fn component_counts(&self) -> Option<&[u64]> {
        (!self.component_counts.is_empty()).then_some(&self.component_counts[..])
    }

    /// The component counts, made explicit (each unit's count for every component) if none
    /// were kept.
    pub(crate) fn expanded_component_counts(&self) -> Vec<u64> {
        if self.component_counts.is_empty() {
            self.counts
                .iter()
                .flat_map(|c| std::iter::repeat_n(*c, self.dim))
                .collect()
        } else {
            self.component_counts.clone()
        }
    }

    /// How many samples each unit won.
    pub fn counts(&self) -> &[u64] {
        &self.counts
    }

    /// The number of samples accumulated.
    pub fn n_samples(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// The sum of the samples `unit` won, S_unit (zeros for a unit that won none), or `None`
    /// beyond the lattice.
    pub fn unit_sum(&self, unit: usize) -> Option<Vec<f64>> {
        (unit < self.units).then(|| {
            let s = &self.sums[unit * self.dim..(unit + 1) * self.dim];
            s.iter()
                .zip(&self.multipliers)
                .map(|(v, m)| *v as f64 / m)
                .collect()
        })
    }

    /// The scale.
    pub fn scale(&self) -> &FixedPointScale {
        &self.scale
    }

    pub(crate) fn check_som<T: Float, N>(&self, som: &Som<T, N>) -> Result<()> {
        if som.n_units() != self.units {
            return Err(Error::AccumulatorMismatch(
                "the map has a different number of units than the accumulator",
            ));
        }
        if som.dim() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: som.dim(),
            });
        }
        Ok(())
    }

    /// Adds every sample of `data` to the sum and count of its winner in `som`: the unit
    /// [`Som::best_matching_unit`] gives it, ties to the lowest index, at any offset of the
    /// data from zero. For the Euclidean distance the winners come from one matrix product per
    /// block of samples, on data and codebook centred on the data's mean; the product's
    /// rounding error is bounded, and every unit whose score lies within that bound of the best
    /// is rechecked with the direct distance.
    ///
    /// # Errors
    ///
    /// [`Error::AccumulatorMismatch`] or [`Error::DimensionMismatch`] if `som` or `data` does
    /// not match the accumulator's shape, [`Error::OutOfScale`] for a value beyond the scale's
    /// range, [`Error::AccumulatorMismatch`] if a sum or count would overflow (nothing added).
    pub fn accumulate<T: Float, N: Sync>(
        &mut self,
        som: &Som<T, N>,
        data: &Dataset<'_, T>,
    ) -> Result<()> {
        self.check_som(som)?;
        som.check_data(data)?;
        let summary = Summary::of(data);
        self.check_range_of(data, &summary.max_abs)?;
        // SAFETY: `check_range_of` has just accepted this data for this accumulator's scale.
        unsafe { self.accumulate_in_range(som, data, &summary.mean, &mut Scratch::default()) }
    }

    /// [`accumulate`](Self::accumulate) once its checks have passed for this map's shape, this
    /// data and this scale (the conversions below rely on `check_range`), with the
    /// data's mean, and `scratch` for the winners (kept by a training across its epochs).
    ///
    /// # Safety
    /// Every value of `data` lies in this accumulator's range (`check_range` accepts `data`,
    /// or the scale was made from `data`): the sums' conversions rely on it.
    unsafe fn accumulate_in_range<T: Float, N: Sync>(
        &mut self,
        som: &Som<T, N>,
        data: &Dataset<'_, T>,
        mean: &[f64],
        scratch: &mut Scratch<T>,
    ) -> Result<()> {
        let empty = self.counts.iter().all(|c| *c == 0)
            && self.sums.iter().all(|s| *s == 0)
            && self.component_counts.is_empty();
        if empty {
            // SAFETY: this function's contract, and the accumulator is empty.
            unsafe { self.accumulate_cleared(som, data, mean, scratch) };
            return Ok(());
        }
        // Into a fresh accumulator, then merged: the checks of `merge` keep a crafted or full
        // accumulator from overflowing (nothing added).
        let mut fresh = self.clone();
        fresh.clear();
        // SAFETY: as above; `fresh` is empty and has the same scale.
        unsafe { fresh.accumulate_cleared(som, data, mean, scratch) };
        self.merge(&fresh)
    }

    /// [`accumulate_in_range`](Self::accumulate_in_range) into an accumulator just made or
    /// cleared, so without the scan of every sum that shows it empty (a serial pass over a 20 x
    /// 20 map's 40,000 sums of 100-d data in every epoch of a training).
    ///
    /// # Safety
    /// As `accumulate_in_range`, and the accumulator is empty (new or just cleared): the sums'
    /// freedom from overflow relies on it.
    unsafe fn accumulate_cleared<T: Float, N: Sync>(
        &mut self,
        som: &Som<T, N>,
        data: &Dataset<'_, T>,
        mean: &[f64],
        scratch: &mut Scratch<T>,
    ) {
        debug_assert!(self.counts.iter().all(|c| *c == 0) && self.component_counts.is_empty());
        debug_assert!(self.sums.iter().all(|s| *s == 0));
        let codebook = Codebook::new(som, mean);
        // SAFETY: this function's contract.
        unsafe { self.add_winners_sums(&codebook, data.as_flat(), scratch) };
    }

    /// Adds the samples of `flat` (range-checked) to the sums and counts of their winners, in
    /// blocks of [`WINNER_BLOCK`] samples: first the block's winners, in one contiguous piece
    /// per thread, then the sums, each thread taking a contiguous range of units (so that no
    /// thread needs sums of its own: a batch epoch's memory is the data, the map, the
    /// accumulator and one block of scores per thread). Integer sums, each unit's in sample
    /// order: the same bits for any number of threads.
    ///
    /// No overflow on an accumulator that was empty: fewer than 2^64 samples of magnitude
    /// below 2^63 on the grid sum to below 2^127.
    ///
    /// # Safety
    /// As [`add_scaled`], for every sample of `flat`.
    unsafe fn add_winners_sums<T: Float, N: Sync>(
        &mut self,
        codebook: &Codebook<'_, T, N>,
        flat: &[T],
        scratch: &mut Scratch<T>,
    ) {
        let dim = self.dim;
        let n = flat.len() / dim;
        let Scratch {
            pieces: blocks,
            winners,
        } = scratch;
        winners.resize(n.min(WINNER_BLOCK), 0);
        for block in flat.chunks(WINNER_BLOCK * dim) {
            let m = block.len() / dim;
            let winners = &mut winners[..m];
            let per_range = self.units.div_ceil(pieces(m).min(self.units)).max(1);
            let mult = &self.multipliers;
            gemm_winners::in_pieces(winners, block, dim, blocks, |chunk, scratch, found| {
                codebook.winners(chunk, scratch, found)
            });
            let winners = &*winners;
            let add = |(r, (sums, counts)): (usize, (&mut [i128], &mut [u64]))| {
                let first = r * per_range;
                for (x, &c) in block.chunks_exact(dim).zip(winners) {
                    if let Some(k) = c.checked_sub(first).filter(|k| *k < counts.len()) {
                        // SAFETY: this function's contract, for sample x.
                        unsafe { add_scaled(&mut sums[k * dim..(k + 1) * dim], x, mult) };
                        counts[k] += 1;
                    }
                }
            };
            #[cfg(feature = "parallel")]
            {
                use rayon::prelude::*;
                self.sums
                    .par_chunks_mut(per_range * dim)
                    .zip(self.counts.par_chunks_mut(per_range))
                    .enumerate()
                    .for_each(add);
            }
            #[cfg(not(feature = "parallel"))]
            self.sums
                .chunks_mut(per_range * dim)
                .zip(self.counts.chunks_mut(per_range))
                .enumerate()
                .for_each(add);
        }
    }

    /// Checks, once per call, that every value of `data` fits the fixed-point grid, so that the
    /// conversions in the accumulation loop cannot overflow.
    pub(crate) fn check_range<T: Float>(&self, data: &Dataset<'_, T>) -> Result<()> {
        self.check_range_of(data, &Summary::of(data).max_abs)
    }

    /// [`check_range`](Self::check_range) with `data`'s per-dimension largest magnitudes
    /// already known.
    fn check_range_of<T: Float>(&self, data: &Dataset<'_, T>, max_abs: &[f64]) -> Result<()> {
        for (dim, (m, mult)) in max_abs.iter().zip(&self.multipliers).enumerate() {
            if m * mult >= I64_LIMIT {
                let value = data
                    .samples()
                    .map(|x| x[dim].as_f64())
                    .find(|v| v.abs() == *m)
                    .unwrap_or(*m);
                return Err(Error::OutOfScale {
                    value,
                    dim,
                    limit: I64_LIMIT / mult,
                });
            }
        }
        Ok(())
    }

    /// Adds `other`'s sums and counts to these (same shape and scale).
    ///
    /// # Errors
    ///
    /// [`Error::AccumulatorMismatch`] for a different shape or scale, or if a sum or the total
    /// count would overflow (nothing added).
    pub fn merge(&mut self, other: &BatchAccumulator) -> Result<()> {
        if self.units != other.units || self.dim != other.dim {
            return Err(Error::AccumulatorMismatch(
                "the accumulators are for maps of different shapes",
            ));
        }
        if self.scale != other.scale {
            return Err(Error::AccumulatorMismatch(
                "the accumulators use different fixed-point scales: build both from one merged scale",
            ));
        }
        if self.component_counts.is_empty() && other.component_counts.is_empty() {
            return add_exactly(&mut self.sums, &mut self.counts, &other.sums, &other.counts);
        }
        let mut components = self.expanded_component_counts();
        add_exactly(&mut self.sums, &mut self.counts, &other.sums, &other.counts)?;
        // No overflow: each component count is at most its unit's count, which fits.
        for (a, b) in components.iter_mut().zip(other.expanded_component_counts()) {
            *a += b;
        }
        self.component_counts = components;
        Ok(())
    }

    /// The fixed-point sums themselves, unit after unit (units x dim values): dimension d of
    /// unit j's sum times 2^shift_d, exactly, as integers. With [`counts`](Self::counts) they
    /// are the whole state to ship to another process; element-wise integer sums of them over
    /// any number of processes, in any order, are the sums of the whole data set, and
    /// [`from_raw_parts`](Self::from_raw_parts) takes them back. docs/scaling.md and
    /// `examples/mpi_batch` do so with MPI's allreduce.
    pub fn raw_sums(&self) -> &[i128] {
        &self.sums
    }

    /// An accumulator for `som`'s shape on `scale`'s grid holding the given raw sums (units x
    /// dim values, as [`raw_sums`](Self::raw_sums) gives them) and counts (one per unit).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the scale's dimension is not the map's,
    /// [`Error::AccumulatorMismatch`] for the wrong number of sums or counts, or counts whose
    /// total exceeds 2^64 - 1.
    ///
    /// ```
    /// use som_core::{BatchAccumulator, Dataset, FixedPointScale, Gaussian, Lattice, Som};
    /// use somrl_traits::Constant;
    ///
    /// let flat = [0.0f64, 0.5, 1.0, 0.25];
    /// let data = Dataset::new(&flat, 2)?;
    /// let g = Gaussian::new(Constant::new(1.0)?, Constant::new(1.0)?);
    /// let som = Som::new(Lattice::rectangular(1, 2)?, 2, g)?;
    /// let scale = FixedPointScale::from_data(&data);
    /// let mut acc = BatchAccumulator::new(&som, scale.clone())?;
    /// acc.accumulate(&som, &data)?;
    /// let copy = BatchAccumulator::from_raw_parts(
    ///     &som, scale, acc.raw_sums().to_vec(), acc.counts().to_vec())?;
    /// assert_eq!(copy, acc);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    pub fn from_raw_parts<T: Float, N>(
        som: &Som<T, N>,
        scale: FixedPointScale,
        sums: Vec<i128>,
        counts: Vec<u64>,
    ) -> Result<Self> {
        let mut acc = Self::new(som, scale)?;
        if sums.len() != acc.sums.len() || counts.len() != acc.counts.len() {
            return Err(Error::AccumulatorMismatch(
                "raw parts must hold units x dim sums and one count per unit of the map",
            ));
        }
        if counts
            .iter()
            .try_fold(0u64, |t, c| t.checked_add(*c))
            .is_none()
        {
            return Err(Error::AccumulatorMismatch(
                "the counts add up to more than 2^64 - 1 samples",
            ));
        }
        acc.sums = sums;
        acc.counts = counts;
        Ok(acc)
    }
}

/// How many contiguous pieces to accumulate `n` samples in: one per rayon thread (feature
/// `parallel`), at most one per block of samples; integer sums make the result the same for any
/// number of pieces, and few pieces keep the merging cheap.
pub(crate) fn pieces(n: usize) -> usize {
    #[cfg(feature = "parallel")]
    return rayon::current_num_threads().clamp(1, n.div_ceil(gemm_winners::CHUNK));
    #[cfg(not(feature = "parallel"))]
    {
        let _ = n;
        1
    }
}

/// sums += x scaled to the fixed-point grid (`mult`: 2^shift per dimension).
///
/// # Safety
/// The accumulator's `check_range` has accepted the sample (every |x_d mult_d| < 2^63, x
/// finite), or the scale was made from data that holds it: the truncation to 64 bits is
/// undefined otherwise.
#[inline(always)]
pub(crate) unsafe fn add_scaled<T: Float>(sums: &mut [i128], x: &[T], mult: &[f64]) {
    // SAFETY: the caller's contract, which is the kernel's.
    unsafe { crate::kernels::add_scaled(sums, x, mult) }
}

/// `v as f64` (rounded to nearest, ties to even), through the hardware's 64-bit conversion:
/// the software 128-bit conversion was an eighth of a 1,000-sample epoch of a 20 x 20 map,
/// whose sums lie beyond 2^63 (the data's scale puts each value near 2^62); the profile and its
/// command are in docs/benchmarks.md ("What changed in som-core, session 8").
#[inline]
pub(crate) fn i128_to_f64(v: i128) -> f64 {
    if let Ok(small) = i64::try_from(v) {
        return small as f64;
    }
    // |v| >= 2^63: its top 62 bits, with a sticky bit (or-ed into the last) for any below them,
    // rounded by the 64-bit conversion, then scaled by 2^s exactly. Rounding to 53 bits drops
    // the last 9 of the 62; the sticky bit lies below the first dropped one, so it tells a tie
    // from more than a tie just as the bits it stands for would: correctly rounded.
    let m = v.unsigned_abs();
    let s = 128 - m.leading_zeros() - 62;
    let sticky = u128::from(m & ((1u128 << s) - 1) != 0);
    let top = ((m >> s) | sticky) as u64 as i64 as f64;
    let f = top * f64::from_bits(u64::from(1023 + s) << 52);
    if v < 0 { -f } else { f }
}

/// sums += more_sums and counts += more_counts, element by element, or an error (and no change)
/// if a sum or count would overflow.
pub(crate) fn add_exactly(
    sums: &mut [i128],
    counts: &mut [u64],
    more_sums: &[i128],
    more_counts: &[u64],
) -> Result<()> {
    // The total count too must fit, so that `n_samples` cannot overflow.
    let total = counts
        .iter()
        .chain(more_counts)
        .try_fold(0u64, |t, c| t.checked_add(*c));
    let overflow = total.is_none()
        || sums
            .iter()
            .zip(more_sums)
            .any(|(a, b)| a.checked_add(*b).is_none());
    if overflow {
        return Err(Error::AccumulatorMismatch(
            "the merged sums or counts would overflow their 128-bit or 64-bit integers",
        ));
    }
    for (a, b) in sums.iter_mut().zip(more_sums) {
        *a += b;
    }
    for (a, b) in counts.iter_mut().zip(more_counts) {
        *a += b;
    }
    Ok(())
}

/// What finding winners needs of a map: for the Euclidean distance, the exact GEMM filter
/// ([`GemmWinners`]) built once per accumulation.
struct Codebook<'a, T: Float, N> {
    som: &'a Som<T, N>,
    euclidean: Option<GemmWinners<'a, T>>,
}

impl<'a, T: Float, N> Codebook<'a, T, N> {
    /// The codebook of `som`, centred (for the Euclidean filter) on `mean`, the data's mean
    /// (any centre gives the exact winners; the mean keeps the rechecks rare).
    fn new(som: &'a Som<T, N>, mean: &[f64]) -> Self {
        let euclidean = (som.distance() == crate::Distance::Euclidean).then(|| {
            let book = &som.weights;
            GemmWinners::new(
                book.rows().collect(),
                book.padded(),
                book.stride(),
                som.dim(),
                mean,
            )
        });
        Self { som, euclidean }
    }

    /// The winner of each sample of `chunk` (at most CHUNK samples) into `out`: the units
    /// [`Som::best_matching_unit`] gives, ties to the lower index.
    fn winners(&self, chunk: &[T], block: &mut Block<T>, out: &mut Vec<usize>) {
        match &self.euclidean {
            Some(filter) => filter.winners(chunk, block, out),
            None => {
                out.clear();
                out.extend(
                    chunk
                        .chunks_exact(self.som.dim())
                        .map(|x| self.som.winner_unchecked(x)),
                );
            }
        }
    }
}

impl<T: Float, N: Neighborhood + Sync> Som<T, N> {
    /// Moves every unit to the neighbourhood-weighted mean of the accumulated sums, with the
    /// neighbourhood at step `step` (one batch epoch's update).
    ///
    /// Batch training has no learning rate: unit j goes to sum_k h_kj S_k / sum_k h_kj n_k, so
    /// a factor common to every h, such as the learning rate alpha(t) of a [`Gaussian`] or
    /// [`Linear`](crate::Linear) neighbourhood, cancels and only the neighbourhood's shape and
    /// radius count (exactly for a Gaussian on a rectangular lattice, whose alpha is left out
    /// of the sums; to rounding otherwise, for a Gaussian's alpha of any magnitude, subnormal
    /// too). A unit whose weighted count is 0 (every h 0, as with a learning rate of 0) keeps
    /// its weights. A Gaussian's unit so far from every unit that won something (about 37
    /// sigma) that its weighted count lies below 2^-960, where h has few bits, gets its sums
    /// again with every h divided by that of its nearest winner (hits x dim more for each).
    ///
    /// The neighbourhood sums cost units x (rows + cols) x dim multiply-adds for a Gaussian on
    /// a rectangular lattice (they factorize along the axes) and units x (units that won
    /// something) x dim otherwise, spread over the threads with the `parallel` feature. Memory:
    /// two buffers of units x (dim + 1) `f64`s (units x 2 dim once the accumulator keeps
    /// per-component counts, as a masked one does), and in the second case the table of h for
    /// every unit and every unit that won something, 8 bytes each (800 MB on a 100 x 100
    /// hexagonal map whose every unit won; 1.3 MB on a 20 x 20 one).
    ///
    /// [`Gaussian`]: crate::Gaussian
    ///
    /// # Errors
    ///
    /// [`Error::AccumulatorMismatch`] or [`Error::DimensionMismatch`] if the accumulator is
    /// for another shape, [`Error::NonFiniteUpdate`] (the map unchanged) if a new weight would
    /// not be finite in `T` (crafted sums, or a neighbourhood's h),
    /// [`Error::NeighborhoodTableTooLarge`] (the map unchanged) if the pairwise table above
    /// cannot be allocated.
    pub fn apply_batch(&mut self, acc: &BatchAccumulator, step: u64) -> Result<()> {
        self.apply_batch_in(acc, step, &mut Buffers::default())
    }

    /// [`apply_batch`](Self::apply_batch) with the buffers of the last epoch.
    pub(crate) fn apply_batch_in(
        &mut self,
        acc: &BatchAccumulator,
        step: u64,
        buffers: &mut Buffers,
    ) -> Result<()> {
        acc.check_som(self)?;
        let (units, dim) = (self.n_units(), self.dim);
        let hit: Vec<usize> = (0..units).filter(|k| acc.counts[*k] > 0).collect();
        if hit.is_empty() {
            return Ok(());
        }
        // V: one row per unit, its sum S_k in f64, then its count n_k, or its per-component
        // counts when samples with missing components were accumulated (each component
        // averages the samples that have it; with every component present both give the same
        // bits). Rows of units that won nothing stay 0. Dimension d of S_k is its grid integer
        // times 2^-e_d, with e_d such that every unit's lies below 1 in magnitude, not in data
        // units (the integer over 2^shift_d): n samples near the float type's largest value sum
        // beyond it, their mean does not. The mean comes back as (sum h S' / sum h n) 2^e_d /
        // 2^shift_d; powers of two commute with rounding, so the bits are those of data units
        // wherever those neither overflow nor underflow.
        let masked = !acc.component_counts.is_empty();
        let per_unit = if masked { dim } else { 1 };
        let width = dim + per_unit;
        // Where component k's count is in a row's counts (a branch, not `k % per_unit`: an
        // integer division for every weight was a sixth of the update's time in the profile of
        // docs/benchmarks.md, "What changed in som-core, session 8").
        let count_of = |k: usize| if masked { k } else { 0 };
        // Each dimension's largest |S_k| (row by row: the sums are stored by unit), found among
        // the integers and converted once: the conversion rounds monotonically and symmetrically
        // about 0, so that is the largest converted magnitude (a conversion of every sum, 40,000
        // for a 20 x 20 map of 100-d data, was serial work in every epoch).
        let mut most = vec![0u128; dim];
        for k in &hit {
            for (m, s) in most.iter_mut().zip(&acc.sums[k * dim..(k + 1) * dim]) {
                *m = (*m).max(s.unsigned_abs());
            }
        }
        let top: Vec<f64> = most.iter().map(|m| *m as f64).collect();
        let up: Vec<f64> = top
            .iter()
            .map(|&top| {
                // top < 2^e (top is 0 or at least 1, a normal value: exact, unlike log2).
                let e = if top == 0.0 {
                    0
                } else {
                    ((top.to_bits() >> 52) & 0x7ff) as i32 - 1022
                };
                2f64.powi(e)
            })
            .collect();
        let v_row = |k: usize, row: &mut [f64]| {
            let (s, n) = row.split_at_mut(dim);
            let src = &acc.sums[k * dim..(k + 1) * dim];
            for ((o, x), u) in s.iter_mut().zip(src).zip(&up) {
                *o = i128_to_f64(*x) / u;
            }
            if masked {
                let counts = &acc.component_counts[k * dim..(k + 1) * dim];
                n.iter_mut().zip(counts).for_each(|(o, c)| *o = *c as f64);
            } else {
                n[0] = acc.counts[k] as f64;
            }
        };
        let mut v = smoothing::zeroed(&mut buffers.v, units * width);
        smoothing::for_each_line(&mut v, width, |k, row| {
            if acc.counts[k] > 0 {
                v_row(k, row);
            }
        });
        let smoothing = Smoothing::new(&self.lattice, &self.neighborhood, step, &hit)?;
        // A factor common to every h (a learning rate) cancels; if it is not positive, every
        // weighted count is 0 or less and no unit moves.
        let factor = smoothing.common_factor();
        if factor.is_nan() || factor <= 0.0 {
            buffers.v = v;
            return Ok(());
        }
        let mut out = smoothing.apply(v, width, &hit, &mut buffers.spare);
        smoothing::refine_far_units(
            (&self.lattice, &self.neighborhood, step),
            &hit,
            (&mut out, width, dim),
            v_row,
        );
        // The new weights, checked before any is written: sums given through
        // `from_raw_parts`, or a neighbourhood's h, can make a mean overflow the float type.
        // Row by row over the threads; the error is that of the first failing unit in unit
        // order, whatever the thread count.
        smoothing::try_each_line(&mut out, width, |j, row| {
            let (num, den) = row.split_at_mut(dim);
            for (k, x) in num.iter_mut().enumerate() {
                let d = den[count_of(k)];
                if d > 0.0 {
                    let w = T::of(*x / d * up[k] / acc.multipliers[k]);
                    if !w.is_finite_value() {
                        return Err(Error::NonFiniteUpdate {
                            unit: j,
                            index: k,
                            value: w.as_f64(),
                        });
                    }
                    *x = w.as_f64();
                }
            }
            Ok(())
        })?;
        let stride = self.weights.stride();
        let weights = self.weights.padded_mut();
        smoothing::for_each_line(weights, stride, |j, w| {
            let (num, den) = out[j * width..(j + 1) * width].split_at(dim);
            for (k, (wk, x)) in w[..dim].iter_mut().zip(num).enumerate() {
                if den[count_of(k)] > 0.0 {
                    *wk = T::of(*x);
                }
            }
        });
        buffers.v = out;
        self.refresh_weight_bound();
        Ok(())
    }

    /// One batch epoch over `data` at step `step`: accumulate, then [`apply_batch`](Self::apply_batch)
    /// (which ignores the neighbourhood's learning rate).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's, and those of
    /// [`apply_batch`](Self::apply_batch).
    pub fn batch_epoch(&mut self, data: &Dataset<'_, T>, step: u64) -> Result<()> {
        self.check_data(data)?;
        // One pass over the data for the scale and the centre; a scale made from the data
        // holds it (every value below 2^62 on its grid), so no range check is needed.
        let summary = Summary::of(data);
        let mut acc = BatchAccumulator::new(self, FixedPointScale::from_summary(&summary))?;
        // SAFETY: the scale was made from this data's summary, so it holds every value.
        unsafe { acc.accumulate_cleared(self, data, &summary.mean, &mut Scratch::default()) };
        self.apply_batch(&acc, step)
    }

    /// Kohonen's batch map for `epochs` epochs; epoch e uses the neighbourhood at step e, for
    /// e = 0 to `epochs - 1`. To continue training, use
    /// [`train_batch_from`](Self::train_batch_from).
    ///
    /// The neighbourhood's learning rate plays no part (see [`apply_batch`](Self::apply_batch)):
    /// every unit moves to the neighbourhood-weighted mean of the samples.
    ///
    /// # Errors
    ///
    /// As [`batch_epoch`](Self::batch_epoch); the epochs before a failing one stay applied.
    pub fn train_batch(&mut self, data: &Dataset<'_, T>, epochs: u64) -> Result<()> {
        self.train_batch_from(data, 0, epochs).map(drop)
    }

    /// [`train_batch`](Self::train_batch) continued: epochs e = `start` to
    /// `start + epochs - 1`, each with the neighbourhood at step e. Returns the next epoch,
    /// `start + epochs`; training in chunks gives exactly the weights of one run.
    ///
    /// ```
    /// use som_core::{Dataset, Gaussian, Lattice, Som};
    /// use somrl_traits::{LinearDecay, Constant};
    ///
    /// let rows: Vec<[f64; 2]> = (0..60).map(|i| [(i % 6) as f64, (i / 6) as f64]).collect();
    /// let data = Dataset::from_rows(&rows)?;
    /// let g = Gaussian::new(Constant::new(1.0)?, LinearDecay::new(2.0, 0.5, 20)?);
    /// let mut som = Som::<f64, _>::new(Lattice::rectangular(4, 4)?, 2, g)?;
    /// som.init_pca(&data)?;
    /// let mut once = som.clone();
    /// let e = som.train_batch_from(&data, 0, 10)?; // epochs 0 to 9
    /// println!("quantization error after 10 epochs: {:.3}", som.quantization_error(&data)?);
    /// assert_eq!(som.train_batch_from(&data, e, 10)?, 20); // epochs 10 to 19
    /// once.train_batch(&data, 20)?;
    /// assert_eq!(once.weights_flat(), som.weights_flat());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`train_batch`](Self::train_batch), and [`Error::InvalidParameter`] naming `epochs`
    /// when `start + epochs` overflows `u64` (nothing trained).
    pub fn train_batch_from(
        &mut self,
        data: &Dataset<'_, T>,
        start: u64,
        epochs: u64,
    ) -> Result<u64> {
        self.check_data(data)?;
        let end = crate::som::end_step("epochs", start, epochs)?;
        // Once: the scale, and the centre, are the same in every epoch; a scale made from the
        // data holds it, so no range check is needed.
        let summary = Summary::of(data);
        let mut acc = BatchAccumulator::new(self, FixedPointScale::from_summary(&summary))?;
        let (mut scratch, mut buffers) = (Scratch::default(), Buffers::default());
        for e in start..end {
            acc.clear();
            // SAFETY: the scale was made from this data's summary, so it holds every value.
            unsafe { acc.accumulate_cleared(self, data, &summary.mean, &mut scratch) };
            self.apply_batch_in(&acc, e, &mut buffers)?;
        }
        Ok(end)
    }
}

#[cfg(test)]
mod tests {
    use super::i128_to_f64;

    /// The fast conversion against Rust's own `as f64` (round to nearest, ties to even) on
    /// every magnitude, ties and the values next to them, and random bit patterns.
    #[test]
    fn the_fast_128_bit_conversion_rounds_as_the_cast_does() {
        let mut values = vec![0i128, 1, -1, i128::MAX, i128::MIN, i128::MIN + 1];
        for bits in 60..127u32 {
            let p = 1i128 << bits;
            // Above 2^53 a tie is half a step (2^(bits - 53)) past a representable value.
            let half = if bits > 53 { 1i128 << (bits - 53) } else { 1 };
            for base in [p, p + (p >> 1), p + 3 * half * 2] {
                for d in [
                    -half - 1,
                    -half,
                    -half + 1,
                    -1,
                    0,
                    1,
                    half - 1,
                    half,
                    half + 1,
                ] {
                    values.push(base + d);
                    values.push(-(base + d));
                }
            }
        }
        let mut x = 0x9e37_79b9_7f4a_7c15_f39c_c060_5ced_c834u128;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Every magnitude: shift the random pattern right by 0 to 127 places.
            values.push((x as i128) >> (x % 128));
        }
        for v in values {
            assert_eq!(i128_to_f64(v).to_bits(), (v as f64).to_bits(), "{v}");
            // The update's largest magnitude per dimension relies on this too.
            let magnitude = v.unsigned_abs() as f64;
            assert_eq!(magnitude.to_bits(), i128_to_f64(v).abs().to_bits(), "|{v}|");
        }
    }
}
