//! Several sensors in one map: named blocks (layers) of the input, each with its own weight and
//! distance, per-dimension weights inside a block, and any user-supplied distance through
//! [`UnitDistance`]. The definitions are on [`Layers`].

use crate::error::{Error, Result};
use crate::{BatchAccumulator, Dataset, FixedPointScale, Float, Neighborhood, Som};
use std::sync::Arc;

/// A dissimilarity between a sample (or a block of it) and a unit's weights, for the winner
/// search: smaller is nearer. A NaN counts as farther than any number (never chosen unless
/// every unit's is NaN). Implemented by [`Distance`](crate::Distance), [`BlockDistance`],
/// [`Layers`] and any `Fn(&[T], &[T]) -> f64`.
///
/// ```
/// use som_core::{Lattice, Som, Touzet, UnitDistance};
///
/// // A user distance: the number of components more than 0.5 apart (a Hamming distance).
/// let hamming = |x: &[f64], w: &[f64]| x.iter().zip(w).filter(|(a, b)| (*a - *b).abs() > 0.5).count() as f64;
/// assert_eq!(hamming.distance(&[0.0, 1.0], &[1.0, 1.0]), 1.0);
/// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &[0.0, 0.0, 1.0, 1.0])?;
/// assert_eq!(som.best_matching_unit_by(&[0.9, 0.8], &hamming)?, 1);
/// # Ok::<(), som_core::Error>(())
/// ```
pub trait UnitDistance<T> {
    /// The distance between `x` and `w` (equally long).
    fn distance(&self, x: &[T], w: &[T]) -> f64;

    /// Checks that the distance can compare vectors of dimension `dim` (every map method
    /// taking a distance calls it first). Any dimension by default.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if the distance is for another dimension ([`Layers`]:
    /// the sum of its blocks' lengths).
    fn check_dim(&self, dim: usize) -> Result<()> {
        let _ = dim;
        Ok(())
    }
}

impl<T: Float> UnitDistance<T> for crate::Distance {
    fn distance(&self, x: &[T], w: &[T]) -> f64 {
        self.between(x, w)
    }
}

impl<T, F: Fn(&[T], &[T]) -> f64> UnitDistance<T> for F {
    fn distance(&self, x: &[T], w: &[T]) -> f64 {
        self(x, w)
    }
}

/// The built-in distances of a block, kohonen's `dist.fcts` for numeric data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum BlockDistance {
    /// sum_k (x_k - w_k)^2: kohonen's "sumofsquares", its default for numeric layers.
    #[default]
    SumOfSquares,
    /// sqrt(sum_k (x_k - w_k)^2): kohonen's "euclidean".
    Euclidean,
    /// sum_k |x_k - w_k|: kohonen's "manhattan".
    Manhattan,
}

impl BlockDistance {
    /// The distance with per-dimension weights v (all 1 when `None`): sum_k v_k (x_k - w_k)^2,
    /// its root, or sum_k v_k |x_k - w_k|.
    ///
    /// ```
    /// use som_core::BlockDistance;
    /// let (x, w) = ([1.0f64, 3.0], [0.0, 1.0]);
    /// assert_eq!(BlockDistance::SumOfSquares.weighted(&x, &w, None), 5.0);
    /// assert_eq!(BlockDistance::SumOfSquares.weighted(&x, &w, Some(&[2.0, 0.5])), 4.0);
    /// assert_eq!(BlockDistance::Manhattan.weighted(&x, &w, Some(&[2.0, 0.5])), 3.0);
    /// ```
    pub fn weighted<T: Float>(self, x: &[T], w: &[T], dim_weights: Option<&[f64]>) -> f64 {
        let diffs = x.iter().zip(w).map(|(a, b)| a.as_f64() - b.as_f64());
        let term = |d: f64| match self {
            BlockDistance::Manhattan => d.abs(),
            BlockDistance::SumOfSquares | BlockDistance::Euclidean => d * d,
        };
        let sum: f64 = match dim_weights {
            None => diffs.map(term).sum(),
            Some(v) => diffs.zip(v).map(|(d, v)| v * term(d)).sum(),
        };
        match self {
            BlockDistance::Euclidean => sum.sqrt(),
            BlockDistance::SumOfSquares | BlockDistance::Manhattan => sum,
        }
    }
}

