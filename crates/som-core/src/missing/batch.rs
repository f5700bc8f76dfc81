//! Kohonen's batch map on samples with missing components: the Voronoi sums of the present
//! values, and counts per unit and component, in the exact fixed-point [`BatchAccumulator`], so
//! that any split of the data over threads or machines gives the same bits (an accumulator
//! moved between machines carries its component counts: see
//! [`BatchAccumulator::with_component_counts`]).

use super::MaskedDataset;
use crate::batch::{Buffers, add_exactly, add_scaled, pieces};
use crate::error::Result;
use crate::{BatchAccumulator, FixedPointScale, Float, Neighborhood, Som};

/// The sums and counts of one piece of a masked data set.
struct MaskedPartial {
    sums: Vec<i128>,
    counts: Vec<u64>,
    component_counts: Vec<u64>,
}

impl BatchAccumulator {
    /// Adds every sample of `data` to the sums of its masked winner in `som` (see
    /// [`Som::best_matching_unit_masked`]): its present values to the unit's sum, 1 to the
    /// unit's count and to the unit's count of each present component. An epoch applied with
    /// [`Som::apply_batch`] then moves each component of a unit to the neighbourhood-weighted
    /// mean of the samples that have it.
    ///
    /// The winners come from the direct masked scan, one sample at a time (not the matrix
    /// product of [`accumulate`](Self::accumulate)), so they are exactly those of
    /// [`Som::best_matching_unit_masked`]; the cost is O(samples x units x dim). Once masked
    /// samples have been added, [`component_counts`](Self::component_counts) is `Some`.
    ///
    /// ```
    /// use som_core::{BatchAccumulator, FixedPointScale, Gaussian, Lattice, MaskedDataset, Som};
    /// use somrl_traits::Constant;
    ///
    /// let nan = f64::NAN;
    /// let data = MaskedDataset::from_nan(&[1.0, 2.0, nan, 4.0, 3.0, 6.0], 2, 0.5)?;
    /// let g = Gaussian::new(Constant::new(1.0)?, Constant::new(1.0)?);
    /// let som = Som::new(Lattice::rectangular(1, 1)?, 2, g)?;
    /// let mut acc = BatchAccumulator::new(&som, FixedPointScale::from_data(data.filled()))?;
    /// acc.accumulate_masked(&som, &data)?;
    /// assert_eq!(acc.counts(), &[3]);
    /// assert_eq!(acc.component_counts(), Some(&[2, 3][..]));
    /// assert_eq!(acc.unit_sum(0), Some(vec![4.0, 12.0]));
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`accumulate`](Self::accumulate).
    pub fn accumulate_masked<T: Float, N: Sync>(
        &mut self,
        som: &Som<T, N>,
        data: &MaskedDataset<T>,
    ) -> Result<()> {
        self.check_som(som)?;
        som.check_data(data.filled())?;
        self.check_range(data.filled())?;
        // SAFETY: `check_range` has just accepted the filled values.
        unsafe { self.accumulate_masked_in_range(som, data) }
    }

    /// This accumulator with the counts per unit and component of masked samples, units x dim
    /// values as [`component_counts`](Self::component_counts) gives them: what an accumulator
    /// rebuilt on another machine by [`from_raw_parts`](Self::from_raw_parts) needs to apply
    /// a masked epoch (without them each component would be averaged over all the unit's
    /// samples, missing ones counted as 0).
    ///
    /// ```
    /// use som_core::{BatchAccumulator, FixedPointScale, Gaussian, Lattice, MaskedDataset, Som};
    /// use somrl_traits::Constant;
    ///
    /// let data = MaskedDataset::from_nan(&[1.0, 2.0, f64::NAN, 4.0], 2, 0.5)?;
    /// let g = Gaussian::new(Constant::new(1.0)?, Constant::new(1.0)?);
    /// let som = Som::new(Lattice::rectangular(1, 1)?, 2, g)?;
    /// let scale = FixedPointScale::from_data(data.filled());
    /// let mut acc = BatchAccumulator::new(&som, scale.clone())?;
    /// acc.accumulate_masked(&som, &data)?;
    /// let copy = BatchAccumulator::from_raw_parts(&som, scale, acc.raw_sums().to_vec(), acc.counts().to_vec())?
    ///     .with_component_counts(acc.component_counts().unwrap().to_vec())?;
    /// assert_eq!(copy, acc);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::AccumulatorMismatch`](crate::Error::AccumulatorMismatch) unless there are
    /// units x dim counts, each at most its unit's count.
    pub fn with_component_counts(mut self, counts: Vec<u64>) -> Result<Self> {
        let fits = counts.len() == self.units * self.dim
            && counts
                .chunks_exact(self.dim)
                .zip(&self.counts)
                .all(|(cc, n)| cc.iter().all(|c| c <= n));
        if !fits {
            return Err(crate::Error::AccumulatorMismatch(
                "component counts must be units x dim values, each at most its unit's count",
            ));
        }
        self.component_counts = counts;
        Ok(self)
    }

    /// [`accumulate_masked`](Self::accumulate_masked) once its checks have passed.
    ///
    /// # Safety
    /// `check_range` accepts `data.filled()` for this accumulator (the sums' conversions rely
    /// on it).
    unsafe fn accumulate_masked_in_range<T: Float, N: Sync>(
        &mut self,
        som: &Som<T, N>,
        data: &MaskedDataset<T>,
    ) -> Result<()> {
        if self.component_counts.is_empty() {
            self.component_counts = self.expanded_component_counts();
        }
        let (units, dim, n) = (self.units, self.dim, data.n_samples());
        let mult = &self.multipliers;
        let run = |p: usize, parts: usize| {
            let mut part = MaskedPartial {
                sums: vec![0; units * dim],
                counts: vec![0; units],
                component_counts: vec![0; units * dim],
            };
            let (mut xm, mut m) = (vec![T::zero(); dim], vec![T::zero(); dim]);
            for i in p * n / parts..(p + 1) * n / parts {
                let x = data.sample(i);
                let c = som.masked_winner_in(&x, &mut xm, &mut m);
                // The filled values: a missing one is 0 and adds nothing to the sum.
                // SAFETY: this function's contract: x's filled values are range-checked.
                unsafe { add_scaled(&mut part.sums[c * dim..(c + 1) * dim], x.values(), mult) };
                part.counts[c] += 1;
                let cc = &mut part.component_counts[c * dim..(c + 1) * dim];
                for (c, p) in cc.iter_mut().zip(x.present()) {
                    *c += u64::from(*p);
                }
            }
            part
        };
        let parts = pieces(n);
        #[cfg(feature = "parallel")]
        let partials: Vec<MaskedPartial> = {
            use rayon::prelude::*;
            (0..parts).into_par_iter().map(|p| run(p, parts)).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let partials: Vec<MaskedPartial> = (0..parts).map(|p| run(p, parts)).collect();
        for p in &partials {
            add_exactly(&mut self.sums, &mut self.counts, &p.sums, &p.counts)?;
            // No overflow: a component's count is at most its unit's, which fits.
            for (a, b) in self.component_counts.iter_mut().zip(&p.component_counts) {
                *a += b;
            }
        }
        Ok(())
    }
}

