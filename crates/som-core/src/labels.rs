//! Classification from a map: the labels that hit each unit (MiniSom's `labels_map`), the hit
//! counts (its `activation_response`), and a label predicted for a new sample by the vote of
//! the labels of its units (kohonen's prediction from a map).

use crate::activation::check_len;
use crate::error::{Error, Result};
use crate::soft::memberships;
use crate::{Dataset, Float, Membership, Som};
use std::collections::BTreeMap;

/// The labels of the samples each unit wins, with their counts: MiniSom's `labels_map`, built
/// by [`Som::labels_map`].
///
/// Each unit's labels come in the order of their first sample in the data (so a majority tie
/// goes to the label met first, as MiniSom's `Counter.most_common` breaks it).
///
/// ```
/// use som_core::{Dataset, Lattice, Som, Touzet};
///
/// let som = Som::<f64>::with_weights(
///     Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 5.0, 10.0],
/// )?;
/// let data = Dataset::new(&[0.1, 0.2, 4.9, 5.2, 5.1], 1)?;
/// let labels = som.labels_map(&data, &["a", "a", "b", "c", "c"])?;
/// assert_eq!(labels.unit(0), &[("a", 2)]);
/// assert_eq!(labels.unit(1), &[("b", 1), ("c", 2)]);
/// assert!(labels.unit(2).is_empty());
/// assert_eq!(labels.majority(1), Some(&"c"));
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabelMap<L> {
    units: Vec<Vec<(L, usize)>>,
}

impl<L> LabelMap<L> {
    /// Units of the map it was built on.
    pub fn n_units(&self) -> usize {
        self.units.len()
    }

    /// The labels that hit `unit` with their counts, in order of first occurrence; empty for a
    /// unit no sample hit or beyond the map.
    pub fn unit(&self, unit: usize) -> &[(L, usize)] {
        self.units.get(unit).map_or(&[], Vec::as_slice)
    }

    /// The most frequent label of `unit` (ties: the one met first in the data); `None` for a
    /// unit no sample hit or beyond the map.
    pub fn majority(&self, unit: usize) -> Option<&L> {
        // max_by_key keeps the last of equal maxima: scan in reverse to keep the first.
        self.unit(unit)
            .iter()
            .rev()
            .max_by_key(|(_, n)| *n)
            .map(|(l, _)| l)
    }
}

/// How [`Som::predict`] chooses a sample's label from the labels of the units.
///
/// Both fall back to the majority label of the nearest unit (in input space, by the map's
/// distance) that some label hit when the units they consult were hit by none; since a label
/// map is built from at least one sample, a prediction always has an answer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Vote {
    /// The majority label of the sample's best-matching unit (MiniSom's classification
    /// example; kohonen's prediction of a class from the winning unit).
    Majority,
    /// Each unit's labels, as fractions of its hits, weighted by the sample's membership in the
    /// unit (a [`Membership`] rule: [`Membership::inverse_distance`] for a vote weighted by the
    /// distance to the units, [`Membership::lattice_gaussian`] for the winner's lattice
    /// neighbourhood); the label of the largest total wins (ties: the first met going through
    /// the units in index order, each unit's labels in order of first occurrence).
    Weighted(Membership),
}

