//! Missing values, explicit: samples and data sets that carry which components are present.
//! The conventions (kohonen's) are on [`MaskedSample`].

mod batch;

use crate::error::{Error, Result};
use crate::{Dataset, Distance, Float, Neighborhood, Som, kernels};
use std::borrow::Cow;

/// `max_missing_fraction` checked: finite, in [0, 1).
fn check_fraction(f: f64) -> Result<f64> {
    if (0.0..1.0).contains(&f) {
        Ok(f)
    } else {
        Err(somrl_traits::InvalidParameter::new(
            "max_missing_fraction",
            f,
            "a fraction in [0, 1) (kohonen's maxNA.fraction)",
        )
        .into())
    }
}

/// Checks one sample: a flag per value, every present value finite, at least one component,
/// at most a fraction `max` missing; returns how many are missing. `sample` and `offset` (of
/// the sample's first value in its data set) name it in the errors.
fn check_masked<T: Float>(
    values: &[T],
    present: &[bool],
    max: f64,
    sample: usize,
    offset: usize,
) -> Result<usize> {
    if present.len() != values.len() {
        return Err(Error::MaskShape {
            values: values.len(),
            mask: present.len(),
        });
    }
    if values.is_empty() {
        return Err(Error::ZeroDimension);
    }
    let mut missing = 0;
    for (k, (v, p)) in values.iter().zip(present).enumerate() {
        if !*p {
            missing += 1;
        } else if !v.is_finite_value() {
            let what = if offset == 0 && sample == 0 {
                "sample"
            } else {
                "data"
            };
            return Err(somrl_traits::NonFinite::at(what, offset + k, v.as_f64()).into());
        }
    }
    if missing as f64 > max * values.len() as f64 {
        return Err(Error::TooManyMissing {
            sample,
            missing,
            dim: values.len(),
            max_fraction: max,
        });
    }
    Ok(missing)
}

/// Presence flags of `values` in which NaN marks a missing component (an infinity stays, and
/// is refused as non-finite by the check).
fn presence_of_nan<T: Float>(values: &[T]) -> Vec<bool> {
    values.iter().map(|v| !v.as_f64().is_nan()).collect()
}

/// One sample with missing components, and the conventions of every masked method.
///
/// A NaN stays an error everywhere a plain sample or [`Dataset`] is taken. A sonar that hears
/// no echo or a dead sensor is declared missing by building a [`MaskedSample`] or a
/// [`MaskedDataset`], either from values and a mask of presence or from values in which NaN
/// (and only NaN: an infinity is still an error) marks a missing component. Then, following
/// the R package kohonen (3.0, `supersom` with `maxNA.fraction`):
///
/// - the winner is the unit nearest over the present components only. The distance is
///   rescaled by the fraction present, as kohonen's `EuclideanDistanceNaN` does: with n
///   components of which p are present, d(x, w) = sqrt( (n / p) sum_{k present} (x_k - w_k)^2 )
///   (Manhattan: (n / p) sum_{k present} |x_k - w_k|; Chebyshev and cosine, which kohonen
///   lacks, over the present components without rescaling: a maximum and an angle do not grow
///   with the number of terms). The factor n / p is the same for every unit, so the winner is
///   the unit of least unscaled sum (ties to the lowest index), found without the factor's
///   rounding;
/// - online and batch training move only the present components: eq. 2 on them, and in a
///   batch epoch each component of a unit goes to the neighbourhood-weighted mean of the
///   samples that have it (the accumulator counts samples per unit and component);
/// - a sample with more than a fraction `max_missing_fraction` of its components missing is
///   refused with [`Error::TooManyMissing`] when the sample or data set is built (kohonen
///   removes such rows, with the same rule: missing / n > maxNA.fraction). The fraction is in
///   [0, 1), so every accepted sample has a present component;
/// - [`Som::impute`] fills the missing components from the winner's weights.
///
/// A sample with no missing component takes the plain path and gives its bits exactly.
///
/// This type: one sample and which of its components are present.
///
/// The values of missing components are never used (they may be anything, NaN included);
/// present ones must be finite.
///
/// ```
/// use som_core::MaskedSample;
///
/// // A sonar reading with its third beam silent, as a NaN...
/// let reading = [0.4f64, 1.2, f64::NAN, 0.8];
/// let x = MaskedSample::from_nan(&reading, 0.5)?;
/// assert_eq!((x.dim(), x.n_missing()), (4, 1));
/// // ...or with an explicit mask.
/// let y = MaskedSample::new(&[0.4, 1.2, 0.0, 0.8], &[true, true, false, true], 0.5)?;
/// assert_eq!(y.present(), x.present());
/// // NaN without a mask is an error, as everywhere.
/// assert!(som_core::Dataset::new(&reading, 4).is_err());
/// // More than half missing is refused.
/// assert!(MaskedSample::from_nan(&[f64::NAN, f64::NAN, f64::NAN, 1.0], 0.5).is_err());
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MaskedSample<'a, T> {
    values: &'a [T],
    present: Cow<'a, [bool]>,
    missing: usize,
}