impl<T: Float, N: Neighborhood + Sync> Som<T, N> {
    /// One batch epoch over a masked data set at step `step`:
    /// [`accumulate_masked`](BatchAccumulator::accumulate_masked), then
    /// [`apply_batch`](Self::apply_batch). With nothing missing, the weights of
    /// [`batch_epoch`](Self::batch_epoch).
    ///
    /// # Errors
    ///
    /// As [`batch_epoch`](Self::batch_epoch).
    pub fn batch_epoch_masked(&mut self, data: &MaskedDataset<T>, step: u64) -> Result<()> {
        self.train_batch_masked_from(data, step, 1).map(drop)
    }

    /// Kohonen's batch map on a masked data set for `epochs` epochs (epoch e with the
    /// neighbourhood at step e): each component of each unit goes to the neighbourhood-weighted
    /// mean of the samples that have that component, sum_k h_kj S_kd / sum_k h_kj n_kd. With
    /// nothing missing, the weights of [`train_batch`](Self::train_batch); the same bits for
    /// any number of threads.
    ///
    /// ```
    /// use som_core::{Gaussian, Lattice, MaskedDataset, Som};
    /// use somrl_traits::{Constant, LinearDecay};
    ///
    /// let nan = f64::NAN;
    /// let rows: Vec<f64> = (0..60)
    ///     .flat_map(|i| [(i % 6) as f64, (i / 6) as f64])
    ///     .enumerate()
    ///     .map(|(k, v)| if k % 7 == 3 { nan } else { v })
    ///     .collect();
    /// let data = MaskedDataset::from_nan(&rows, 2, 0.5)?;
    /// let g = Gaussian::new(Constant::new(1.0)?, LinearDecay::new(2.0, 0.5, 20)?);
    /// let mut som = Som::<f64, _>::new(Lattice::rectangular(3, 3)?, 2, g)?;
    /// som.init_pca(data.filled())?;
    /// som.train_batch_masked(&data, 20)?;
    /// assert!(som.quantization_error_masked(&data)? < 1.5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`train_batch`](Self::train_batch).
    pub fn train_batch_masked(&mut self, data: &MaskedDataset<T>, epochs: u64) -> Result<()> {
        self.train_batch_masked_from(data, 0, epochs).map(drop)
    }

    /// [`train_batch_masked`](Self::train_batch_masked) continued: epochs e = `start` to
    /// `start + epochs - 1`; returns `start + epochs`.
    ///
    /// # Errors
    ///
    /// As [`train_batch_from`](Self::train_batch_from).
    pub fn train_batch_masked_from(
        &mut self,
        data: &MaskedDataset<T>,
        start: u64,
        epochs: u64,
    ) -> Result<u64> {
        self.check_data(data.filled())?;
        let end = crate::som::end_step("epochs", start, epochs)?;
        let mut acc = BatchAccumulator::new(self, FixedPointScale::from_data(data.filled()))?;
        acc.check_range(data.filled())?;
        let mut buffers = Buffers::default();
        for e in start..end {
            acc.clear();
            // SAFETY: `check_range` accepted the filled values above.
            unsafe { acc.accumulate_masked_in_range(self, data)? };
            self.apply_batch_in(&acc, e, &mut buffers)?;
        }
        Ok(end)
    }
}