impl<T: Float> UnitDistance<T> for BlockDistance {
    fn distance(&self, x: &[T], w: &[T]) -> f64 {
        self.weighted(x, w, None)
    }
}

/// How one block compares a sample with a unit.
#[derive(Clone)]
enum Kind<T> {
    Builtin(BlockDistance, Option<Vec<f64>>),
    Custom(Arc<dyn UnitDistance<T> + Send + Sync>),
}

/// One named block of the input: its length, its weight u (1 unless set) and its distance.
///
/// ```
/// use som_core::{BlockDistance, Layer};
/// let sonar = Layer::<f64>::new("sonar", 8, BlockDistance::SumOfSquares).weight(2.0);
/// let bumpers = Layer::<f64>::new("bumpers", 2, BlockDistance::Manhattan)
///     .dimension_weights(vec![1.0, 0.5]);
/// assert_eq!((sonar.name(), sonar.len()), ("sonar", 8));
/// assert_eq!(bumpers.user_weight(), 1.0);
/// ```
#[derive(Clone)]
pub struct Layer<T> {
    name: String,
    len: usize,
    weight: f64,
    kind: Kind<T>,
    /// Dimension weights were given to a custom distance (refused by [`Layers::new`]).
    misused: bool,
}

impl<T> std::fmt::Debug for Layer<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut d = f.debug_struct("Layer");
        d.field("name", &self.name)
            .field("len", &self.len)
            .field("weight", &self.weight);
        match &self.kind {
            Kind::Builtin(b, v) => d.field("distance", b).field("dimension_weights", v),
            Kind::Custom(_) => d.field("distance", &"custom"),
        };
        d.finish()
    }
}

impl<T> Layer<T> {
    /// A block of `len` components compared by a built-in distance, weight 1.
    pub fn new(name: impl Into<String>, len: usize, distance: BlockDistance) -> Self {
        Self {
            name: name.into(),
            len,
            weight: 1.0,
            kind: Kind::Builtin(distance, None),
            misused: false,
        }
    }

    /// A block of `len` components compared by a user-supplied distance, weight 1.
    pub fn custom(
        name: impl Into<String>,
        len: usize,
        distance: impl UnitDistance<T> + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: name.into(),
            len,
            weight: 1.0,
            kind: Kind::Custom(Arc::new(distance)),
            misused: false,
        }
    }

    /// The same block with user weight `weight` (kohonen's `user.weights`; checked by
    /// [`Layers::new`]: finite and > 0).
    pub fn weight(mut self, weight: f64) -> Self {
        self.weight = weight;
        self
    }

    /// The same block with a weight per component inside its built-in distance (checked by
    /// [`Layers::new`]: `len` of them, finite and >= 0, for a built-in distance only).
    pub fn dimension_weights(mut self, weights: Vec<f64>) -> Self {
        if let Kind::Builtin(b, _) = self.kind {
            self.kind = Kind::Builtin(b, Some(weights));
        } else {
            self.misused = true;
        }
        self
    }

    /// The block's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of components.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the block has no component (never, once checked by [`Layers::new`]).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The user weight u.
    pub fn user_weight(&self) -> f64 {
        self.weight
    }

    fn block_distance(&self, x: &[T], w: &[T]) -> f64
    where
        T: Float,
    {
        match &self.kind {
            Kind::Builtin(b, v) => b.weighted(x, w, v.as_deref()),
            Kind::Custom(d) => d.distance(x, w),
        }
    }
}

