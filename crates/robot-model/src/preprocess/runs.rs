//! The black pixels of each cell counted from the runs of a rendered frame's columns (above the
//! wall, wall, band, floor: [`Camera`](crate::Camera)'s image is four runs a column), not pixel
//! by pixel: the counts, and so the cells and the features, are those of
//! [`Preprocessor::cells`] on the image, exactly (integers).

use super::Preprocessor;
use crate::camera::{RunEnd, RunSink};
use crate::error::{Error, Result};
use somrl_traits::__private::try_filled as filled;
use somrl_traits::param::InvalidParameter;

/// The black-pixel counts of a frame's cells, fed its columns' runs left to right.
///
/// A black run is two events: +1 at its first row, -1 at the row after it. An event d at row y
/// of cell row i adds d to every row from y on: d (y1 - y) pixels to cell row i (rows y..y1)
/// and d pixels a row to each cell row below. So each cell keeps the events' sum `opened` and
/// their pixels within the cell row, `within`, two updates an event whatever the run's length;
/// [`RunCounts::cells`] adds up the rows below once per frame.
pub(crate) struct RunCounts<'a> {
    pre: &'a Preprocessor,
    /// Whether each run (above, wall, band, floor) is black.
    black: [bool; 4],
    /// Per image row y (0..=height): its cell row i, and the rows from it to the end of cell
    /// row i (`rows` and 0 for the row past the image, whose events, the ends of the runs that
    /// reach the bottom, count nowhere).
    cell_row: Vec<(u32, u32)>,
    /// Per cell, row by row (`rows + 1` rows): the sum of the events in it, and their pixels
    /// within its cell row. Within an image of at most
    /// [`Camera::MAX_PIXELS`](crate::Camera::MAX_PIXELS) pixels (2^22) every partial sum fits.
    opened: Vec<i64>,
    within: Vec<i64>,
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
    /// [`Error::InvalidParameter`] if the tables cannot be allocated.
    pub(crate) fn new(pre: &'a Preprocessor, levels: [u8; 4]) -> Result<Self> {
        let (w, h) = pre.image_size();
        let (c, r) = (pre.cols, pre.rows);
        let no_memory = || {
            Error::from(InvalidParameter::new(
                "width x height",
                w as f64 * h as f64,
                "cells whose tables fit in memory",
            ))
        };
        // At most 2^22 rows (the camera's image) and as many cell rows: u32 holds them.
        let mut cell_row = filled(h + 1, (r as u32, 0)).ok_or_else(no_memory)?;
        for i in 0..r {
            let (y0, y1) = pre.row_span(i);
            for (y, row) in cell_row.iter_mut().enumerate().take(y1).skip(y0) {
                *row = (i as u32, (y1 - y) as u32);
            }
        }
        Ok(Self {
            pre,
            black: levels.map(|l| pre.is_black(l)),
            cell_row,
            opened: filled((r + 1) * c, 0).ok_or_else(no_memory)?,
            within: filled((r + 1) * c, 0).ok_or_else(no_memory)?,
            col: 0,
            col_end: w / c,
        })
    }

    /// Image column `u`'s runs: above the wall in rows `0..ends[0]`, the wall to `ends[1]`, the
    /// band to `ends[2]`, the floor to the bottom (`ends` non-decreasing, at most the height).
    /// Columns come in order, each once.
    #[inline(always)]
    fn column(&mut self, u: usize, ends: [usize; 3]) {
        let (w, h) = self.pre.image_size();
        let c = self.pre.cols;
        while u >= self.col_end {
            self.col += 1;
            self.col_end = (self.col + 1) * w / c;
        }
        let [a, b, e] = ends;
        let runs = [(0, a), (a, b), (b, e), (e, h)];
        for (black, (start, end)) in self.black.into_iter().zip(runs) {
            if black {
                self.event(start, 1);
                self.event(end, -1);
            }
        }
    }

    /// An event `d` at image row `y` (at most the height) in the current cell column.
    #[inline(always)]
    fn event(&mut self, y: usize, d: i64) {
        // The row past the image: the last row of the tables, unused.
        let (i, rest) = self.cell_row[y];
        let k = i as usize * self.pre.cols + self.col;
        self.opened[k] += d;
        self.within[k] += d * i64::from(rest);
    }

    /// The binary cells ([`Preprocessor::cells`] of the image the runs make).
    pub(crate) fn cells(self) -> Vec<u8> {
        let (c, r) = (self.pre.cols, self.pre.rows);
        let mut black = vec![0usize; c * r];
        // Per cell column, the events' sum above the cell row: runs open through all its rows.
        let mut open = vec![0i64; c];
        for i in 0..r {
            let (y0, y1) = self.pre.row_span(i);
            for (j, open) in open.iter_mut().enumerate() {
                let k = i * c + j;
                let n = self.within[k] + *open * (y1 - y0) as i64;
                // A count of pixels: never negative.
                black[k] = usize::try_from(n).unwrap_or(0);
                *open += self.opened[k];
            }
        }
        self.pre.cells_of_counts(&black)
    }
}

impl RunSink for RunCounts<'_> {
    #[inline(always)]
    fn block<E: RunEnd>(&mut self, u0: usize, ends: [&[E]; 3]) {
        let [a, b, c] = ends;
        for (i, ((a, b), c)) in a.iter().zip(b).zip(c).enumerate() {
            self.column(u0 + i, [a.widen(), b.widen(), c.widen()]);
        }
    }
}