impl<T: Float, N> Som<T, N> {
    /// How many samples each unit wins: MiniSom's `activation_response`, in unit order
    /// ([`hit_counts`](Som::hit_counts) under MiniSom's name).
    ///
    /// ```
    /// use som_core::{Dataset, Lattice, Som, Touzet};
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 1, Touzet::default().into(), &[0.0, 1.0])?;
    /// let data = Dataset::new(&[0.1, 0.2, 0.9], 1)?;
    /// assert_eq!(som.activation_response(&data)?, vec![2, 1]);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
    pub fn activation_response(&self, data: &Dataset<'_, T>) -> Result<Vec<usize>> {
        self.hit_counts(data)
    }

    /// The labels that hit each unit, with counts: sample i of `data` carries `labels[i]`
    /// (MiniSom's `labels_map`). Cost O(samples x units x dim + samples log labels).
    ///
    /// See [`LabelMap`] for an example.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's,
    /// [`Error::LengthMismatch`] unless there is one label per sample.
    pub fn labels_map<L: Ord + Clone>(
        &self,
        data: &Dataset<'_, T>,
        labels: &[L],
    ) -> Result<LabelMap<L>> {
        check_len("labels", data.n_samples(), labels.len())?;
        // Per unit: label -> (first sample, count); then ordered by first sample.
        let mut seen: Vec<BTreeMap<&L, (usize, usize)>> = vec![BTreeMap::new(); self.n_units()];
        for (i, (c, l)) in self.quantize_all(data)?.into_iter().zip(labels).enumerate() {
            seen[c].entry(l).or_insert((i, 0)).1 += 1;
        }
        let units = seen
            .into_iter()
            .map(|m| {
                let mut v: Vec<_> = m.into_iter().map(|(l, (i, n))| (i, l.clone(), n)).collect();
                v.sort_unstable_by_key(|e| e.0);
                v.into_iter().map(|(_, l, n)| (l, n)).collect()
            })
            .collect();
        Ok(LabelMap { units })
    }

    /// The label of `x` by `vote` from `labels` (built by [`labels_map`](Som::labels_map) on
    /// this map). A sample whose units no label hit gets the majority label of the nearest unit
    /// some label hit (see [`Vote`]). Cost O(units x dim) (O(units log units) more for the
    /// fall-back), O(units) memory for a weighted vote.
    ///
    /// ```
    /// use som_core::{Dataset, Lattice, Membership, Som, Touzet, Vote};
    ///
    /// let som = Som::<f64>::with_weights(
    ///     Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 5.0, 10.0],
    /// )?;
    /// let data = Dataset::new(&[0.1, 4.9, 5.2, 5.1], 1)?;
    /// let labels = som.labels_map(&data, &["a", "b", "c", "c"])?;
    /// assert_eq!(som.predict(&[0.4], &labels, Vote::Majority)?, &"a");
    /// // Unit 2 was hit by no label: its nearest labelled unit (1) answers.
    /// assert_eq!(som.predict(&[9.0], &labels, Vote::Majority)?, &"c");
    /// // 2.4 is nearer 0 (all "a") than 5 (2/3 "c"): weights 1/2.4 and 1/2.6.
    /// let by_distance = Vote::Weighted(Membership::inverse_distance(1.0, 2)?);
    /// assert_eq!(som.predict(&[2.4], &labels, by_distance)?, &"a");
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// The errors of [`best_matching_unit`](Som::best_matching_unit) for `x`;
    /// [`Error::LengthMismatch`] for a label map of another number of units;
    /// [`Error::InvalidParameter`] (named `k`) for an inverse-distance rule over more units
    /// than the map has; [`Error::EmptyData`] for a label map no sample hit (not one
    /// [`labels_map`](Som::labels_map) builds).
    pub fn predict<'l, L: Ord>(
        &self,
        x: &[T],
        labels: &'l LabelMap<L>,
        vote: Vote,
    ) -> Result<&'l L> {
        check_len("label map", self.n_units(), labels.n_units())?;
        self.check_sample(x)?;
        let winner = match vote {
            Vote::Majority => self.winner_unchecked(x),
            Vote::Weighted(rule) => {
                rule.check_units(self.n_units())?;
                let mut m = vec![0.0; self.n_units()];
                let c = memberships(self, rule, x, &mut m)?;
                if let Some(l) = weighted_vote(labels, &m) {
                    return Ok(l);
                }
                c
            }
        };
        if let Some(l) = labels.majority(winner) {
            return Ok(l);
        }
        self.k_best_unchecked(x, self.n_units())
            .into_iter()
            .find_map(|u| labels.majority(u))
            .ok_or(Error::EmptyData { needed: 1 })
    }
}

/// The label of the largest membership-weighted share of hits, or `None` when every unit with
/// a membership above 0 is unlabelled.
fn weighted_vote<'l, L: Ord>(labels: &'l LabelMap<L>, m: &[f64]) -> Option<&'l L> {
    // label -> (order first met, total weight)
    let mut score: BTreeMap<&L, (usize, f64)> = BTreeMap::new();
    for (u, &w) in m.iter().enumerate() {
        let unit = labels.unit(u);
        let hits: usize = unit.iter().map(|(_, n)| n).sum();
        if w <= 0.0 || hits == 0 {
            continue;
        }
        for (l, n) in unit {
            let next = score.len();
            score.entry(l).or_insert((next, 0.0)).1 += w * (*n as f64 / hits as f64);
        }
    }
    // Totals are finite (memberships in [0, 1], shares in [0, 1]); ties go to the first met.
    score
        .into_iter()
        .max_by(|a, b| (a.1).1.total_cmp(&(b.1).1).then((b.1).0.cmp(&(a.1).0)))
        .map(|(l, _)| l)
}
