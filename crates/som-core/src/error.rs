//! The error type of this crate.

/// Everything that can go wrong when building, training or querying a map.
///
/// Every variant says what was wrong and what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A lattice with zero rows or zero columns.
    #[error("lattice of {rows} x {cols} units: expected at least 1 row and 1 column")]
    EmptyLattice {
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        cols: usize,
    },
    /// A lattice too large to index.
    #[error(
        "lattice of {rows} x {cols} units is too large: expected at most 2^32 units whose weights fit in memory"
    )]
    LatticeTooLarge {
        /// Rows asked for.
        rows: usize,
        /// Columns asked for.
        cols: usize,
    },
    /// A map whose codebook (units x dimension weights, rows padded to 16 values) cannot be
    /// allocated.
    #[error(
        "a map of {units} units x dimension {dim} is too large: expected units x dim weights \
         that fit in memory (at most isize::MAX bytes, and an allocation that succeeds)"
    )]
    MapTooLarge {
        /// Units of the lattice.
        units: usize,
        /// The dimension asked for.
        dim: usize,
    },
    /// A hexagonal torus with an odd number of rows cannot close its seam.
    #[error(
        "a toroidal hexagonal lattice needs an even number of rows to wrap, got {rows}: \
         use an even row count or a planar boundary"
    )]
    OddHexagonalTorus {
        /// Rows asked for.
        rows: usize,
    },
    /// A required parameter of a [`SomBuilder`](crate::SomBuilder) that was not given.
    #[error("parameter `{name}` was not given: expected a call to SomBuilder::{name} before build")]
    MissingParameter {
        /// The builder method that sets it.
        name: &'static str,
    },
    /// A map or data set with vectors of dimension zero.
    #[error("dimension 0: expected vectors of at least one component")]
    ZeroDimension,
    /// A data set without samples.
    #[error("empty data: expected at least {needed} sample(s)")]
    EmptyData {
        /// How many samples the operation needs.
        needed: usize,
    },
    /// A vector of the wrong length.
    #[error("vector of length {found}: expected {expected} (the map's dimension)")]
    DimensionMismatch {
        /// The map's dimension.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// Row `row` of a data set has a different length from the first row.
    #[error("row {row} has length {found}: expected {expected} like the first row")]
    RaggedRows {
        /// The offending row.
        row: usize,
        /// The first row's length.
        expected: usize,
        /// This row's length.
        found: usize,
    },
    /// A flat buffer whose length is not a multiple of the dimension.
    #[error("flat data of length {len} is not a whole number of rows of dimension {dim}")]
    PartialRow {
        /// The buffer's length.
        len: usize,
        /// The dimension.
        dim: usize,
    },
    /// A parameter out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// A NaN or infinite value in an input vector, data set or set of weights (`what` is
    /// "sample", "data" or "weights", `index` the flat position of the value).
    #[error(transparent)]
    NonFinite(#[from] somrl_traits::NonFinite),
    /// Given weights whose shape does not match the lattice and dimension.
    #[error("weights hold {found} values: expected {expected} ({units} units x dimension {dim})")]
    WeightShape {
        /// The number of values expected.
        expected: usize,
        /// The number given.
        found: usize,
        /// Units of the lattice.
        units: usize,
        /// The map's dimension.
        dim: usize,
    },
    /// A unit index beyond the lattice.
    #[error("unit {unit} is out of range: the lattice has {units} units")]
    UnitOutOfRange {
        /// The index given.
        unit: usize,
        /// Units of the lattice.
        units: usize,
    },
    /// An operation needing more samples than given.
    #[error("{operation} needs at least {needed} samples, got {found}")]
    TooFewSamples {
        /// What was asked.
        operation: &'static str,
        /// How many it needs.
        needed: usize,
        /// How many were given.
        found: usize,
    },
    /// A batch accumulator used with a map, scale or data it was not made for.
    #[error("batch accumulator mismatch: {0}")]
    AccumulatorMismatch(&'static str),
    /// A data value too large for the batch accumulator's fixed-point scale.
    #[error(
        "value {value} in dimension {dim} exceeds the accumulator's range {limit}: \
         build the scale from all the data (FixedPointScale::from_data / merge)"
    )]
    OutOfScale {
        /// The value.
        value: f64,
        /// Its dimension.
        dim: usize,
        /// The largest magnitude the scale accepts.
        limit: f64,
    },
    /// An update or initialization whose result would not be finite in the map's float type
    /// (it is not applied: the map keeps its weights).
    #[error(
        "the update would make weight {index} of unit {unit} non-finite ({value}): expected \
         samples, weights and neighbourhood values h whose combination stays within the float \
         type's range; the map is unchanged"
    )]
    NonFiniteUpdate {
        /// The unit.
        unit: usize,
        /// The component.
        index: usize,
        /// The value it would have got.
        value: f64,
    },
    /// The table a batch update keeps for a neighbourhood that does not factorize along the
    /// lattice's axes (every neighbourhood but a Gaussian on a rectangular lattice): one value of
    /// h, 8 bytes, for every unit and every unit that won something. Nothing is changed.
    #[error(
        "the batch update's neighbourhood table of {units} units x {hits} units that won          something is too large to allocate (8 bytes a value): expected fewer units, or a          Gaussian on a rectangular lattice, whose update needs no table"
    )]
    NeighborhoodTableTooLarge {
        /// Units of the lattice.
        units: usize,
        /// Units that won a sample this epoch.
        hits: usize,
    },
    /// A buffer or list of the wrong length given with a map (an output buffer with one value
    /// per unit, labels with one per sample).
    #[error("{what} of length {found}: expected {expected}")]
    LengthMismatch {
        /// What it is: "activation buffer", "membership buffer", "labels".
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A mask of presence whose length is not that of the values it marks.
    #[error("a mask of {mask} flags for {values} values: expected one flag per value")]
    MaskShape {
        /// The number of values.
        values: usize,
        /// The number of flags.
        mask: usize,
    },
    /// A sample with more missing components than the fraction allowed (kohonen's
    /// `maxNA.fraction`).
    #[error(
        "sample {sample} misses {missing} of its {dim} components: expected at most a fraction \
         {max_fraction} missing (the data set's max_missing_fraction)"
    )]
    TooManyMissing {
        /// The sample's index (0 for a single sample).
        sample: usize,
        /// How many of its components are missing.
        missing: usize,
        /// The dimension.
        dim: usize,
        /// The largest fraction allowed.
        max_fraction: f64,
    },
    /// Any other error of a schedule or of somrl-traits (a schedule's parameter errors become
    /// [`Error::InvalidParameter`], see the `From` impl).
    #[error(transparent)]
    Schedule(somrl_traits::Error),
}

/// A schedule's error: its parameter and non-finite errors become this crate's
/// [`Error::InvalidParameter`] and [`Error::NonFinite`] (so that a parameter error reads and
/// matches the same whichever constructor found it), anything else [`Error::Schedule`].
///
/// ```
/// use som_core::Error;
/// let e: Error = somrl_traits::Constant::new(-1.0).unwrap_err().into();
/// assert!(matches!(e, Error::InvalidParameter(p) if p.name == "value"));
/// ```
impl From<somrl_traits::Error> for Error {
    fn from(e: somrl_traits::Error) -> Self {
        e.lift(Self::Schedule)
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that every value is finite; `what` names the input in the error. The generic-float
/// form of [`somrl_traits::param::all_finite`]: `f64` slices go to it directly, `f32` slices
/// are searched here and the value converted.
pub(crate) fn check_finite<T: crate::Float>(what: &'static str, values: &[T]) -> Result<()> {
    if let Some(v) = T::as_f64_slice(values) {
        return Ok(somrl_traits::param::all_finite(what, v)?);
    }
    match values.iter().position(|v| !v.is_finite_value()) {
        None => Ok(()),
        Some(index) => Err(somrl_traits::NonFinite::at(what, index, values[index].as_f64()).into()),
    }
}