/// Several sensors in one map: the blocks of the input and the weights of their distances.
///
/// The winner is the unit minimising the weighted sum of the blocks' distances,
///
/// D(x, w) = sum_l W_l d_l(x_l, w_l),
///
/// as in the R package kohonen's `supersom` (3.0: `FindBestMatchingUnit` sums
/// `weights[l] * distance_l` over the layers). Its weights W_l follow kohonen's definition:
/// the user's weights u_l divided by their sum, and, with `normalizeDataLayers = TRUE` (its
/// default), times distance weights that put the layers on one scale,
///
/// W_l = u_l c_l / sum_m u_m c_m, with c_l = 1 / (mean distance d_l between the rows of the
/// initial codebook),
///
/// which [`Layers::normalize_on`] computes ([`Layers::new`] leaves c_l = 1, kohonen's
/// `normalizeDataLayers = FALSE`). kohonen's default block distance is the sum of squares
/// ([`BlockDistance::SumOfSquares`]), not its root. Training moves every component by eq. 2
/// with the winner so found, as kohonen's online and batch supersom do; the map's own
/// [`Distance`](crate::Distance) plays no part in these methods, and the plain methods
/// (`step`, `train_*`, `best_matching_unit`) keep their own code and speed.
///
/// The blocks are in input order; [`Layers::weights`] gives the W_l.
/// With feature `serde`, layers whose blocks use built-in distances save and load (a loaded
/// file is checked as [`Layers::new`] checks, its distance weights finite and > 0); saving a
/// custom distance is an error.
///
/// ```
/// use som_core::{BlockDistance, Layer, Layers, UnitDistance};
///
/// let layers = Layers::new(vec![
///     Layer::<f64>::new("sonar", 3, BlockDistance::SumOfSquares).weight(3.0),
///     Layer::new("bumpers", 1, BlockDistance::Manhattan),
/// ])?;
/// assert_eq!(layers.dim(), 4);
/// assert_eq!(layers.weights(), &[0.75, 0.25]); // u / sum u
/// // 0.75 * (1 + 4 + 0) + 0.25 * |1 - 0|
/// assert_eq!(layers.distance(&[1.0, 2.0, 0.0, 1.0], &[0.0; 4]), 4.0);
/// assert_eq!(layers.block("bumpers", &[1.0, 2.0, 0.0, 1.0]), Some(&[1.0][..]));
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Layers<T> {
    layers: Vec<Layer<T>>,
    offsets: Vec<usize>,
    dim: usize,
    distance_weights: Vec<f64>,
    weights: Vec<f64>,
}

/// An invalid-parameter error about the layers.
fn invalid(name: &'static str, value: f64, expected: &'static str) -> Error {
    somrl_traits::InvalidParameter::new(name, value, expected).into()
}

impl<T: Float> Layers<T> {
    /// The blocks in input order, with kohonen's weights W_l = u_l / sum u (no
    /// normalization of the layers' scales: call [`normalize_on`](Self::normalize_on) for
    /// kohonen's default).
    ///
    /// # Errors
    ///
    /// [`Error::EmptyData`] for no blocks; [`Error::InvalidParameter`] for a block of length
    /// 0 ("layer length"), two blocks of one name ("layer names", the index of the second),
    /// a user weight that is not finite and > 0 ("layer weight"), dimension weights that are
    /// not `len` finite values >= 0 or that are given to a custom distance ("dimension
    /// weights"); the error of a custom distance's [`UnitDistance::check_dim`] for its
    /// block's length (a nested [`Layers`] of another dimension: [`Error::DimensionMismatch`]);
    /// [`Error::MapTooLarge`] if the lengths overflow.
    pub fn new(layers: Vec<Layer<T>>) -> Result<Self> {
        if layers.is_empty() {
            return Err(Error::EmptyData { needed: 1 });
        }
        let mut offsets = Vec::with_capacity(layers.len());
        let mut dim = 0usize;
        let mut names = std::collections::HashSet::with_capacity(layers.len());
        for (i, l) in layers.iter().enumerate() {
            if l.misused {
                return Err(invalid(
                    "dimension weights",
                    i as f64,
                    "dimension weights for a built-in block distance only",
                ));
            }
            if l.len == 0 {
                return Err(invalid("layer length", 0.0, "at least 1 component"));
            }
            // A set, not a scan of the earlier names: a crafted file of many blocks stays
            // linear.
            if !names.insert(l.name.as_str()) {
                return Err(invalid("layer names", i as f64, "distinct names"));
            }
            if !(l.weight.is_finite() && l.weight > 0.0) {
                return Err(invalid("layer weight", l.weight, "finite and > 0"));
            }
            if let Kind::Builtin(_, Some(v)) = &l.kind
                && (v.len() != l.len || v.iter().any(|v| !(v.is_finite() && *v >= 0.0)))
            {
                return Err(invalid(
                    "dimension weights",
                    v.len() as f64,
                    "one finite weight >= 0 per component of the block",
                ));
            }
            if let Kind::Custom(d) = &l.kind {
                // A custom distance made for another length (a nested `Layers`) would
                // return NaN for every unit: refused here, as the map's methods refuse it.
                d.check_dim(l.len)?;
            }
            offsets.push(dim);
            dim = dim.checked_add(l.len).ok_or(Error::MapTooLarge {
                units: 0,
                dim: usize::MAX,
            })?;
        }
        let mut out = Self {
            distance_weights: vec![1.0; layers.len()],
            weights: Vec::new(),
            layers,
            offsets,
            dim,
        };
        out.refresh_weights()?;
        Ok(out)
    }

