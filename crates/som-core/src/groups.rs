//! How a map's units divide between groups of input components (a robot's sonar, bumpers and
//! motor speeds, say): the codebook's spread along each group, the quantization error of each
//! group, and the group that separates each unit from its nearest neighbour in input space.

use crate::error::{Error, Result};
use crate::{Dataset, Float, Som};
use somrl_traits::param::InvalidParameter;

/// Named groups of consecutive input components that cover a map's input vector in order:
/// `[("sonar", 1), ("bumpers", 2), ("motors", 2)]` reads components 0, 1-2 and 3-4.
///
/// ```
/// use som_core::InputGroups;
/// let g = InputGroups::new(&[("sonar", 1), ("bumpers", 2), ("motors", 2)])?;
/// assert_eq!((g.len(), g.dim()), (3, 5));
/// assert_eq!(g.name(2), Some("motors"));
/// assert_eq!(g.columns(1), Some(1..3));
/// assert!(InputGroups::new(&[("sonar", 0)]).is_err());
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputGroups {
    names: Vec<String>,
    /// `starts[g]..starts[g + 1]` are group g's components.
    starts: Vec<usize>,
}

impl InputGroups {
    /// Groups of the given names and sizes, in input order.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `groups` for none, naming `group size` for a size of
    /// 0 or sizes whose sum overflows.
    pub fn new(groups: &[(&str, usize)]) -> Result<Self> {
        if groups.is_empty() {
            return Err(InvalidParameter::new("groups", 0.0, "at least one group").into());
        }
        let mut starts = vec![0usize];
        for (_, size) in groups {
            let end = starts[starts.len() - 1]
                .checked_add(*size)
                .filter(|_| *size > 0);
            let Some(end) = end else {
                return Err(InvalidParameter::new(
                    "group size",
                    *size as f64,
                    "groups of at least 1 component each, fewer than usize::MAX in all",
                )
                .into());
            };
            starts.push(end);
        }
        Ok(Self {
            names: groups.iter().map(|(n, _)| (*n).to_string()).collect(),
            starts,
        })
    }

    /// The number of groups.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Never true: a set of groups has at least one.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The input dimension the groups cover.
    pub fn dim(&self) -> usize {
        self.starts[self.starts.len() - 1]
    }

    /// Group `g`'s name (`None` past the last group).
    pub fn name(&self, g: usize) -> Option<&str> {
        self.names.get(g).map(String::as_str)
    }

    /// Group `g`'s components (`None` past the last group).
    pub fn columns(&self, g: usize) -> Option<std::ops::Range<usize>> {
        (g < self.len()).then(|| self.starts[g]..self.starts[g + 1])
    }

    /// Every group's components, in order.
    fn ranges(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        self.starts.windows(2).map(|w| w[0]..w[1])
    }

    fn check<T: Float, N>(&self, som: &Som<T, N>) -> Result<()> {
        if self.dim() != som.dim() {
            return Err(Error::DimensionMismatch {
                expected: som.dim(),
                found: self.dim(),
            });
        }
        Ok(())
    }

    /// Each value's share of the sum of the squares of `spreads` (what a group's
    /// [`Som::group_spread`] is of the codebook's total variance); all 0 if every spread is 0.
    /// Finite for any finite or infinite non-NaN spreads (an infinite one takes the whole share,
    /// shared equally with any other infinite one).
    ///
    /// ```
    /// assert_eq!(som_core::InputGroups::variance_shares(&[3.0, 4.0]), [9.0 / 25.0, 16.0 / 25.0]);
    /// assert_eq!(som_core::InputGroups::variance_shares(&[0.0, 0.0]), [0.0, 0.0]);
    /// ```
    pub fn variance_shares(spreads: &[f64]) -> Vec<f64> {
        let top = spreads.iter().map(|s| s.abs()).fold(0.0, f64::max);
        if top == 0.0 || top.is_nan() {
            return vec![0.0; spreads.len()];
        }
        let r: Vec<f64> = if top.is_infinite() {
            spreads
                .iter()
                .map(|s| f64::from(u8::from(s.is_infinite())))
                .collect()
        } else {
            spreads.iter().map(|s| (s / top).powi(2)).collect()
        };
        let total: f64 = r.iter().sum();
        r.iter().map(|x| x / total).collect()
    }
}