impl<'a, T: Float> MaskedSample<'a, T> {
    /// `values` with `present[k]` telling whether component k is present.
    ///
    /// # Errors
    ///
    /// [`Error::MaskShape`] if the lengths differ, [`Error::ZeroDimension`] for no values,
    /// [`Error::NonFinite`] for a present NaN or infinity, [`Error::InvalidParameter`] unless
    /// `max_missing_fraction` is in [0, 1), [`Error::TooManyMissing`] if more than that
    /// fraction of the components is missing.
    pub fn new(values: &'a [T], present: &'a [bool], max_missing_fraction: f64) -> Result<Self> {
        let max = check_fraction(max_missing_fraction)?;
        let missing = check_masked(values, present, max, 0, 0)?;
        Ok(Self {
            values,
            present: Cow::Borrowed(present),
            missing,
        })
    }

    /// `values` in which NaN marks a missing component (the mask is allocated here; use
    /// [`MaskedSample::new`] to reuse one).
    ///
    /// # Errors
    ///
    /// As [`MaskedSample::new`]; an infinity is [`Error::NonFinite`].
    pub fn from_nan(values: &'a [T], max_missing_fraction: f64) -> Result<Self> {
        let max = check_fraction(max_missing_fraction)?;
        let present = presence_of_nan(values);
        let missing = check_masked(values, &present, max, 0, 0)?;
        Ok(Self {
            values,
            present: Cow::Owned(present),
            missing,
        })
    }

    /// The values (those of missing components are meaningless).
    pub fn values(&self) -> &[T] {
        self.values
    }

    /// Whether each component is present.
    pub fn present(&self) -> &[bool] {
        &self.present
    }

    /// How many components are missing.
    pub fn n_missing(&self) -> usize {
        self.missing
    }

    /// The number of components.
    pub fn dim(&self) -> usize {
        self.values.len()
    }
}

/// Samples with missing components: a [`Dataset`] whose missing values are stored as 0 (see
/// [`filled`](Self::filled)), a mask of presence, and the largest fraction missing that every
/// sample was checked against when built.
///
/// ```
/// use som_core::MaskedDataset;
///
/// let nan = f32::NAN;
/// let data = MaskedDataset::from_nan(&[1.0, 2.0, nan, 4.0, 5.0, 6.0], 3, 0.5)?;
/// assert_eq!((data.n_samples(), data.dim(), data.n_missing()), (2, 3, 1));
/// assert_eq!(data.sample(0).present(), &[true, true, false]);
/// assert_eq!(data.filled().sample(0), &[1.0, 2.0, 0.0]);
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MaskedDataset<T: Float> {
    filled: Dataset<'static, T>,
    present: Vec<bool>,
    missing: Vec<usize>,
    max_missing_fraction: f64,
}

