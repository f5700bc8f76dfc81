//! What a trained map is like: errors, U-matrix, hits, the samples each unit wins.

use crate::error::Result;
use crate::{Dataset, Float, Som, Topology, kernels};

/// When the best and second-best units of a sample count as adjacent, for
/// [`Som::topographic_error_with`].
///
/// Both agree on a hexagonal lattice (its 6 neighbours, all at distance 1); they differ on a
/// rectangular one, where MiniSom 2.3.6 also counts the 4 diagonal units. On a torus both
/// measure across the seam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum Adjacency {
    /// Lattice neighbours, units at distance 1: 4 in a rectangular lattice, 6 in a hexagonal
    /// one (the default, and [`Som::topographic_error`]'s).
    #[default]
    Lattice,
    /// MiniSom's `topographic_error`: the 8 surrounding units of a rectangular lattice
    /// (diagonals included, distance up to sqrt 2), the 6 neighbours of a hexagonal one.
    MiniSom,
}

impl Adjacency {
    /// The largest squared lattice distance between adjacent units.
    fn max_squared_distance(self, topology: Topology) -> f64 {
        match (self, topology) {
            (Adjacency::MiniSom, Topology::Rectangular) => 2.0,
            _ => 1.0,
        }
    }
}

impl<T: Float, N> Som<T, N> {
    /// The mean Euclidean distance between each sample and its best-matching unit's weights.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn quantization_error(&self, data: &Dataset<'_, T>) -> Result<f64> {
        self.check_data(data)?;
        let total: f64 = data
            .samples()
            .map(|x| {
                let c = self.winner_unchecked(x);
                let w = self.weights.row(c);
                let direct = kernels::squared_euclidean(x, w).as_f64();
                if direct.is_finite() && direct >= T::MIN_POSITIVE {
                    direct.sqrt()
                } else {
                    // A sum of squares beyond the float type's range: recomputed scaled.
                    euclidean_scaled(x.iter().zip(w).map(|(a, b)| (a.as_f64(), b.as_f64())))
                }
            })
            .sum();
        Ok(total / data.n_samples() as f64)
    }

    /// The fraction of samples whose best and second-best units are not lattice neighbours
    /// (distance 1: the 4 Manhattan neighbours of a rectangular lattice, the 6 of a hexagonal
    /// one): [`topographic_error_with`](Self::topographic_error_with) and
    /// [`Adjacency::Lattice`]. MiniSom's rectangular version also accepts the diagonals
    /// ([`Adjacency::MiniSom`]). 0 on a one-unit map.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn topographic_error(&self, data: &Dataset<'_, T>) -> Result<f64> {
        self.topographic_error_with(data, Adjacency::Lattice)
    }

    /// The fraction of samples whose best and second-best units are not adjacent by
    /// `adjacency` (Kohonen's topographic error). 0 on a one-unit map.
    ///
    /// ```
    /// use som_core::{Adjacency, Dataset, Lattice, Som, Touzet};
    ///
    /// // A 2 x 2 map whose runner-up for (0.2, 0.2) is the winner's diagonal neighbour.
    /// let weights = [0.0, 0.0, 10.0, 10.0, 10.0, 0.0, 1.0, 1.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(2, 2)?, 2, Touzet::default().into(), &weights)?;
    /// let data = Dataset::new(&[0.2, 0.2], 2)?;
    /// assert_eq!(som.topographic_error_with(&data, Adjacency::Lattice)?, 1.0);
    /// assert_eq!(som.topographic_error_with(&data, Adjacency::MiniSom)?, 0.0);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn topographic_error_with(
        &self,
        data: &Dataset<'_, T>,
        adjacency: Adjacency,
    ) -> Result<f64> {
        self.check_data(data)?;
        let limit = adjacency.max_squared_distance(self.lattice.topology());
        let bad = data
            .samples()
            .filter(|x| match self.best_two_unchecked(x) {
                (b1, Some(b2)) => self.lattice.squared_distance(b1, b2) > limit,
                (_, None) => false,
            })
            .count();
        Ok(bad as f64 / data.n_samples() as f64)
    }

    /// How many samples each unit wins.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn hit_counts(&self, data: &Dataset<'_, T>) -> Result<Vec<usize>> {
        let mut hits = vec![0; self.n_units()];
        for c in self.quantize_all(data)? {
            hits[c] += 1;
        }
        Ok(hits)
    }

    /// For each unit, the indices of the samples it wins, in increasing order.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn win_map(&self, data: &Dataset<'_, T>) -> Result<Vec<Vec<usize>>> {
        let mut map = vec![Vec::new(); self.n_units()];
        for (i, c) in self.quantize_all(data)?.into_iter().enumerate() {
            map[c].push(i);
        }
        Ok(map)
    }

    /// The units that win at least one sample, in increasing order: the VSAM paper's "mapped"
    /// units (70 of its map), which become the states.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`](crate::Error::DimensionMismatch) if `data`'s dimension is
    /// not the map's.
    pub fn mapped_units(&self, data: &Dataset<'_, T>) -> Result<Vec<usize>> {
        Ok(self
            .hit_counts(data)?
            .into_iter()
            .enumerate()
            .filter_map(|(u, h)| (h > 0).then_some(u))
            .collect())
    }

    /// The U-matrix: for each unit, the mean Euclidean distance between its weights and those of
    /// its lattice neighbours (0 for a unit without neighbours).
    pub fn u_matrix(&self) -> Vec<f64> {
        (0..self.n_units())
            .map(|u| {
                let ns = self.lattice.neighbors(u);
                if ns.is_empty() {
                    return 0.0;
                }
                let sum: f64 = ns.iter().map(|&n| self.weight_distance(u, n)).sum();
                sum / ns.len() as f64
            })
            .collect()
    }

    /// The mean Euclidean distance between the weights of neighbouring units, each pair counted
    /// once: the VSAM paper's "average of Euclidean distances between neighborhood nodes" (1.4).
    /// 0 on a one-unit map.
    pub fn mean_neighbor_distance(&self) -> f64 {
        let (mut sum, mut pairs) = (0.0, 0usize);
        for u in 0..self.n_units() {
            for n in self.lattice.neighbors(u) {
                if n > u {
                    sum += self.weight_distance(u, n);
                    pairs += 1;
                }
            }
        }
        if pairs == 0 { 0.0 } else { sum / pairs as f64 }
    }

    /// The Euclidean distance between two units' weights: the kernel's, or, when its sum of
    /// squares overflows or underflows the float type, the same from `f64` values scaled by
    /// their largest magnitude (so weights near `f32::MAX` or of 1e-30 give the distance, not
    /// inf or 0; infinite only past `f64::MAX`).
    pub(crate) fn weight_distance(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (self.weights.row(a), self.weights.row(b));
        let direct = kernels::squared_euclidean(a, b).as_f64();
        if direct.is_finite() && direct >= T::MIN_POSITIVE {
            return direct.sqrt();
        }
        euclidean_scaled(a.iter().zip(b).map(|(x, y)| (x.as_f64(), y.as_f64())))
    }
}

/// The Euclidean distance between the vectors whose components `pairs` gives, computed from
/// them divided by their largest magnitude: for sums of squares that overflow or underflow.
#[cold]
pub(crate) fn euclidean_scaled(pairs: impl Iterator<Item = (f64, f64)> + Clone) -> f64 {
    let scale = pairs
        .clone()
        .fold(0.0f64, |m, (x, y)| m.max(x.abs()).max(y.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    let scaled: f64 = pairs.map(|(x, y)| (x / scale - y / scale).powi(2)).sum();
    scale * scaled.sqrt()
}
