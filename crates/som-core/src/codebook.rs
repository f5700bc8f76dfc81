//! The codebook's storage: the units' weight vectors one after another, each row padded with
//! zeros to whole 16-value chunks and the whole 64-byte aligned.
//!
//! Why: a distance reads a row 16 values at a time (see `kernels`), and an online step reads
//! and writes the whole codebook. With 100-dimensional `f32` rows stored back to back, three
//! rows in four start inside a cache line, so every 64-byte load and store of those rows spans
//! two lines; on the reference machine one read-modify-write pass over a 20 x 20 codebook took
//! 3.50 us that way and 2.96 us with aligned rows (`cargo bench -p somrl-benches --bench som --
//! floor`). Padding costs memory (dimension 100 is stored as 112), so rows shorter than one
//! chunk are stored unpadded: they are processed one masked chunk per unit either way.
//!
//! The padding is kept at zero: a distance adds (0 - 0)^2 = 0 for it and an update moves it
//! by h (0 - 0) = 0, so the kernels may treat it as part of the row without changing a bit.

use crate::Float;

/// Values per chunk: one AVX-512 register of `f32`, the lanes of a distance.
const CHUNK: usize = 16;

/// One chunk, aligned to a cache line (an `f64` chunk spans two).
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Line<T>([T; CHUNK]);

/// The weights of `units` rows of `dim` values, each row `stride` values from the last.
#[derive(Clone)]
pub(crate) struct Codebook<T> {
    lines: Vec<Line<T>>,
    units: usize,
    dim: usize,
    stride: usize,
}

/// The distance between consecutive rows for vectors of dimension `dim` (`None` if it
/// overflows).
pub(crate) fn stride_for(dim: usize) -> Option<usize> {
    if dim < CHUNK {
        Some(dim)
    } else {
        dim.checked_next_multiple_of(CHUNK)
    }
}

impl<T: Float> Codebook<T> {
    /// All weights zero, or `None` when the memory cannot be had.
    pub(crate) fn zeros(units: usize, dim: usize) -> Option<Self> {
        let stride = stride_for(dim)?;
        let len = units
            .checked_mul(stride)
            .filter(|n| *n <= isize::MAX as usize / std::mem::size_of::<T>())?;
        let lines =
            somrl_traits::__private::try_filled(len.div_ceil(CHUNK), Line([T::zero(); CHUNK]))?;
        Some(Self {
            lines,
            units,
            dim,
            stride,
        })
    }

    /// The distance between consecutive rows: `dim`, or more with padding.
    pub(crate) fn stride(&self) -> usize {
        self.stride
    }

    /// Whether the rows are stored back to back (no padding).
    pub(crate) fn is_compact(&self) -> bool {
        self.stride == self.dim
    }

    /// Every row with its padding: `units * stride` values.
    pub(crate) fn padded(&self) -> &[T] {
        // SAFETY: `lines` holds at least `units * stride` values of `T` (a `Line` is a
        // `repr(C)` array of `T` with no gaps, its alignment a multiple of `T`'s), all
        // initialized.
        unsafe { std::slice::from_raw_parts(self.lines.as_ptr().cast::<T>(), self.len()) }
    }

    /// [`Codebook::padded`], to write. Callers keep the padding at zero.
    pub(crate) fn padded_mut(&mut self) -> &mut [T] {
        let len = self.len();
        // SAFETY: as in `padded`, and the borrow of `self` is exclusive.
        unsafe { std::slice::from_raw_parts_mut(self.lines.as_mut_ptr().cast::<T>(), len) }
    }

    fn len(&self) -> usize {
        self.units * self.stride
    }

    /// Unit `j`'s weights (`j < units`).
    pub(crate) fn row(&self, j: usize) -> &[T] {
        &self.padded()[j * self.stride..j * self.stride + self.dim]
    }

    /// Unit `j`'s weights with the row's padding: `stride` values.
    pub(crate) fn padded_row(&self, j: usize) -> &[T] {
        &self.padded()[j * self.stride..(j + 1) * self.stride]
    }

    /// Sets row `j` to `values` (`dim` of them; the padding stays zero).
    pub(crate) fn set_row(&mut self, j: usize, values: &[T]) {
        let (dim, stride) = (self.dim, self.stride);
        self.padded_mut()[j * stride..j * stride + dim].copy_from_slice(values);
    }

    /// The rows in order, without their padding.
    pub(crate) fn rows(&self) -> impl ExactSizeIterator<Item = &[T]> {
        let dim = self.dim;
        self.padded()
            .chunks_exact(self.stride)
            .map(move |r| &r[..dim])
    }

    /// The rows in order, without their padding, to write.
    pub(crate) fn rows_mut(&mut self) -> impl ExactSizeIterator<Item = &mut [T]> {
        let (dim, stride) = (self.dim, self.stride);
        self.padded_mut()
            .chunks_exact_mut(stride)
            .map(move |r| &mut r[..dim])
    }

    /// The rows back to back, without padding: `units * dim` values.
    pub(crate) fn to_compact(&self) -> Vec<T> {
        let mut out = Vec::with_capacity(self.units * self.dim);
        self.rows().for_each(|r| out.extend_from_slice(r));
        out
    }

    /// Sets every row from `compact` (`units * dim` values, rows back to back).
    pub(crate) fn copy_from_compact(&mut self, compact: &[T]) {
        let dim = self.dim;
        for (row, src) in self.rows_mut().zip(compact.chunks_exact(dim)) {
            row.copy_from_slice(src);
        }
    }
}

impl<T: Float> PartialEq for Codebook<T> {
    fn eq(&self, other: &Self) -> bool {
        self.dim == other.dim && self.padded() == other.padded()
    }
}

impl<T: Float> std::fmt::Debug for Codebook<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.rows()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_aligned_padded_and_round_trip() {
        for dim in [1usize, 3, 15, 16, 17, 100] {
            let units = 7;
            let mut book = Codebook::<f32>::zeros(units, dim).unwrap();
            assert_eq!(Some(book.stride()), stride_for(dim));
            assert!(book.stride() >= dim);
            if dim >= CHUNK {
                assert_eq!(book.stride() % CHUNK, 0);
                for j in 0..units {
                    assert_eq!(book.row(j).as_ptr() as usize % 64, 0, "dim {dim} row {j}");
                }
            }
            let compact: Vec<f32> = (0..units * dim).map(|i| i as f32 + 1.0).collect();
            book.copy_from_compact(&compact);
            assert_eq!(book.to_compact(), compact);
            assert_eq!(book.row(3), &compact[3 * dim..4 * dim]);
            let padding: f32 = book
                .padded()
                .chunks_exact(book.stride())
                .flat_map(|r| &r[dim..])
                .sum();
            assert_eq!(padding, 0.0, "the padding stays zero");
            assert_eq!(format!("{book:?}").matches('[').count(), units + 1);
        }
    }

    #[test]
    fn impossible_sizes_are_refused() {
        assert!(Codebook::<f64>::zeros(usize::MAX / 4, 100).is_none());
        assert!(Codebook::<f32>::zeros(1, usize::MAX).is_none());
    }
}