impl<T: Float> MaskedDataset<T> {
    /// Rows of `dim` values from `values`, `present` flagging each value (one flag per value).
    ///
    /// # Errors
    ///
    /// [`Error::ZeroDimension`] for `dim` 0, [`Error::EmptyData`] for no values,
    /// [`Error::PartialRow`] if the length is not a multiple of `dim`, [`Error::MaskShape`] for
    /// a mask of another length, [`Error::NonFinite`] for a present NaN or infinity,
    /// [`Error::InvalidParameter`] unless `max_missing_fraction` is in [0, 1), and
    /// [`Error::TooManyMissing`] naming the first sample with more than that fraction missing.
    pub fn new(
        values: &[T],
        present: &[bool],
        dim: usize,
        max_missing_fraction: f64,
    ) -> Result<Self> {
        let max = check_fraction(max_missing_fraction)?;
        if dim == 0 {
            return Err(Error::ZeroDimension);
        }
        if values.is_empty() {
            return Err(Error::EmptyData { needed: 1 });
        }
        if !values.len().is_multiple_of(dim) {
            return Err(Error::PartialRow {
                len: values.len(),
                dim,
            });
        }
        if present.len() != values.len() {
            return Err(Error::MaskShape {
                values: values.len(),
                mask: present.len(),
            });
        }
        let missing = values
            .chunks_exact(dim)
            .zip(present.chunks_exact(dim))
            .enumerate()
            .map(|(i, (x, p))| check_masked(x, p, max, i, i * dim))
            .collect::<Result<Vec<usize>>>()?;
        let filled = values
            .iter()
            .zip(present)
            .map(|(v, p)| if *p { *v } else { T::zero() })
            .collect();
        Ok(Self {
            filled: Dataset::from_vec(filled, dim)?,
            present: present.to_vec(),
            missing,
            max_missing_fraction: max,
        })
    }

    /// Rows of `dim` values from `values`, in which NaN marks a missing value.
    ///
    /// # Errors
    ///
    /// As [`MaskedDataset::new`]; an infinity is [`Error::NonFinite`].
    pub fn from_nan(values: &[T], dim: usize, max_missing_fraction: f64) -> Result<Self> {
        Self::new(values, &presence_of_nan(values), dim, max_missing_fraction)
    }

    /// `data` with every value present (a copy; `max_missing_fraction` 0).
    pub fn from_dataset(data: &Dataset<'_, T>) -> Self {
        Self {
            filled: data.to_owned_data(),
            present: vec![true; data.as_flat().len()],
            missing: vec![0; data.n_samples()],
            max_missing_fraction: 0.0,
        }
    }

    /// The number of samples.
    pub fn n_samples(&self) -> usize {
        self.missing.len()
    }

    /// The number of components of every sample.
    pub fn dim(&self) -> usize {
        self.filled.dim()
    }

    /// The number of missing values, over all samples.
    pub fn n_missing(&self) -> usize {
        self.missing.iter().sum()
    }

    /// The fraction every sample was checked against.
    pub fn max_missing_fraction(&self) -> f64 {
        self.max_missing_fraction
    }

    /// Sample `i` with its mask.
    ///
    /// # Panics
    ///
    /// If `i >= n_samples()`, like slice indexing.
    pub fn sample(&self, i: usize) -> MaskedSample<'_, T> {
        let dim = self.dim();
        MaskedSample {
            values: self.filled.sample(i),
            present: Cow::Borrowed(&self.present[i * dim..(i + 1) * dim]),
            missing: self.missing[i],
        }
    }

    /// The samples in order.
    pub fn samples(&self) -> impl ExactSizeIterator<Item = MaskedSample<'_, T>> {
        (0..self.n_samples()).map(|i| self.sample(i))
    }

    /// The values with every missing one replaced by 0: a valid [`Dataset`], for the
    /// operations that take one (a missing value is not 0: train on this only knowingly).
    pub fn filled(&self) -> &Dataset<'static, T> {
        &self.filled
    }

    /// Whether each value is present, row by row.
    pub fn present(&self) -> &[bool] {
        &self.present
    }
}

/// The distance of [`Som::masked_distance`] before its rescaling: a sum, maximum or angle over
/// the present components, ordering units as the rescaled distance does.
fn masked_rank<T: Float>(distance: Distance, x: &[T], w: &[T], present: &[bool]) -> f64 {
    let pairs = || {
        x.iter()
            .zip(w)
            .zip(present)
            .filter(|(_, p)| **p)
            .map(|((a, b), _)| (a.as_f64(), b.as_f64()))
    };
    match distance {
        Distance::Euclidean => kernels::masked_squared_euclidean(w, x, present).as_f64(),
        Distance::Manhattan => pairs().map(|(a, b)| (a - b).abs()).sum(),
        Distance::Chebyshev => pairs().map(|(a, b)| (a - b).abs()).fold(0.0, f64::max),
        Distance::Cosine => {
            let (mut dot, mut nx, mut nw) = (0.0, 0.0, 0.0);
            for (a, b) in pairs() {
                dot += a * b;
                nx += a * a;
                nw += b * b;
            }
            if nx.is_normal() && nw.is_normal() && dot.is_finite() {
                1.0 - dot / (nx.sqrt() * nw.sqrt())
            } else {
                // Sums that overflow or underflow (magnitudes near 1e300 or 1e-160): the plain
                // cosine of the present components, which rescales them.
                crate::distance::cosine_scaled_pairs(pairs())
            }
        }
    }
}

