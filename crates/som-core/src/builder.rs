//! [`SomBuilder`]: a map from named parameters, every one checked at [`build`](SomBuilder::build).

use crate::error::{Error, Result};
use crate::{
    AnyNeighborhood, Boundary, Dataset, Distance, Float, Lattice, Neighborhood, Som, Topology,
};
use rand::Rng;

/// How a [`SomBuilder`] sets the initial weights (each is the `Som::init_*` method of the same
/// name, with the same results for the same rng).
enum Init<'a, T: Float> {
    Zeros,
    Uniform(&'a Dataset<'a, T>, &'a mut dyn Rng),
    RandomSamples(&'a Dataset<'a, T>, &'a mut dyn Rng),
    Pca(&'a Dataset<'a, T>),
    PcaSubspace(&'a Dataset<'a, T>, usize),
    Weights(&'a [T]),
}

/// A [`Som`] from named parameters: [`Som::builder`], one method per parameter, then
/// [`build`](Self::build), which checks them all and initializes the weights.
///
/// Required: [`rows`](Self::rows) and [`cols`](Self::cols) (or a whole
/// [`lattice`](Self::lattice)), [`dim`](Self::dim) and [`neighborhood`](Self::neighborhood).
/// Defaults: a rectangular, planar lattice, the Euclidean distance, all weights zero.
///
/// ```
/// use som_core::{Dataset, Distance, Gaussian, Som, Topology};
///
/// let rows: Vec<[f64; 3]> = (0..60).map(|i| [i as f64, (i % 7) as f64, (i % 3) as f64]).collect();
/// let data = Dataset::from_rows(&rows)?;
/// let steps = 600;
/// let mut som = Som::<f64>::builder()
///     .rows(6)
///     .cols(8)
///     .topology(Topology::Hexagonal)
///     .dim(3)
///     .neighborhood(Gaussian::minisom(1.5, 0.5, steps)?)
///     .distance(Distance::Euclidean)
///     .init_pca(&data)
///     .build()?;
/// som.train_ordered(&data, steps)?;
/// assert_eq!((som.lattice().rows(), som.lattice().cols(), som.dim()), (6, 8, 3));
///
/// // Every parameter is checked at build time, not at the first step.
/// let err = Som::<f64>::builder().rows(6).cols(0).dim(3).neighborhood(Gaussian::minisom(1.5, 0.5, steps)?).build();
/// assert!(err.is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use = "a builder does nothing until build() is called"]
pub struct SomBuilder<'a, T: Float, N = AnyNeighborhood> {
    rows: Option<usize>,
    cols: Option<usize>,
    topology: Topology,
    boundary: Boundary,
    dim: Option<usize>,
    neighborhood: Option<N>,
    distance: Distance,
    init: Init<'a, T>,
}

impl<T: Float, N: std::fmt::Debug> std::fmt::Debug for SomBuilder<'_, T, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let init = match self.init {
            Init::Zeros => "zeros",
            Init::Uniform(..) => "uniform",
            Init::RandomSamples(..) => "random samples",
            Init::Pca(_) => "pca",
            Init::PcaSubspace(..) => "pca subspace",
            Init::Weights(_) => "weights",
        };
        f.debug_struct("SomBuilder")
            .field("rows", &self.rows)
            .field("cols", &self.cols)
            .field("topology", &self.topology)
            .field("boundary", &self.boundary)
            .field("dim", &self.dim)
            .field("neighborhood", &self.neighborhood)
            .field("distance", &self.distance)
            .field("init", &init)
            .finish()
    }
}

impl<T: Float, N> Som<T, N> {
    /// A [`SomBuilder`]: the map from named parameters, checked at `build`.
    ///
    /// ```
    /// use som_core::{Som, Touzet};
    /// let som = Som::<f32>::builder().rows(3).cols(4).dim(2).neighborhood(Touzet::default()).build()?;
    /// assert_eq!(som.n_units(), 12);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    pub fn builder<'a>() -> SomBuilder<'a, T, N> {
        SomBuilder {
            rows: None,
            cols: None,
            topology: Topology::Rectangular,
            boundary: Boundary::Planar,
            dim: None,
            neighborhood: None,
            distance: Distance::Euclidean,
            init: Init::Zeros,
        }
    }
}

impl<'a, T: Float, N> SomBuilder<'a, T, N> {
    /// The number of rows of the lattice (MiniSom's `x`), at least 1.
    pub fn rows(mut self, rows: usize) -> Self {
        self.rows = Some(rows);
        self
    }

    /// The number of columns of the lattice (MiniSom's `y`), at least 1.
    pub fn cols(mut self, cols: usize) -> Self {
        self.cols = Some(cols);
        self
    }

