//! Soft answers to "which unit?": the distance to every unit (MiniSom's `activate`) and the k
//! best units in order.

use crate::error::{Error, Result};
use crate::{Float, Som};
use somrl_traits::param;

impl<T: Float, N> Som<T, N> {
    /// Writes the distance from `x` to every unit's weights, by the map's [`Distance`], into
    /// `out` (one value per unit, in unit order): MiniSom's `activate`, without allocating.
    ///
    /// Each value is computed directly from `x` and the unit's weights (no
    /// ||w||^2 - 2 x.w shortcut), in the map's float type as the winner search computes it, so
    /// the smallest value is the [`best_matching_unit`](Som::best_matching_unit)'s. A distance
    /// that overflows the float type (a map of `f32` with components near `f32::MAX`) reads
    /// infinity, as the winner search sees it.
    ///
    /// Cost: O(units x dim).
    ///
    /// [`Distance`]: crate::Distance
    ///
    /// ```
    /// use som_core::{Lattice, Som, Touzet};
    ///
    /// let som = Som::<f64>::with_weights(
    ///     Lattice::rectangular(1, 3)?, 2, Touzet::default().into(),
    ///     &[0.0, 0.0, 3.0, 4.0, 1.0, 0.0],
    /// )?;
    /// let mut d = [0.0; 3];
    /// som.activate(&[0.0, 0.0], &mut d)?;
    /// assert_eq!(d, [0.0, 5.0, 1.0]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `x` is not `dim` long, [`Error::NonFinite`] for a NaN or
    /// infinite component, [`Error::LengthMismatch`] if `out` does not hold one value per
    /// unit. `out` is untouched on an error.
    pub fn activate(&self, x: &[T], out: &mut [f64]) -> Result<()> {
        self.check_sample(x)?;
        check_len("activation buffer", self.n_units(), out.len())?;
        for (o, w) in out.iter_mut().zip(self.weights.rows()) {
            *o = self.distance.between(x, w);
        }
        Ok(())
    }

    /// The `k` units nearest to `x` by the map's distance, nearest first: the first is the
    /// [`best_matching_unit`](Som::best_matching_unit), the second the runner-up of
    /// [`best_two_units`](Som::best_two_units). Units at equal distance come in increasing
    /// index, as the winner search breaks ties.
    ///
    /// Cost: O(units x dim + units + k log k) time, O(units) memory.
    ///
    /// ```
    /// use som_core::{Lattice, Som, Touzet};
    ///
    /// let som = Som::<f64>::with_weights(
    ///     Lattice::rectangular(2, 2)?, 1, Touzet::default().into(), &[3.0, 1.0, 2.0, 1.0],
    /// )?;
    /// assert_eq!(som.k_best_units(&[0.0], 3)?, vec![1, 3, 2]);
    /// assert!(som.k_best_units(&[0.0], 5).is_err());
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (named `k`) unless 1 <= `k` <= units; the errors of
    /// [`best_matching_unit`](Som::best_matching_unit) for `x`.
    pub fn k_best_units(&self, x: &[T], k: usize) -> Result<Vec<usize>> {
        let ok = (1..=self.n_units()).contains(&k);
        param::check(
            "k",
            k as f64,
            ok,
            "a count of units in 1..=units of the map",
        )?;
        self.check_sample(x)?;
        Ok(self.k_best_unchecked(x, k))
    }

    /// [`k_best_units`](Som::k_best_units) for a checked sample and 1 <= `k` <= units.
    pub(crate) fn k_best_unchecked(&self, x: &[T], k: usize) -> Vec<usize> {
        // The winner search's ranks (squared for Euclidean, bit for bit the kernels' values),
        // ordered by (rank, index): its tie-break. Ranks are never NaN (finite inputs; an
        // overflow is +inf), so total_cmp orders them as `<` does.
        let mut ranked: Vec<(f64, usize)> = self
            .weights
            .rows()
            .map(|w| self.distance.rank(x, w))
            .zip(0..)
            .collect();
        let by_rank = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if k < ranked.len() {
            ranked.select_nth_unstable_by(k - 1, by_rank);
            ranked.truncate(k);
        }
        ranked.sort_unstable_by(by_rank);
        ranked.into_iter().map(|(_, j)| j).collect()
    }
}

/// Checks that a buffer or list given with a map is as long as it must be.
pub(crate) fn check_len(what: &'static str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            what,
            expected,
            found,
        })
    }
}