/// kohonen's rescaling of a masked rank to a distance: n / p times a sum (then the root, for
/// the Euclidean distance); a maximum or an angle unchanged.
fn rescale(distance: Distance, rank: f64, dim: usize, missing: usize) -> f64 {
    let factor = dim as f64 / (dim - missing) as f64;
    match distance {
        Distance::Euclidean => (rank * factor).sqrt(),
        Distance::Manhattan => rank * factor,
        Distance::Chebyshev | Distance::Cosine => rank,
    }
}

/// kohonen's rescaled Euclidean distance over the present components; a sum of squares that
/// overflows or underflows is recomputed scaled, so that finite values give a finite distance.
fn masked_euclidean<T: Float>(x: &[T], w: &[T], present: &[bool], missing: usize) -> f64 {
    let rank = kernels::masked_squared_euclidean(w, x, present).as_f64();
    if rank.is_finite() && rank >= T::MIN_POSITIVE {
        return rescale(Distance::Euclidean, rank, x.len(), missing);
    }
    let pairs = x
        .iter()
        .zip(w)
        .zip(present)
        .filter(|(_, p)| **p)
        .map(|((a, b), _)| (a.as_f64(), b.as_f64()));
    let factor = x.len() as f64 / (x.len() - missing) as f64;
    factor.sqrt() * crate::quality::euclidean_scaled(pairs)
}