    /// W_l = u_l c_l / sum_m u_m c_m.
    fn refresh_weights(&mut self) -> Result<()> {
        let raw: Vec<f64> = self
            .layers
            .iter()
            .zip(&self.distance_weights)
            .map(|(l, c)| l.weight * c)
            .collect();
        let total: f64 = raw.iter().sum();
        if total == f64::INFINITY && raw.iter().all(|r| r.is_finite()) {
            // Finite weights whose sum overflows: only their ratios matter, so sum them
            // relative to the largest (only here, so that other weights keep their bits).
            let top = raw.iter().fold(0.0f64, |m, r| m.max(*r));
            let rel: Vec<f64> = raw.iter().map(|r| r / top).collect();
            let rel_total: f64 = rel.iter().sum();
            self.weights = rel.iter().map(|r| r / rel_total).collect();
            return Ok(());
        }
        if !(total.is_finite() && total > 0.0) {
            return Err(invalid(
                "layer weight",
                total,
                "weights whose sum is finite and > 0",
            ));
        }
        self.weights = raw.iter().map(|r| r / total).collect();
        Ok(())
    }

    /// kohonen's `normalizeDataLayers`: sets each block's distance weight c_l to 1 / the mean
    /// of its distance d_l over all pairs of rows of `rows` (kohonen uses the initial
    /// codebook: pass `som.weights_flat()` after initialization, see the example), and the
    /// weights to W_l = u_l c_l / sum_m u_m c_m. O(rows^2 x dim); kohonen takes a sample of 500
    /// rows beyond that, here the caller chooses the rows.
    ///
    /// ```
    /// use som_core::{BlockDistance, Dataset, Layer, Layers};
    ///
    /// // Block "a" spreads 10 times as far as block "b": after normalization both count alike.
    /// let rows = Dataset::new(&[0.0, 0.0, 10.0, 1.0, 20.0, 2.0], 2)?;
    /// let mut layers = Layers::new(vec![
    ///     Layer::<f64>::new("a", 1, BlockDistance::Euclidean),
    ///     Layer::new("b", 1, BlockDistance::Euclidean),
    /// ])?;
    /// layers.normalize_on(&rows)?;
    /// // Mean distances 40 / 3 and 4 / 3: c = (3 / 40, 3 / 4).
    /// assert!((layers.weights()[0] - 1.0 / 11.0).abs() < 1e-15);
    /// assert!((layers.weights()[1] - 10.0 / 11.0).abs() < 1e-15);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `rows` is not of the layers' dimension,
    /// [`Error::TooFewSamples`] for fewer than 2 rows, [`Error::InvalidParameter`] ("layer mean
    /// distance") for a block whose rows are all alike (mean distance 0 or not finite: kohonen's
    /// "non-informative layer"); the weights unchanged on error.
    pub fn normalize_on(&mut self, rows: &Dataset<'_, T>) -> Result<()> {
        if rows.dim() != self.dim {
            return Err(Error::DimensionMismatch {
                expected: self.dim,
                found: rows.dim(),
            });
        }
        let n = rows.n_samples();
        if n < 2 {
            return Err(Error::TooFewSamples {
                operation: "Layers::normalize_on",
                needed: 2,
                found: n,
            });
        }
        let pairs = (n * (n - 1) / 2) as f64;
        let mut c = Vec::with_capacity(self.layers.len());
        for (l, &o) in self.layers.iter().zip(&self.offsets) {
            let mut sum = 0.0;
            for i in 0..n {
                for j in i + 1..n {
                    let (a, b) = (rows.sample(i), rows.sample(j));
                    sum += l.block_distance(&a[o..o + l.len], &b[o..o + l.len]);
                }
            }
            let mean = sum / pairs;
            if !(mean.is_finite() && mean > 0.0) {
                return Err(invalid(
                    "layer mean distance",
                    mean,
                    "rows that differ in every block (kohonen: non-informative layer)",
                ));
            }
            c.push(1.0 / mean);
        }
        let old = std::mem::replace(&mut self.distance_weights, c);
        if let Err(e) = self.refresh_weights() {
            self.distance_weights = old;
            self.refresh_weights()?;
            return Err(e);
        }
        Ok(())
    }

