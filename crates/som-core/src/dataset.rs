//! A validated set of samples: rows of equal length, every value finite.

use crate::Float;
use crate::error::{Error, Result, check_finite};
use std::borrow::Cow;

/// Samples of one dimension, stored row by row, checked once when built (at least one sample,
/// dimension at least 1, rows of equal length, every value finite) so that training and queries
/// do not check again.
///
/// Borrow a flat buffer with [`Dataset::new`] (no copy), or copy rows in with
/// [`Dataset::from_rows`] or a nalgebra matrix (one sample per row) with
/// [`Dataset::from_matrix`].
///
/// ```
/// use som_core::Dataset;
/// let flat = [0.0f32, 1.0, 2.0, 3.0, 4.0, 5.0];
/// let data = Dataset::new(&flat, 2)?;
/// assert_eq!((data.n_samples(), data.dim()), (3, 2));
/// assert_eq!(data.sample(1), &[2.0, 3.0]);
/// let rows = Dataset::from_rows(&[vec![1.0f64, 2.0], vec![3.0, 4.0]])?;
/// assert_eq!(rows.n_samples(), 2);
/// assert!(Dataset::new(&[1.0f32, f32::NAN], 1).is_err());
/// assert!(Dataset::from_rows(&[vec![1.0f64], vec![1.0, 2.0]]).is_err());
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset<'a, T: Float> {
    values: Cow<'a, [T]>,
    dim: usize,
}

impl<'a, T: Float> Dataset<'a, T> {
    /// Borrows `values`, read as rows of `dim` values each.
    ///
    /// # Errors
    ///
    /// [`Error::ZeroDimension`] for `dim` 0, [`Error::EmptyData`] for no values,
    /// [`Error::PartialRow`] if the length is not a multiple of `dim`, [`Error::NonFinite`] for
    /// a NaN or infinite value.
    pub fn new(values: &'a [T], dim: usize) -> Result<Self> {
        Self::check(values, dim)?;
        Ok(Self {
            values: Cow::Borrowed(values),
            dim,
        })
    }

    /// Takes ownership of `values`, read as rows of `dim` values each.
    ///
    /// # Errors
    ///
    /// As [`Dataset::new`].
    pub fn from_vec(values: Vec<T>, dim: usize) -> Result<Dataset<'static, T>> {
        Self::check(&values, dim)?;
        Ok(Dataset {
            values: Cow::Owned(values),
            dim,
        })
    }

    /// Copies rows of equal length.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyData`] for no rows, [`Error::RaggedRows`] for a row whose length differs
    /// from the first's, and the errors of [`Dataset::new`].
    pub fn from_rows<R: AsRef<[T]>>(rows: &[R]) -> Result<Dataset<'static, T>> {
        let first = rows.first().ok_or(Error::EmptyData { needed: 1 })?;
        let dim = first.as_ref().len();
        let mut values = Vec::with_capacity(dim * rows.len());
        for (row, r) in rows.iter().enumerate() {
            let r = r.as_ref();
            if r.len() != dim {
                return Err(Error::RaggedRows {
                    row,
                    expected: dim,
                    found: r.len(),
                });
            }
            values.extend_from_slice(r);
        }
        Dataset::from_vec(values, dim)
    }

    /// Copies a matrix with one sample per row.
    ///
    /// # Errors
    ///
    /// As [`Dataset::new`] (no columns, no rows, a non-finite value).
    pub fn from_matrix(m: &nalgebra::DMatrix<T>) -> Result<Dataset<'static, T>> {
        let values = m.transpose().as_slice().to_vec();
        Dataset::from_vec(values, m.ncols())
    }

    fn check(values: &[T], dim: usize) -> Result<()> {
        if dim == 0 {
            return Err(Error::ZeroDimension);
        }
        if values.is_empty() {
            return Err(Error::EmptyData { needed: 1 });
        }
        if !values.len().is_multiple_of(dim) {
            return Err(Error::PartialRow {
                len: values.len(),
                dim,
            });
        }
        check_finite("data", values)
    }

    /// An owned copy (already checked).
    pub(crate) fn to_owned_data(&self) -> Dataset<'static, T> {
        Dataset {
            values: Cow::Owned(self.values.to_vec()),
            dim: self.dim,
        }
    }

    /// The number of samples.
    pub fn n_samples(&self) -> usize {
        self.values.len() / self.dim
    }

    /// The length of every sample.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Sample `i`.
    ///
    /// # Panics
    ///
    /// If `i >= n_samples()`, like slice indexing.
    pub fn sample(&self, i: usize) -> &[T] {
        &self.values[i * self.dim..(i + 1) * self.dim]
    }

    /// The samples in order.
    pub fn samples(&self) -> std::slice::ChunksExact<'_, T> {
        self.values.chunks_exact(self.dim)
    }

    /// All values, row by row.
    pub fn as_flat(&self) -> &[T] {
        &self.values
    }

    /// Samples `range` as a data set of their own (borrowed), for splitting work.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyData`] if the range is empty or ends beyond the last sample.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Result<Dataset<'_, T>> {
        if range.start >= range.end || range.end > self.n_samples() {
            return Err(Error::EmptyData { needed: 1 });
        }
        Ok(Dataset {
            values: Cow::Borrowed(&self.values[range.start * self.dim..range.end * self.dim]),
            dim: self.dim,
        })
    }

    /// Splits the samples into `parts` contiguous pieces of nearly equal size, for distributing
    /// batch accumulation.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] unless `parts` is between 1 and `n_samples()`.
    pub fn split(&self, parts: usize) -> Result<Vec<Dataset<'_, T>>> {
        let n = self.n_samples();
        if parts == 0 || parts > n {
            return Err(Error::InvalidParameter(
                somrl_traits::InvalidParameter::new(
                    "parts",
                    parts as f64,
                    "between 1 and the number of samples",
                ),
            ));
        }
        Ok((0..parts)
            .map(|p| {
                let (a, b) = (p * n / parts, (p + 1) * n / parts);
                Dataset {
                    values: Cow::Borrowed(&self.values[a * self.dim..b * self.dim]),
                    dim: self.dim,
                }
            })
            .collect())
    }
}