impl<T: Float, N> Som<T, N> {
    fn check_masked_sample(&self, x: &MaskedSample<'_, T>) -> Result<()> {
        if x.dim() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: x.dim(),
            });
        }
        Ok(())
    }

    fn check_masked_data(&self, data: &MaskedDataset<T>) -> Result<()> {
        self.check_data(data.filled())
    }

    /// The winner of a checked masked sample: the plain winner when nothing is missing.
    /// Allocates the sample's masked form; [`Self::masked_winner_in`] reuses buffers.
    pub(crate) fn masked_winner_unchecked(&self, x: &MaskedSample<'_, T>) -> usize {
        if x.missing == 0 {
            return self.winner_unchecked(x.values);
        }
        let (mut xm, mut m) = (vec![T::zero(); self.dim], vec![T::zero(); self.dim]);
        self.masked_winner_in(x, &mut xm, &mut m)
    }

    /// [`Self::masked_winner_unchecked`] with buffers of `dim` values for the masked form.
    pub(crate) fn masked_winner_in(
        &self,
        x: &MaskedSample<'_, T>,
        xm: &mut [T],
        m: &mut [T],
    ) -> usize {
        if x.missing == 0 {
            return self.winner_unchecked(x.values);
        }
        let book = &self.weights;
        if self.distance == Distance::Euclidean {
            kernels::load_masked(x.values, &x.present, xm, m);
            return kernels::masked_nearest(book.padded(), book.stride(), xm, m);
        }
        self.masked_rank_winner(x)
    }

    /// The masked winner by a distance other than the Euclidean one, directly.
    fn masked_rank_winner(&self, x: &MaskedSample<'_, T>) -> usize {
        let (mut best, mut bd) = (0, f64::INFINITY);
        for (j, w) in self.weights.rows().enumerate() {
            let d = masked_rank(self.distance, x.values, w, &x.present);
            if d < bd {
                (best, bd) = (j, d);
            }
        }
        best
    }

    /// The best-matching unit of a sample with missing components: the unit nearest over the
    /// present components by the map's distance (ties: the lowest index); exactly
    /// [`best_matching_unit`](Self::best_matching_unit) when nothing is missing.
    ///
    /// ```
    /// use som_core::{Lattice, MaskedSample, Som, Touzet};
    ///
    /// let weights = [0.0, 0.0, 10.0, 0.0, 0.0, 10.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 3)?, 2, Touzet::default().into(), &weights)?;
    /// // Only the second component is known: 9 is nearest to unit 2's 10.
    /// let x = MaskedSample::from_nan(&[f64::NAN, 9.0], 0.5)?;
    /// assert_eq!(som.best_matching_unit_masked(&x)?, 2);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the sample is not `dim` long.
    pub fn best_matching_unit_masked(&self, x: &MaskedSample<'_, T>) -> Result<usize> {
        self.check_masked_sample(x)?;
        Ok(self.masked_winner_unchecked(x))
    }

    /// The distance between a sample with missing components and unit `unit`'s weights, over
    /// the present components and rescaled by the fraction present as kohonen does (see the
    /// conventions of [`MaskedSample`]): sqrt((n / p) sum_present (x_k - w_k)^2)
    /// for the Euclidean distance. [`Distance::between`] when nothing is missing.
    ///
    /// ```
    /// use som_core::{Lattice, MaskedSample, Som, Touzet};
    ///
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 1)?, 4, Touzet::default().into(), &[0.0; 4])?;
    /// let x = MaskedSample::from_nan(&[3.0, f64::NAN, 4.0, f64::NAN], 0.5)?;
    /// // sqrt(4 / 2 * (3^2 + 4^2)) = sqrt(50)
    /// assert_eq!(som.masked_distance(&x, 0)?, 50f64.sqrt());
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] for a sample of another length, [`Error::UnitOutOfRange`]
    /// if `unit >= n_units()`.
    pub fn masked_distance(&self, x: &MaskedSample<'_, T>, unit: usize) -> Result<f64> {
        self.check_masked_sample(x)?;
        let w = self.unit_weights(unit)?;
        if x.missing == 0 {
            return Ok(self.distance.between(x.values, w));
        }
        if self.distance == Distance::Euclidean {
            return Ok(masked_euclidean(x.values, w, &x.present, x.missing));
        }
        let rank = masked_rank(self.distance, x.values, w, &x.present);
        Ok(rescale(self.distance, rank, self.dim, x.missing))
    }

    /// The best-matching unit of every sample of a masked data set.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
    pub fn quantize_all_masked(&self, data: &MaskedDataset<T>) -> Result<Vec<usize>> {
        self.check_masked_data(data)?;
        Ok(data
            .samples()
            .map(|x| self.masked_winner_unchecked(&x))
            .collect())
    }

    /// The mean Euclidean distance between each sample and its winner's weights, each over the
    /// sample's present components and rescaled by n / p (kohonen's convention); exactly
    /// [`quantization_error`](Self::quantization_error) when nothing is missing.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
    pub fn quantization_error_masked(&self, data: &MaskedDataset<T>) -> Result<f64> {
        self.check_masked_data(data)?;
        let total: f64 = data
            .samples()
            .map(|x| {
                let w = self.weights.row(self.masked_winner_unchecked(&x));
                masked_euclidean(x.values, w, &x.present, x.missing)
            })
            .sum();
        Ok(total / data.n_samples() as f64)
    }

    /// `x` with its missing components filled from its winner's weights; returns the winner.
    ///
    /// ```
    /// use som_core::{Lattice, MaskedSample, Som, Touzet};
    ///
    /// let weights = [0.0, 0.0, 10.0, 20.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &weights)?;
    /// let x = MaskedSample::from_nan(&[9.0, f64::NAN], 0.5)?;
    /// let mut out = [0.0; 2];
    /// assert_eq!(som.impute_into(&x, &mut out)?, 1);
    /// assert_eq!(out, [9.0, 20.0]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the sample or `out` is not `dim` long.
    pub fn impute_into(&self, x: &MaskedSample<'_, T>, out: &mut [T]) -> Result<usize> {
        self.check_masked_sample(x)?;
        if out.len() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: out.len(),
            });
        }
        let c = self.masked_winner_unchecked(x);
        let w = self.weights.row(c);
        for (((o, v), wk), p) in out.iter_mut().zip(x.values).zip(w).zip(x.present.iter()) {
            *o = if *p { *v } else { *wk };
        }
        Ok(c)
    }

    /// `x` with its missing components filled from its winner's weights (present ones kept).
    ///
    /// ```
    /// use som_core::{Lattice, MaskedSample, Som, Touzet};
    ///
    /// let weights = [0.0, 0.0, 10.0, 20.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &weights)?;
    /// let x = MaskedSample::from_nan(&[f64::NAN, 1.0], 0.5)?;
    /// assert_eq!(som.impute(&x)?, vec![0.0, 1.0]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`impute_into`](Self::impute_into).
    pub fn impute(&self, x: &MaskedSample<'_, T>) -> Result<Vec<T>> {
        let mut out = vec![T::zero(); self.dim];
        self.impute_into(x, &mut out)?;
        Ok(out)
    }
}