    /// The total dimension: the sum of the blocks' lengths.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The blocks, in input order.
    pub fn layers(&self) -> &[Layer<T>] {
        &self.layers
    }

    /// The weights W_l that multiply the blocks' distances (they sum to 1).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The distance weights c_l (1 unless [`normalize_on`](Self::normalize_on) set them).
    pub fn distance_weights(&self) -> &[f64] {
        &self.distance_weights
    }

    /// The components of the block named `name` in `x` (`None` for no such block, or an `x`
    /// shorter than the layers' dimension).
    pub fn block<'x>(&self, name: &str, x: &'x [T]) -> Option<&'x [T]> {
        let i = self.layers.iter().position(|l| l.name == name)?;
        let o = self.offsets[i];
        x.get(o..o + self.layers[i].len)
    }

    /// Each block's distance d_l(x_l, w_l), unweighted, in block order.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] unless `x` and `w` are of the layers' dimension.
    pub fn block_distances(&self, x: &[T], w: &[T]) -> Result<Vec<f64>> {
        for v in [x, w] {
            if v.len() != self.dim {
                return Err(Error::DimensionMismatch {
                    expected: self.dim,
                    found: v.len(),
                });
            }
        }
        Ok(self
            .layers
            .iter()
            .zip(&self.offsets)
            .map(|(l, &o)| l.block_distance(&x[o..o + l.len], &w[o..o + l.len]))
            .collect())
    }
}

impl<T: Float> UnitDistance<T> for Layers<T> {
    /// sum_l W_l d_l(x_l, w_l); NaN unless `x` and `w` are of the layers' dimension.
    fn distance(&self, x: &[T], w: &[T]) -> f64 {
        if x.len() != self.dim || w.len() != self.dim {
            return f64::NAN;
        }
        self.layers
            .iter()
            .zip(&self.offsets)
            .zip(&self.weights)
            .map(|((l, &o), wl)| wl * l.block_distance(&x[o..o + l.len], &w[o..o + l.len]))
            .sum()
    }

    fn check_dim(&self, dim: usize) -> Result<()> {
        if dim == self.dim {
            Ok(())
        } else {
            Err(Error::DimensionMismatch {
                expected: dim,
                found: self.dim,
            })
        }
    }
}

impl<T: Float, N> Som<T, N> {
    /// The winner of a checked sample by `distance`: the lowest index among the least
    /// distances, a NaN counting as farther than any number.
    fn winner_by<D: UnitDistance<T> + ?Sized>(&self, x: &[T], distance: &D) -> usize {
        let (mut best, mut bd) = (0, f64::NAN);
        for (j, w) in self.weights.rows().enumerate() {
            let d = distance.distance(x, w);
            if d < bd || (bd.is_nan() && !d.is_nan()) {
                (best, bd) = (j, d);
            }
        }
        best
    }

