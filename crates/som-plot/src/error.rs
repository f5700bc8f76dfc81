//! The error type of this crate.

/// Everything that can go wrong when computing a picture's numbers or writing them.
///
/// Every variant says what was wrong and what was expected.
///
/// ```
/// use som_plot::{Error, Picture};
///
/// let err = Picture::builder().cell_pixels(0).build().unwrap_err();
/// assert!(matches!(err, Error::InvalidParameter(p) if p.name == "cell_pixels"));
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From som-core: a data set of the wrong dimension, say.
    #[error(transparent)]
    Som(#[from] som_core::Error),
    /// A parameter out of its range (a picture option, a component index).
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// A value that is NaN or infinite: given to [`UnitValues::new`](crate::UnitValues::new),
    /// or a U-matrix distance beyond `f64::MAX` (weights near `f64::MAX` of opposite signs).
    #[error(transparent)]
    NonFinite(#[from] somrl_traits::NonFinite),
    /// Values whose number is not the lattice's number of units.
    #[error("{found} values: expected one per unit of the lattice ({expected})")]
    ValueCount {
        /// Units of the lattice.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// A picture larger than the limits ([`MAX_SIDE`](crate::MAX_SIDE) pixels a side,
    /// [`MAX_PIXELS`](crate::MAX_PIXELS) in all), so that no lattice or cell size can make a
    /// write allocate without bound.
    #[error(
        "a picture of {width} x {height} pixels is too large: expected at most {max_side} \
         pixels a side and {max_pixels} pixels in all (use fewer pixels per cell)"
    )]
    ImageTooLarge {
        /// Width the picture would have (saturated at `u64::MAX`).
        width: u64,
        /// Height the picture would have (saturated at `u64::MAX`).
        height: u64,
        /// The largest side allowed.
        max_side: u64,
        /// The most pixels allowed.
        max_pixels: u64,
    },
    /// Writing to the caller's writer failed.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The PNG encoder refused the picture (a message from the `png` crate).
    #[error("PNG encoding failed: {0}")]
    Encoding(String),
}

impl From<png::EncodingError> for Error {
    fn from(e: png::EncodingError) -> Self {
        match e {
            png::EncodingError::IoError(e) => Error::Io(e),
            other => Error::Encoding(other.to_string()),
        }
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