impl<T: Float, N: Neighborhood> Som<T, N> {
    /// One online step of eq. 2 on a sample with missing components: the masked winner c (see
    /// [`best_matching_unit_masked`](Self::best_matching_unit_masked)), then
    /// m_ik += h_ci(t) (x_k - m_ik) for the present components k only. Exactly
    /// [`step`](Self::step) when nothing is missing. Allocates nothing, except on the checked
    /// path that [`step`](Self::step) describes.
    ///
    /// ```
    /// use som_core::{Bubble, Lattice, MaskedSample, Som};
    /// use somrl_traits::Constant;
    ///
    /// let nb = Bubble::new(Constant::new(0.5)?, Constant::new(0.5)?);
    /// let mut som = Som::<f64, _>::with_weights(Lattice::rectangular(1, 1)?, 2, nb, &[0.0, 0.0])?;
    /// let x = MaskedSample::from_nan(&[f64::NAN, 2.0], 0.5)?;
    /// som.step_masked(&x, 0)?;
    /// assert_eq!(som.unit_weights(0)?, &[0.0, 1.0]); // the missing component did not move
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] for a sample of another length, and
    /// [`Error::NonFiniteUpdate`] (the map unchanged) as [`step`](Self::step).
    pub fn step_masked(&mut self, x: &MaskedSample<'_, T>, t: u64) -> Result<usize> {
        self.check_masked_sample(x)?;
        if x.missing == 0 {
            return self.step(x.values, t);
        }
        // The sample with zeros for its missing components in scratch slot 0, the mask as
        // 1 or 0 in slot 1: padded rows, read whole like the codebook's.
        {
            let (dim, stride) = (self.dim, self.weights.stride());
            let (xm, m) = self.scratch.samples.padded_mut().split_at_mut(stride);
            kernels::load_masked(x.values, &x.present, &mut xm[..dim], &mut m[..dim]);
        }
        let c = if self.distance == Distance::Euclidean {
            let samples = &self.scratch.samples;
            let (xm, m) = (samples.padded_row(0), samples.padded_row(1));
            kernels::masked_nearest(self.weights.padded(), self.weights.stride(), xm, m)
        } else {
            self.masked_rank_winner(x)
        };
        self.neighborhood_row(c, t);
        let x_max = crate::som::max_abs(self.scratch.samples.row(0));
        self.update_with(x_max, |w, stride, scratch| {
            let (xm, m) = (scratch.samples.padded_row(0), scratch.samples.padded_row(1));
            kernels::masked_move_toward_all(w, stride, xm, m, &scratch.h)
        })?;
        Ok(c)
    }

    /// Online training on a masked data set for `steps` steps in order: at step t, sample
    /// t mod N, by [`step_masked`](Self::step_masked) (the masked form of
    /// [`train_ordered`](Self::train_ordered), with its weights when nothing is missing).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's (nothing trained);
    /// [`Error::NonFiniteUpdate`] at the first step that would make a weight non-finite (the
    /// steps before it stay applied).
    pub fn train_ordered_masked(&mut self, data: &MaskedDataset<T>, steps: u64) -> Result<()> {
        self.check_masked_data(data)?;
        let n = data.n_samples() as u64;
        self.train_masked_sequence(data, 0, (0..steps).map(|t| (t % n) as usize))
    }

    /// Online training on a masked data set for `steps` steps in shuffled passes drawn from
    /// `rng` (the masked form of [`train_shuffled`](Self::train_shuffled): the same order, and
    /// its weights when nothing is missing).
    ///
    /// # Errors
    ///
    /// As [`train_ordered_masked`](Self::train_ordered_masked).
    pub fn train_shuffled_masked<R: rand::Rng + ?Sized>(
        &mut self,
        data: &MaskedDataset<T>,
        steps: u64,
        rng: &mut R,
    ) -> Result<()> {
        self.check_masked_data(data)?;
        let order = crate::som::shuffled_passes(data.n_samples(), 0, steps, rng);
        self.train_masked_sequence(data, 0, order)
    }

    /// Masked steps t = start, start + 1, ... on the samples `indices` names.
    fn train_masked_sequence(
        &mut self,
        data: &MaskedDataset<T>,
        start: u64,
        indices: impl Iterator<Item = usize>,
    ) -> Result<()> {
        for (t, i) in (start..).zip(indices) {
            self.step_masked(&data.sample(i), t)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