/// The Euclidean norm of `d` without overflow or underflow of the squares (scaled by its
/// largest component).
fn norm(d: &[f64]) -> f64 {
    let top = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
    if top == 0.0 || !top.is_finite() {
        return top;
    }
    top * d.iter().map(|x| (x / top).powi(2)).sum::<f64>().sqrt()
}

/// `a - b` halved, which cannot overflow for finite `a` and `b`.
fn half_difference<T: Float>(a: T, b: T) -> f64 {
    0.5 * a.as_f64() - 0.5 * b.as_f64()
}

impl<T: Float, N> Som<T, N> {
    /// The codebook's spread along each group: the square root of the sum, over the group's
    /// components, of that component's variance across the units (population variance; a
    /// component every unit holds at the same value adds 0). The squares of the spreads sum to
    /// the codebook's total variance, and [`InputGroups::variance_shares`] gives each group's
    /// share of it: a map whose units differ mostly in their motor components has most of its
    /// variance there. Costs O(units x dim).
    ///
    /// ```
    /// use som_core::{InputGroups, Lattice, Som, Touzet};
    /// // Two units that differ by 3 in the first component and by 4 in the second.
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &[0.0, 0.0, 3.0, 4.0])?;
    /// let groups = InputGroups::new(&[("a", 1), ("b", 1)])?;
    /// assert_eq!(som.group_spread(&groups)?, [1.5, 2.0]); // half the gap: the sd of {0, 3}
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the groups do not cover the map's dimension.
    pub fn group_spread(&self, groups: &InputGroups) -> Result<Vec<f64>> {
        groups.check(self)?;
        let n = self.n_units() as f64;
        let spread = |cols: std::ops::Range<usize>| {
            // Scaled by the largest weight of the group, so that weights near the type's
            // maximum give the spread, not an overflow.
            let top = (0..self.n_units())
                .flat_map(|u| self.weights.row(u)[cols.clone()].iter())
                .map(|w| w.as_f64().abs())
                .fold(0.0, f64::max);
            if top == 0.0 {
                return 0.0;
            }
            let variance: f64 = cols
                .clone()
                .map(|j| {
                    let col = (0..self.n_units()).map(|u| self.weights.row(u)[j].as_f64() / top);
                    let mean = col.clone().sum::<f64>() / n;
                    col.map(|x| (x - mean).powi(2)).sum::<f64>() / n
                })
                .sum();
            top * variance.sqrt()
        };
        Ok(groups.ranges().map(spread).collect())
    }

    /// The quantization error of each group: the mean over the samples of the Euclidean
    /// distance between the sample's components of the group and its best-matching unit's
    /// (the unit nearest over the whole vector, as [`Som::quantization_error`] finds it). A
    /// map that spends its units on one group leaves the others' errors high. The squares are
    /// scaled, so a distance is infinite only if it exceeds `f64::MAX` itself. Costs
    /// O(samples x units x dim).
    ///
    /// ```
    /// use som_core::{Dataset, InputGroups, Lattice, Som, Touzet};
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 1)?, 2, Touzet::default().into(), &[0.0, 0.0])?;
    /// let groups = InputGroups::new(&[("a", 1), ("b", 1)])?;
    /// let data = Dataset::new(&[1.0, -2.0, 3.0, 2.0], 2)?;
    /// assert_eq!(som.group_quantization_error(&data, &groups)?, [2.0, 2.0]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the groups do not cover the map's dimension or `data`'s
    /// dimension is not the map's.
    pub fn group_quantization_error(
        &self,
        data: &Dataset<'_, T>,
        groups: &InputGroups,
    ) -> Result<Vec<f64>> {
        groups.check(self)?;
        self.check_data(data)?;
        let mut mean = vec![0.0; groups.len()];
        let mut d = vec![0.0; self.dim()];
        for (i, x) in data.samples().enumerate() {
            let w = self.weights.row(self.winner_unchecked(x));
            for (dj, (xj, wj)) in d.iter_mut().zip(x.iter().zip(w)) {
                *dj = half_difference(*xj, *wj);
            }
            for (cols, m) in groups.ranges().zip(mean.iter_mut()) {
                let e = 2.0 * norm(&d[cols]);
                // A running mean: no sum to overflow.
                *m += (e - *m) / (i + 1) as f64;
            }
        }
        Ok(mean)
    }

    /// For each of `units`, the group along which it differs most from the nearest other unit
    /// of `units` in input space (Euclidean over the whole vector; ties: the lowest unit, then
    /// the lowest group): the group whose components account for the largest part of the
    /// squared distance between them. `None` for a unit whose nearest other unit holds the
    /// same weights, or when `units` has fewer than two. Pass the units that win some sample
    /// (see [`Som::hit_counts`]) to count how many states a map spends on each group's
    /// distinctions. Costs O(units^2 x dim).
    ///
    /// ```
    /// use som_core::{InputGroups, Lattice, Som, Touzet};
    /// // Units 0 and 1 differ in "b" only; unit 2 is far from both along "a".
    /// let w = [0.0, 0.0, 0.0, 1.0, 10.0, 1.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 3)?, 2, Touzet::default().into(), &w)?;
    /// let groups = InputGroups::new(&[("a", 1), ("b", 1)])?;
    /// assert_eq!(som.separating_groups(&[0, 1, 2], &groups)?, [Some(1), Some(1), Some(0)]);
    /// assert_eq!(som.separating_groups(&[2], &groups)?, [None]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the groups do not cover the map's dimension,
    /// [`Error::UnitOutOfRange`] for a unit index of `n_units()` or more.
    pub fn separating_groups(
        &self,
        units: &[usize],
        groups: &InputGroups,
    ) -> Result<Vec<Option<usize>>> {
        groups.check(self)?;
        if let Some(&unit) = units.iter().find(|&&u| u >= self.n_units()) {
            return Err(Error::UnitOutOfRange {
                unit,
                units: self.n_units(),
            });
        }
        let diff = |a: usize, b: usize| -> Vec<f64> {
            self.weights
                .row(a)
                .iter()
                .zip(self.weights.row(b))
                .map(|(x, y)| half_difference(*x, *y))
                .collect()
        };
        Ok(units
            .iter()
            .map(|&u| {
                let nearest = units
                    .iter()
                    .filter(|&&v| v != u)
                    .map(|&v| (norm(&diff(u, v)), v))
                    .fold(None, |best: Option<(f64, usize)>, (d, v)| match best {
                        Some((bd, bv)) if bd < d || (bd == d && bv < v) => Some((bd, bv)),
                        _ => Some((d, v)),
                    })?;
                if nearest.0 == 0.0 {
                    return None;
                }
                let d = diff(u, nearest.1);
                let parts: Vec<f64> = groups.ranges().map(|cols| norm(&d[cols])).collect();
                (0..parts.len()).fold(None, |best: Option<usize>, g| match best {
                    Some(b) if parts[b] >= parts[g] => Some(b),
                    _ => Some(g),
                })
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Lattice, Touzet};

    fn som(units: usize, dim: usize, w: &[f64]) -> Som<f64> {
        Som::<f64>::with_weights(
            Lattice::rectangular(1, units).unwrap(),
            dim,
            Touzet::default().into(),
            w,
        )
        .unwrap()
    }

    #[test]
    fn spreads_are_the_groups_standard_deviations_and_shares_sum_to_one() {
        // Units (0, 0, 0), (2, 1, 0), (4, 2, 0): column sds sqrt(8/3), sqrt(2/3), 0.
        let m = som(3, 3, &[0.0, 0.0, 0.0, 2.0, 1.0, 0.0, 4.0, 2.0, 0.0]);
        let g = InputGroups::new(&[("a", 1), ("b", 2)]).unwrap();
        let s = m.group_spread(&g).unwrap();
        assert!((s[0] - (8.0f64 / 3.0).sqrt()).abs() < 1e-12, "{s:?}");
        assert!((s[1] - (2.0f64 / 3.0).sqrt()).abs() < 1e-12, "{s:?}");
        let shares = InputGroups::variance_shares(&s);
        assert!(
            (shares[0] - 0.8).abs() < 1e-12 && (shares.iter().sum::<f64>() - 1.0).abs() < 1e-12
        );
    }

    #[test]
    fn offsets_and_huge_weights_give_the_direct_answer_or_its_scaled_value() {
        let g = InputGroups::new(&[("a", 1), ("b", 1)]).unwrap();
        let base = som(2, 2, &[0.0, 0.0, 3.0, 4.0]);
        let shifted = som(2, 2, &[1e4, 1e4, 1e4 + 3.0, 1e4 + 4.0]);
        let (a, b) = (
            base.group_spread(&g).unwrap(),
            shifted.group_spread(&g).unwrap(),
        );
        assert!(
            a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9),
            "{a:?} {b:?}"
        );
        // Weights of 1e300 and f64::MAX: finite spreads and errors, no overflow.
        let huge = som(2, 2, &[-1e300, f64::MAX, 1e300, -f64::MAX]);
        let s = huge.group_spread(&g).unwrap();
        assert_eq!(s[0], 1e300);
        assert!(s[1].is_finite() && s[1] > 1e307);
        // Distances up to f64::MAX come out exactly, with no overflow of their squares.
        let data = Dataset::new(&[0.0, 0.0], 2).unwrap();
        let e = huge.group_quantization_error(&data, &g).unwrap();
        assert_eq!(e, [1e300, f64::MAX]);
        assert!(
            InputGroups::variance_shares(&s)
                .iter()
                .all(|x| x.is_finite())
        );
        assert_eq!(
            InputGroups::variance_shares(&[f64::INFINITY, 1.0]),
            [1.0, 0.0]
        );
        // f32 maps too.
        let small = Som::<f32>::with_weights(
            Lattice::rectangular(1, 2).unwrap(),
            2,
            Touzet::default().into(),
            &[f32::MAX, 0.0, -f32::MAX, 0.0],
        )
        .unwrap();
        assert_eq!(small.group_spread(&g).unwrap(), [f64::from(f32::MAX), 0.0]);
    }

    #[test]
    fn group_errors_match_the_direct_computation_and_the_total() {
        let m = som(2, 3, &[0.0, 0.0, 0.0, 10.0, 10.0, 10.0]);
        let g = InputGroups::new(&[("a", 1), ("b", 2)]).unwrap();
        let flat = [1.0, 2.0, 2.0, 9.0, 13.0, 6.0];
        let data = Dataset::new(&flat, 3).unwrap();
        let e = m.group_quantization_error(&data, &g).unwrap();
        // Sample 1 -> unit 0: a 1, b sqrt(8); sample 2 -> unit 1: a 1, b 5.
        assert!((e[0] - 1.0).abs() < 1e-12);
        assert!((e[1] - (8f64.sqrt() + 5.0) / 2.0).abs() < 1e-12, "{e:?}");
        // One group holding everything is the map's quantization error.
        let all = InputGroups::new(&[("all", 3)]).unwrap();
        let total = m.quantization_error(&data).unwrap();
        let one = m.group_quantization_error(&data, &all).unwrap();
        assert!((one[0] - total).abs() < 1e-12);
    }

    #[test]
    fn wrong_shapes_and_units_are_refused() {
        let m = som(2, 2, &[0.0, 0.0, 1.0, 1.0]);
        let g3 = InputGroups::new(&[("a", 1), ("b", 2)]).unwrap();
        assert_eq!(
            m.group_spread(&g3),
            Err(Error::DimensionMismatch {
                expected: 2,
                found: 3
            })
        );
        let g = InputGroups::new(&[("a", 1), ("b", 1)]).unwrap();
        let data = Dataset::new(&[0.0, 0.0, 0.0], 3).unwrap();
        assert!(matches!(
            m.group_quantization_error(&data, &g),
            Err(Error::DimensionMismatch { .. })
        ));
        assert_eq!(
            m.separating_groups(&[0, 2], &g),
            Err(Error::UnitOutOfRange { unit: 2, units: 2 })
        );
        assert!(InputGroups::new(&[]).is_err());
        assert!(InputGroups::new(&[("a", usize::MAX), ("b", 1)]).is_err());
        // Units with the same weights: no separating group.
        let same = som(2, 2, &[1.0, 1.0, 1.0, 1.0]);
        assert_eq!(same.separating_groups(&[0, 1], &g).unwrap(), [None, None]);
        assert_eq!(m.separating_groups(&[], &g).unwrap(), []);
    }
}