    /// The best-matching unit of `x` by `distance` (a [`Layers`], a [`BlockDistance`], a
    /// closure...), ties to the lowest index.
    ///
    /// ```
    /// use som_core::{BlockDistance, Layer, Layers, Lattice, Som, Touzet};
    ///
    /// // Unit 0 matches the sonar block, unit 1 the bumper block.
    /// let weights = [1.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 3, Touzet::default().into(), &weights)?;
    /// let x = [1.0, 1.0, 1.0];
    /// let sonar_first = Layers::new(vec![
    ///     Layer::new("sonar", 2, BlockDistance::SumOfSquares).weight(3.0),
    ///     Layer::new("bumper", 1, BlockDistance::SumOfSquares),
    /// ])?;
    /// let bumper_first = Layers::new(vec![
    ///     Layer::new("sonar", 2, BlockDistance::SumOfSquares),
    ///     Layer::new("bumper", 1, BlockDistance::SumOfSquares).weight(3.0),
    /// ])?;
    /// assert_eq!(som.best_matching_unit_by(&x, &sonar_first)?, 0); // 0.25 * 1 vs 0.75 * 2
    /// assert_eq!(som.best_matching_unit_by(&x, &bumper_first)?, 1); // 0.75 * 1 vs 0.25 * 2
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`best_matching_unit`](Self::best_matching_unit), and those of
    /// [`UnitDistance::check_dim`] (a [`Layers`] of another dimension; so for every method
    /// taking a distance).
    pub fn best_matching_unit_by<D: UnitDistance<T> + ?Sized>(
        &self,
        x: &[T],
        distance: &D,
    ) -> Result<usize> {
        self.check_sample(x)?;
        distance.check_dim(self.dim)?;
        Ok(self.winner_by(x, distance))
    }

    /// The best-matching unit by `distance` of every sample.
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] if `data`'s dimension is not the map's.
    pub fn quantize_all_by<D: UnitDistance<T> + ?Sized>(
        &self,
        data: &Dataset<'_, T>,
        distance: &D,
    ) -> Result<Vec<usize>> {
        self.check_data(data)?;
        distance.check_dim(self.dim)?;
        Ok(data
            .samples()
            .map(|x| self.winner_by(x, distance))
            .collect())
    }
}

impl<T: Float, N: Neighborhood> Som<T, N> {
    /// One online step of eq. 2 with the winner chosen by `distance`: every component of
    /// every unit moves by h_ci(t) (x - m_i), as kohonen's supersom does. Returns the winner.
    ///
    /// # Errors
    ///
    /// As [`step`](Self::step).
    pub fn step_by<D: UnitDistance<T> + ?Sized>(
        &mut self,
        x: &[T],
        t: u64,
        distance: &D,
    ) -> Result<usize> {
        self.check_sample(x)?;
        distance.check_dim(self.dim)?;
        let c = self.winner_by(x, distance);
        self.update(x, c, t)?;
        Ok(c)
    }