    /// Rectangular (the default) or hexagonal.
    pub fn topology(mut self, topology: Topology) -> Self {
        self.topology = topology;
        self
    }

    /// Planar (the default) or toroidal.
    pub fn boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }

    /// Rows, columns, topology and boundary of an existing lattice.
    pub fn lattice(mut self, lattice: Lattice) -> Self {
        self.rows = Some(lattice.rows());
        self.cols = Some(lattice.cols());
        self.topology = lattice.topology();
        self.boundary = lattice.boundary();
        self
    }

    /// The dimension of the weight vectors and of the samples, at least 1.
    pub fn dim(mut self, dim: usize) -> Self {
        self.dim = Some(dim);
        self
    }

    /// The neighbourhood h_ci(t), which holds the learning rate (this crate's neighbourhoods
    /// convert into the default [`AnyNeighborhood`]).
    pub fn neighborhood(mut self, neighborhood: impl Into<N>) -> Self {
        self.neighborhood = Some(neighborhood.into());
        self
    }

    /// The distance that picks the winner (Euclidean by default).
    pub fn distance(mut self, distance: Distance) -> Self {
        self.distance = distance;
        self
    }

    /// Every weight 0 (the default): [`Som::init_zeros`].
    pub fn init_zeros(mut self) -> Self {
        self.init = Init::Zeros;
        self
    }

    /// Weights uniform within the data's bounds: [`Som::init_uniform`].
    pub fn init_uniform<R: Rng>(mut self, data: &'a Dataset<'a, T>, rng: &'a mut R) -> Self {
        self.init = Init::Uniform(data, rng);
        self
    }

    /// Weights copied from random samples: [`Som::init_random_samples`].
    pub fn init_random_samples<R: Rng>(mut self, data: &'a Dataset<'a, T>, rng: &'a mut R) -> Self {
        self.init = Init::RandomSamples(data, rng);
        self
    }

    /// Weights on the plane of the first two principal components: [`Som::init_pca`].
    pub fn init_pca(mut self, data: &'a Dataset<'a, T>) -> Self {
        self.init = Init::Pca(data);
        self
    }

    /// [`init_pca`](Self::init_pca) by subspace iteration, for any dimension:
    /// [`Som::init_pca_subspace`].
    pub fn init_pca_subspace(mut self, data: &'a Dataset<'a, T>, iterations: usize) -> Self {
        self.init = Init::PcaSubspace(data, iterations);
        self
    }

    /// The given weights, unit by unit (`rows * cols * dim` values, all finite):
    /// [`Som::set_weights`].
    pub fn weights(mut self, weights: &'a [T]) -> Self {
        self.init = Init::Weights(weights);
        self
    }
}

impl<T: Float, N: Neighborhood> SomBuilder<'_, T, N> {
    /// Checks every parameter and builds the map with its initial weights.
    ///
    /// # Errors
    ///
    /// [`Error::MissingParameter`] if `rows`, `cols`, `dim` or `neighborhood` was not given;
    /// the lattice's errors ([`Error::EmptyLattice`], [`Error::LatticeTooLarge`],
    /// [`Error::OddHexagonalTorus`]); [`Error::ZeroDimension`], [`Error::MapTooLarge`];
    /// [`Error::InvalidParameter`] from the neighbourhood's
    /// [`check_parameters`](Neighborhood::check_parameters); and those of the chosen `init_*`
    /// (data of another dimension, too few samples, weights of the wrong shape or not finite).
    pub fn build(self) -> Result<Som<T, N>> {
        let missing = |name| Error::MissingParameter { name };
        let rows = self.rows.ok_or(missing("rows"))?;
        let cols = self.cols.ok_or(missing("cols"))?;
        let dim = self.dim.ok_or(missing("dim"))?;
        let neighborhood = self.neighborhood.ok_or(missing("neighborhood"))?;
        let lattice = Lattice::new(rows, cols, self.topology, self.boundary)?;
        neighborhood.check_parameters()?;
        let mut som = Som::new(lattice, dim, neighborhood)?.with_distance(self.distance);
        match self.init {
            Init::Zeros => {}
            Init::Uniform(data, rng) => som.init_uniform(data, rng)?,
            Init::RandomSamples(data, rng) => som.init_random_samples(data, rng)?,
            Init::Pca(data) => som.init_pca(data)?,
            Init::PcaSubspace(data, iterations) => som.init_pca_subspace(data, iterations)?,
            Init::Weights(weights) => som.set_weights(weights)?,
        }
        Ok(som)
    }
}
