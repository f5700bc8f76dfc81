//! The black pixels of each cell counted from the runs of a rendered frame's columns (above the
//! wall, wall, band, floor: [`Camera`](crate::Camera)'s image is four runs a column), not pixel
//! by pixel: the counts, and so the cells and the features, are those of
//! [`Preprocessor::cells`] on the image, exactly (integers).

use super::Preprocessor;
use crate::error::{Error, Result};
use somrl_traits::param::InvalidParameter;

/// The black-pixel counts of a frame's cells, fed its columns' runs left to right.
///
/// Each black run adds one at its first row and takes one away at the row after it, in a
/// difference array down the rows per cell column (two updates a run, whatever its length);
/// [`RunCounts::cells`] sums it down the rows, once per frame.
pub(crate) struct RunCounts<'a> {
    pre: &'a Preprocessor,
    /// Whether each run (above, wall, band, floor) is black.
    black: [bool; 4],
    /// Row by row (0..=height), per cell column: black pixels starting minus ending there.
    /// Within an image of at most [`Camera::MAX_PIXELS`](crate::Camera::MAX_PIXELS) pixels
    /// (2^22): every partial sum fits.
    diff: Vec<i32>,
    /// The cell column of the next image column, and the first image column past it.
    col: usize,
    col_end: usize,
}

impl<'a> RunCounts<'a> {
    /// Counts for `pre`'s cells of an image whose four runs a column have the gray levels
    /// `levels` (above, wall, band, floor).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if the difference array cannot be allocated.
    pub(crate) fn new(pre: &'a Preprocessor, levels: [u8; 4]) -> Result<Self> {
        let (w, h) = pre.image_size();
        let c = pre.cols;
        let n = (h + 1) * c;
        let diff = somrl_traits::__private::try_filled(n, 0i32).ok_or(Error::from(
            InvalidParameter::new(
                "width x height",
                w as f64 * h as f64,
                "cells that fit in memory",
            ),
        ))?;
        Ok(Self {
            pre,
            black: levels.map(|l| pre.is_black(l)),
            diff,
            col: 0,
            col_end: w / c,
        })
    }

    /// Image column `u`'s runs: above the wall in rows `0..ends[0]`, the wall to `ends[1]`, the
    /// band to `ends[2]`, the floor to the bottom (`ends` non-decreasing, at most the height).
    /// Columns come in order, each once.
    #[inline(always)]
    pub(crate) fn column(&mut self, u: usize, ends: [usize; 3]) {
        let (w, h) = self.pre.image_size();
        let c = self.pre.cols;
        while u >= self.col_end {
            self.col += 1;
            self.col_end = (self.col + 1) * w / c;
        }
        let j = self.col;
        let [a, b, e] = ends;
        let runs = [(0, a), (a, b), (b, e), (e, h)];
        for (black, (start, end)) in self.black.iter().zip(runs) {
            if *black {
                self.diff[start * c + j] += 1;
                self.diff[end * c + j] -= 1;
            }
        }
    }

    /// The binary cells ([`Preprocessor::cells`] of the image the runs make).
    pub(crate) fn cells(self) -> Vec<u8> {
        let c = self.pre.cols;
        let mut black = vec![0usize; self.pre.len()];
        // Black pixels per cell column on the current row.
        let mut on_row = vec![0i32; c];
        let mut sums = vec![0i32; c];
        for (i, cells) in black.chunks_exact_mut(c).enumerate() {
            let (y0, y1) = self.pre.row_span(i);
            sums.fill(0);
            for diff in self.diff[y0 * c..y1 * c].chunks_exact(c) {
                for ((n, d), s) in on_row.iter_mut().zip(diff).zip(sums.iter_mut()) {
                    *n += d;
                    *s += *n;
                }
            }
            // Counts of pixels: never negative.
            for (cell, s) in cells.iter_mut().zip(&sums) {
                *cell = usize::try_from(*s).unwrap_or(0);
            }
        }
        self.pre.cells_of_counts(&black)
    }
}
