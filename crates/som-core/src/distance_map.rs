//! MiniSom's `distance_map`: each unit's summed or mean distance to its neighbours' weights,
//! divided by the largest.

use crate::{Float, Som, Topology};

/// How [`Som::distance_map`] combines a unit's distances to its neighbours (MiniSom 2.3.6's
/// `scaling`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum DistanceMapScaling {
    /// The sum (MiniSom's default, `scaling='sum'`): a unit on an edge, with fewer neighbours,
    /// reads lower.
    #[default]
    Sum,
    /// The mean (`scaling='mean'`).
    Mean,
}

impl<T: Float, N> Som<T, N> {
    /// MiniSom's `distance_map`: for each unit (in unit order), the sum or mean of the
    /// Euclidean distances between its weights and its neighbours', divided by the largest such
    /// value over the map, so the values lie in [0, 1].
    ///
    /// The neighbours are MiniSom's: the 8 surrounding units of a rectangular lattice
    /// (diagonals included), the 6 of a hexagonal one; on a torus they wrap across the seam
    /// (MiniSom has no torus), each counted once on tori too small for 8 distinct ones. Where
    /// MiniSom divides 0 by 0 (all weights equal, or a one-unit map) and returns NaN, this gives
    /// 0. [`u_matrix`](Som::u_matrix) is the unnormalized mean over the 4 (rectangular) or 6
    /// neighbours at lattice distance 1. The distances are [`u_matrix`](Som::u_matrix)'s (a sum
    /// of squares that overflows or underflows the float type is recomputed scaled, so weights
    /// of 1e20 in an `f32` map or 1e-200 in an `f64` one keep their ratios). Cost
    /// O(units x dim).
    ///
    /// ```
    /// use som_core::{DistanceMapScaling, Lattice, Som, Touzet};
    ///
    /// // 1 x 3, weights 0, 1, 3: sums 1, 1 + 2, 2; divided by the largest, 3.
    /// let som = Som::<f64>::with_weights(
    ///     Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 1.0, 3.0],
    /// )?;
    /// assert_eq!(som.distance_map(DistanceMapScaling::Sum), vec![1.0 / 3.0, 1.0, 2.0 / 3.0]);
    /// // Means 1, 1.5, 2, divided by 2.
    /// assert_eq!(som.distance_map(DistanceMapScaling::Mean), vec![0.5, 0.75, 1.0]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    pub fn distance_map(&self, scaling: DistanceMapScaling) -> Vec<f64> {
        let mut map: Vec<f64> = (0..self.n_units())
            .map(|u| {
                let ns = self.minisom_neighbors(u);
                let sum: f64 = ns.iter().map(|&n| self.weight_distance(u, n)).sum();
                match scaling {
                    _ if ns.is_empty() => 0.0,
                    DistanceMapScaling::Sum => sum,
                    DistanceMapScaling::Mean => sum / ns.len() as f64,
                }
            })
            .collect();
        let max = map.iter().fold(0.0f64, |m, &v| m.max(v));
        if max > 0.0 && max.is_finite() {
            for v in &mut map {
                *v /= max;
            }
        } else if max > 0.0 {
            // Sums beyond f64's range: the overflowing units read 1, the rest 0
            // (inf / inf would be NaN).
            for v in &mut map {
                *v = if v.is_finite() { 0.0 } else { 1.0 };
            }
        }
        map
    }

    /// The units MiniSom's `distance_map` compares `unit` with, in increasing order, each once.
    fn minisom_neighbors(&self, unit: usize) -> Vec<usize> {
        let l = &self.lattice;
        if l.topology() == Topology::Hexagonal {
            return l.neighbors(unit);
        }
        let (rows, cols) = (l.rows(), l.cols());
        let (r, c) = (unit / cols, unit % cols);
        let torus = l.boundary() == crate::Boundary::Toroidal;
        let step = |i: usize, d: isize, n: usize| -> Option<usize> {
            let j = i as isize + d;
            if (0..n as isize).contains(&j) {
                Some(j as usize)
            } else if torus {
                Some(j.rem_euclid(n as isize) as usize)
            } else {
                None
            }
        };
        let mut out = Vec::with_capacity(8);
        for dr in -1..=1 {
            for dc in -1..=1 {
                if let (Some(rr), Some(cc)) = (step(r, dr, rows), step(c, dc, cols)) {
                    let n = rr * cols + cc;
                    if n != unit {
                        out.push(n);
                    }
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}