    /// Online training in order (sample t mod N at step t, t from 0) with winners by
    /// `distance`.
    ///
    /// ```
    /// use som_core::{BlockDistance, Dataset, Gaussian, Layer, Layers, Som};
    ///
    /// // Four sonar beams in metres and two bumpers, 0 or 1: kohonen's normalization puts
    /// // the two blocks on one scale.
    /// let rows: Vec<[f64; 6]> = (0..200)
    ///     .map(|i| {
    ///         let d = (i % 20) as f64 * 0.1;
    ///         [d, d * 0.9, d * 1.1, 2.0 - d, (i % 2) as f64, (i % 3 == 0) as u8 as f64]
    ///     })
    ///     .collect();
    /// let data = Dataset::from_rows(&rows)?;
    /// let mut som = Som::<f64>::builder()
    ///     .rows(5).cols(5).dim(6)
    ///     .neighborhood(Gaussian::minisom(1.5, 0.5, 2000)?)
    ///     .init_pca(&data)
    ///     .build()?;
    /// let mut layers = Layers::new(vec![
    ///     Layer::new("sonar", 4, BlockDistance::SumOfSquares),
    ///     Layer::new("bumpers", 2, BlockDistance::Manhattan).weight(0.5),
    /// ])?;
    /// layers.normalize_on(&Dataset::new(&som.weights_flat(), 6)?)?;
    /// som.train_ordered_by(&data, 2000, &layers)?;
    /// let units = som.quantize_all_by(&data, &layers)?;
    /// assert!(units.iter().collect::<std::collections::HashSet<_>>().len() > 5);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`train_ordered`](Self::train_ordered).
    pub fn train_ordered_by<D: UnitDistance<T> + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        steps: u64,
        distance: &D,
    ) -> Result<()> {
        self.check_data(data)?;
        distance.check_dim(self.dim)?;
        let n = data.n_samples() as u64;
        for t in 0..steps {
            let x = data.sample((t % n) as usize);
            let c = self.winner_by(x, distance);
            self.update(x, c, t)?;
        }
        Ok(())
    }

    /// Online training in shuffled passes drawn from `rng` (the order of
    /// [`train_shuffled`](Self::train_shuffled)) with winners by `distance`.
    ///
    /// # Errors
    ///
    /// As [`train_shuffled`](Self::train_shuffled).
    pub fn train_shuffled_by<D: UnitDistance<T> + ?Sized, R: rand::Rng + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        steps: u64,
        rng: &mut R,
        distance: &D,
    ) -> Result<()> {
        self.check_data(data)?;
        distance.check_dim(self.dim)?;
        for (t, i) in (0..steps).zip(crate::som::shuffled_passes(data.n_samples(), 0, steps, rng)) {
            let x = data.sample(i);
            let c = self.winner_by(x, distance);
            self.update(x, c, t)?;
        }
        Ok(())
    }
}

impl<T: Float, N: Neighborhood + Sync> Som<T, N> {
    /// Kohonen's batch map for `epochs` epochs (epoch e with the neighbourhood at step e) with
    /// winners by `distance`: the exact fixed-point accumulation of
    /// [`train_batch`](Self::train_batch), so the same bits for any number of threads.
    ///
    /// # Errors
    ///
    /// As [`train_batch`](Self::train_batch).
    pub fn train_batch_by<D: UnitDistance<T> + ?Sized>(
        &mut self,
        data: &Dataset<'_, T>,
        epochs: u64,
        distance: &D,
    ) -> Result<()> {
        self.check_data(data)?;
        distance.check_dim(self.dim)?;
        let mut acc = BatchAccumulator::new(self, FixedPointScale::from_data(data))?;
        acc.check_range(data)?;
        let mut buffers = crate::batch::Buffers::default();
        for e in 0..epochs {
            acc.clear();
            let winners: Vec<usize> = data
                .samples()
                .map(|x| self.winner_by(x, distance))
                .collect();
            // SAFETY: `check_range` accepted `data` for this accumulator above.
            unsafe { acc.add_with_winners(data, &winners)? };
            self.apply_batch_in(&acc, e, &mut buffers)?;
        }
        Ok(())
    }
}

impl BatchAccumulator {
    /// Adds every sample of `data` (already range-checked) to the sum and count of the unit
    /// `winners` gives it.
    ///
    /// # Safety
    /// `check_range` accepts `data` for this accumulator (the sums' conversions rely on it).
    unsafe fn add_with_winners<T: Float>(
        &mut self,
        data: &Dataset<'_, T>,
        winners: &[usize],
    ) -> Result<()> {
        let dim = self.dim;
        let mut sums = vec![0i128; self.sums.len()];
        let mut counts = vec![0u64; self.counts.len()];
        for (x, &c) in data.samples().zip(winners) {
            // SAFETY: this function's contract.
            unsafe {
                crate::batch::add_scaled(&mut sums[c * dim..(c + 1) * dim], x, &self.multipliers)
            };
            counts[c] += 1;
        }
        crate::batch::add_exactly(&mut self.sums, &mut self.counts, &sums, &counts)
    }
}

#[cfg(test)]
mod tests;

#[cfg(feature = "serde")]
mod serde_impl;
