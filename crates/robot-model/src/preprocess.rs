//! The VSAM paper's image preprocessing: downsampling to binary cells, then the blur C(d).

use crate::builder::setter;
use crate::error::{Error, Result};
use crate::image::{GrayImage, pixel_count};
use somrl_traits::param::{self, InvalidParameter, ParamGuard};

/// How the distance d between two cells is measured for the blur.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum CellDistance {
    /// max(|dx|, |dy|): square rings (the default).
    #[default]
    Chebyshev,
    /// |dx| + |dy|: diamonds.
    Manhattan,
}

/// How overlapping blur contributions combine in a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum BlurCombine {
    /// The largest contribution (the default): values stay in [0, 1], and a cell that is 1
    /// stays 1.
    #[default]
    Max,
    /// The sum of the contributions, capped at 1.
    SumCapped,
}

/// The preprocessing of the VSAM paper (section 3.2 and 5.2): the image is cut into
/// `cols x rows` cells (12 x 9 of a 160 x 120 image), a cell is 1 when at least `threshold`
/// (20%) of its pixels are black (gray level at most `black_level`), else 0; then every 1-cell
/// spreads C(d) to the cells at distance d: C(0) = 1, C(1) = 0.66, C(2) = 0.33, 0 beyond.
///
/// The paper leaves open the distance and how overlapping contributions combine; the defaults are
/// the Chebyshev distance and the maximum (see [`CellDistance`], [`BlurCombine`]). Cells split
/// the image as evenly as integers allow: cell i spans columns i*W/cols to (i+1)*W/cols. Rows
/// are split otherwise, a known inconsistency kept so far because the documented reproductions
/// were made with it: image row y counts in cell row y*rows/H (rounded down), while a cell's
/// threshold is taken of (i+1)*H/rows - i*H/rows rows; on 120 rows in 9 cells the two differ
/// by a row in cell rows 0, 2, 3, 5, 6 and 8 (14 rows counted against 13, or 13 against 14).
///
/// ```
/// use robot_model::{GrayImage, Preprocessor};
/// let pre = Preprocessor::vsam();
/// let mut img = GrayImage::new(160, 120, 255)?;
/// // Blacken the top-left cell (13 x 13 pixels).
/// for y in 0..13 { for x in 0..13 { img.set(x, y, 0); } }
/// let cells = pre.cells(&img)?;
/// assert_eq!((cells[0], cells[1]), (1, 0));
/// let v = pre.features(&img)?;
/// assert_eq!(v.len(), 108);
/// assert_eq!((v[0], v[1], v[2], v[3]), (1.0, 0.66, 0.33, 0.0));
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds every field; loading refuses what [`PreprocessorBuilder::build`] refuses.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PreprocessorBuilder")
)]
pub struct Preprocessor {
    width: usize,
    height: usize,
    cols: usize,
    rows: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    threshold: f64,
    black_level: u8,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    blur: Vec<f32>,
    distance: CellDistance,
    combine: BlurCombine,
}

// A file is read as the parameters it holds, then built with their checks.
#[cfg(feature = "serde")]
impl TryFrom<PreprocessorBuilder> for Preprocessor {
    type Error = Error;
    fn try_from(parameters: PreprocessorBuilder) -> Result<Self> {
        parameters.build()
    }
}

impl Preprocessor {
    /// The most blur weights C(0), C(1), ... a preprocessing takes (64): the blur costs up to
    /// (2 x 64 - 1)^2 cell updates per set cell.
    pub const MAX_BLUR: usize = 64;

    /// The most cell updates the blur of one image may take (2^28, under a second): cells x
    /// (2 x blur weights - 1)^2, counted whole even where the grid cuts the reach short. The
    /// paper's 12 x 9 cells and 3 weights take 2,700; 4096 x 4096 cells with 64 weights would
    /// take 2.7e11 (an all-black image ran for more than a minute before this limit).
    pub const MAX_BLUR_WORK: usize = 1 << 28;

    /// The paper's preprocessing of a 160 x 120 image: 12 x 9 cells, 20%, blur 1, 0.66, 0.33;
    /// black means a gray level of at most 64.
    pub fn vsam() -> Self {
        Self {
            width: 160,
            height: 120,
            cols: 12,
            rows: 9,
            threshold: 0.2,
            black_level: 64,
            blur: vec![1.0, 0.66, 0.33],
            distance: CellDistance::Chebyshev,
            combine: BlurCombine::Max,
        }
    }

    /// The parameters of a preprocessing, each at the paper's value until set (see
    /// [`PreprocessorBuilder`]).
    ///
    /// ```
    /// use robot_model::{CellDistance, Preprocessor};
    /// let coarse = Preprocessor::builder().cells(8, 6).cell_distance(CellDistance::Manhattan).build()?;
    /// assert_eq!(coarse.len(), 48);
    /// assert_eq!(Preprocessor::builder().build()?, Preprocessor::vsam());
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn builder() -> PreprocessorBuilder {
        Self::vsam().to_builder()
    }

    /// This preprocessing's parameters, to change some of them.
    ///
    /// ```
    /// use robot_model::{BlurCombine, Preprocessor};
    /// let summed = Preprocessor::vsam().to_builder().combine(BlurCombine::SumCapped).build()?;
    /// assert_eq!(summed.cols(), 12);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn to_builder(&self) -> PreprocessorBuilder {
        PreprocessorBuilder {
            width: self.width,
            height: self.height,
            cols: self.cols,
            rows: self.rows,
            threshold: self.threshold,
            black_level: self.black_level,
            blur: self.blur.clone(),
            distance: self.distance,
            combine: self.combine,
        }
    }

    /// Cells across.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Cells down.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The length of a feature vector: cols x rows.
    pub fn len(&self) -> usize {
        self.cols * self.rows
    }

    /// Always false: a preprocessing has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The binary cells of `img`, row by row (1: at least `threshold` of the pixels black).
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`] if `img` is not of the preprocessing's image size.
    pub fn cells(&self, img: &GrayImage) -> Result<Vec<u8>> {
        img.check_size(self.width, self.height)?;
        let (w, c, r) = (self.width, self.cols, self.rows);
        let bounds: Vec<(usize, usize)> = (0..c).map(|i| (i * w / c, (i + 1) * w / c)).collect();
        let mut black = vec![0usize; c * r];
        // Black pixels per image column over a cell row's rows (in chunks of 255 rows, which a
        // byte counts: the comparisons and sums run across whole rows, 16 pixels a vector), then
        // summed over each cell's columns.
        let mut per_column = vec![0u8; w];
        for (i, row) in black.chunks_exact_mut(c).enumerate() {
            let (y0, y1) = self.row_span(i);
            for chunk in img.pixels()[y0 * w..y1 * w].chunks(w.saturating_mul(u8::MAX.into())) {
                count_black(chunk, w, self.black_level, &mut per_column);
                for (b, (x0, x1)) in row.iter_mut().zip(&bounds) {
                    *b += per_column[*x0..*x1]
                        .iter()
                        .map(|n| usize::from(*n))
                        .sum::<usize>();
                }
            }
        }
        Ok(self.cells_of_counts(&black))
    }

    /// The binary cells of the black pixels counted in each cell (`black`, row by row): 1 where
    /// the count reaches `threshold` of the cell's pixels (its rows as
    /// [`threshold_rows`](Self::threshold_rows) counts them).
    pub(crate) fn cells_of_counts(&self, black: &[usize]) -> Vec<u8> {
        let (w, c) = (self.width, self.cols);
        let widths: Vec<usize> = (0..c).map(|j| (j + 1) * w / c - j * w / c).collect();
        let mut out = Vec::with_capacity(black.len());
        for (i, row) in black.chunks_exact(c).enumerate() {
            let rows = self.threshold_rows(i);
            for (b, width) in row.iter().zip(&widths) {
                out.push(u8::from(
                    *b as f64 >= self.threshold * (width * rows) as f64,
                ));
            }
        }
        out
    }

    /// The features of the cells `cells` (as many as the grid's, taken over): their blur.
    pub(crate) fn features_of_cells(&self, cells: Vec<u8>) -> Vec<f32> {
        if self.blur_is_nearest() {
            return self.blur_nearest(cells);
        }
        self.blur_direct(&cells)
    }

    /// Whether a pixel of gray level `level` is black.
    pub(crate) fn is_black(&self, level: u8) -> bool {
        level <= self.black_level
    }

    /// The image size the preprocessing takes: (width, height).
    pub(crate) fn image_size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The image rows of cell row `i`: those y with y x rows / height = i (the first is the
    /// ceiling of i x height / rows; no overflow: i <= rows and rows x height fits, checked by
    /// the builder).
    pub(crate) fn row_span(&self, i: usize) -> (usize, usize) {
        let first = |i: usize| (i * self.height).div_ceil(self.rows);
        (first(i), first(i + 1))
    }

    /// The rows that cell row `i`'s threshold counts: (i + 1) h / r - i h / r, rounded down.
    /// These are not always [`row_span`](Self::row_span)'s rows (on 120 rows in 9 cells: 13,
    /// 13, 14, ... against 14, 13, 13, ...): the inconsistency the type's docs describe. Using
    /// one partition for both changes the VSAM figures and tests outside this crate.
    fn threshold_rows(&self, i: usize) -> usize {
        let (h, r) = (self.height, self.rows);
        (i + 1) * h / r - i * h / r
    }

    /// The blur of binary `cells` (row by row, `cols x rows`).
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`] if there are not `cols x rows` cells.
    pub fn blur(&self, cells: &[u8]) -> Result<Vec<f32>> {
        if cells.len() != self.len() {
            return Err(Error::ImageSize {
                width: self.cols,
                height: self.rows,
                found_width: cells.len(),
                found_height: 1,
            });
        }
        if self.blur_is_nearest() {
            return Ok(self.blur_nearest(cells.to_vec()));
        }
        Ok(self.blur_direct(cells))
    }

    /// Whether the blur of a cell is the weight at its distance to the nearest set cell (zero
    /// beyond the weights): so with the maximum, when the weights never rise and none is -0
    /// (then every update's value is of positive sign, and the maximum of such values does not
    /// depend on the order they come in; that of the direct blur, the nearest's, is the
    /// largest).
    fn blur_is_nearest(&self) -> bool {
        self.combine == BlurCombine::Max
            && self.blur.iter().all(|w| w.is_sign_positive())
            && self.blur.windows(2).all(|p| p[1] <= p[0])
    }

    /// The blur as [`blur_is_nearest`](Self::blur_is_nearest) reads it: `cells` (as many as
    /// the grid's, taken over) become each cell's distance to the nearest set cell, capped at
    /// the number of weights, by the two raster passes of the exact chamfer transform of the
    /// distance (the 8 neighbours for Chebyshev, the 4 for Manhattan), then the weights.
    fn blur_nearest(&self, mut cells: Vec<u8>) -> Vec<f32> {
        let (c, r) = (self.cols, self.rows);
        if c * r <= 128 {
            return self.blur_nearest_bits(&cells);
        }
        // At most Preprocessor::MAX_BLUR (64).
        let cap = self.blur.len() as u8;
        for d in cells.iter_mut() {
            *d = if *d != 0 { 0 } else { cap };
        }
        let diagonal = self.distance == CellDistance::Chebyshev;
        let step = |d: u8| (d + 1).min(cap);
        // Forward: the neighbours above and to the left.
        for y in 0..r {
            for x in 0..c {
                let mut d = cells[y * c + x];
                if x > 0 {
                    d = d.min(step(cells[y * c + x - 1]));
                }
                if y > 0 {
                    let up = (y - 1) * c;
                    d = d.min(step(cells[up + x]));
                    if diagonal {
                        if x > 0 {
                            d = d.min(step(cells[up + x - 1]));
                        }
                        if x + 1 < c {
                            d = d.min(step(cells[up + x + 1]));
                        }
                    }
                }
                cells[y * c + x] = d;
            }
        }
        // Backward: the neighbours below and to the right.
        for y in (0..r).rev() {
            for x in (0..c).rev() {
                let mut d = cells[y * c + x];
                if x + 1 < c {
                    d = d.min(step(cells[y * c + x + 1]));
                }
                if y + 1 < r {
                    let down = (y + 1) * c;
                    d = d.min(step(cells[down + x]));
                    if diagonal {
                        if x > 0 {
                            d = d.min(step(cells[down + x - 1]));
                        }
                        if x + 1 < c {
                            d = d.min(step(cells[down + x + 1]));
                        }
                    }
                }
                cells[y * c + x] = d;
            }
        }
        cells
            .iter()
            .map(|d| self.blur.get(usize::from(*d)).copied().unwrap_or(0.0))
            .collect()
    }

    /// [`blur_nearest`](Self::blur_nearest) on a grid of at most 128 cells (the paper's has
    /// 108), one bit a cell: the cells within distance k of a set cell are those within k - 1,
    /// dilated by one step (to the 8 neighbours for Chebyshev, the 4 for Manhattan); each cell
    /// takes the weight of the first k that reaches it.
    fn blur_nearest_bits(&self, cells: &[u8]) -> Vec<f32> {
        let (c, n) = (self.cols, cells.len());
        let all = u128::MAX >> (128 - n);
        // The cells of the first and of the last column: a step left or right must not wrap
        // into the next row.
        let first_col = (0..n).step_by(c).fold(0u128, |m, i| m | 1 << i);
        let last_col = first_col << (c - 1);
        let down = |m: u128| m.checked_shl(c as u32).unwrap_or(0) & all;
        let up = |m: u128| m.checked_shr(c as u32).unwrap_or(0);
        let across = |m: u128| m | ((m << 1) & !first_col & all) | ((m >> 1) & !last_col);
        let dilate = |m: u128| match self.distance {
            CellDistance::Chebyshev => {
                let row = across(m);
                row | down(row) | up(row)
            }
            CellDistance::Manhattan => across(m) | down(m) | up(m),
        };
        let mut out = vec![0.0f32; n];
        let mut reached = cells
            .iter()
            .enumerate()
            .fold(0u128, |m, (i, v)| m | u128::from(*v != 0) << i);
        let mut new = reached;
        for w in &self.blur {
            let mut bits = new;
            while bits != 0 {
                out[bits.trailing_zeros() as usize] = *w;
                bits &= bits - 1;
            }
            let next = dilate(reached);
            (new, reached) = (next & !reached, next);
            if new == 0 {
                break;
            }
        }
        out
    }

    /// The blur as the paper states it: each set cell raises the cells within the weights'
    /// reach, in cell order.
    fn blur_direct(&self, cells: &[u8]) -> Vec<f32> {
        let (c, r) = (self.cols as i64, self.rows as i64);
        // Weights beyond the grid's extent reach no cell.
        let reach = (self.blur.len() as i64 - 1).min(c.max(r) - 1);
        let mut out = vec![0.0f32; cells.len()];
        for (i, v) in cells.iter().enumerate() {
            if *v == 0 {
                continue;
            }
            let (x0, y0) = (i as i64 % c, i as i64 / c);
            // The reach clipped to the grid, in the same order as the whole square.
            for y in (y0 - reach).max(0)..=(y0 + reach).min(r - 1) {
                let dy = y - y0;
                for x in (x0 - reach).max(0)..=(x0 + reach).min(c - 1) {
                    let dx = x - x0;
                    let d = match self.distance {
                        CellDistance::Chebyshev => dx.abs().max(dy.abs()),
                        CellDistance::Manhattan => dx.abs() + dy.abs(),
                    };
                    let Some(w) = self.blur.get(d as usize) else {
                        continue;
                    };
                    let o = &mut out[(y * c + x) as usize];
                    *o = match self.combine {
                        BlurCombine::Max => o.max(*w),
                        BlurCombine::SumCapped => (*o + w).min(1.0),
                    };
                }
            }
        }
        out
    }

    /// The feature vector of `img`: its cells, blurred.
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`] if `img` is not of the preprocessing's image size.
    pub fn features(&self, img: &GrayImage) -> Result<Vec<f32>> {
        Ok(self.features_of_cells(self.cells(img)?))
    }
}

/// Sets `counts[x]` to the number of pixels of column x at or below `black_level` in `rows`
/// (whole `w`-wide rows, at most 255 of them, so that a byte counts them): 64, then 32, then 16
/// columns at a time, their counts kept in registers down the rows, then the columns left one
/// row at a time.
fn count_black(rows: &[u8], w: usize, black_level: u8, counts: &mut [u8]) {
    let mut x = 0;
    x = count_black_blocks::<64>(rows, w, black_level, counts, x);
    x = count_black_blocks::<32>(rows, w, black_level, counts, x);
    x = count_black_blocks::<16>(rows, w, black_level, counts, x);
    let rest = &mut counts[x..w];
    rest.fill(0);
    for row in rows.chunks_exact(w) {
        for (n, p) in rest.iter_mut().zip(&row[x..]) {
            *n += u8::from(*p <= black_level);
        }
    }
}

/// [`count_black`]'s columns from `x` on in blocks of `LANES`, while a whole block fits; returns
/// the first column left.
fn count_black_blocks<const LANES: usize>(
    rows: &[u8],
    w: usize,
    black_level: u8,
    counts: &mut [u8],
    mut x: usize,
) -> usize {
    while x + LANES <= w {
        let mut acc = [0u8; LANES];
        for row in rows.chunks_exact(w) {
            if let Some(pixels) = row[x..].first_chunk::<LANES>() {
                for (n, p) in acc.iter_mut().zip(pixels) {
                    *n += u8::from(*p <= black_level);
                }
            }
        }
        counts[x..x + LANES].copy_from_slice(&acc);
        x += LANES;
    }
    x
}

/// The parameters of a [`Preprocessor`], checked together by
/// [`build`](PreprocessorBuilder::build); each starts at the paper's value
/// ([`Preprocessor::vsam`]: 160 x 120 images, 12 x 9 cells, threshold 0.2, black at gray level
/// 64 or less, blur 1, 0.66, 0.33, Chebyshev distance, maximum).
///
/// ```
/// use robot_model::{Preprocessor, PreprocessorBuilder};
/// let pre = PreprocessorBuilder::new().image(320, 240).threshold(0.1).blur(vec![]).build()?;
/// assert_eq!(pre.len(), 108);
/// let err = Preprocessor::builder().threshold(0.0).build().unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "invalid parameter `threshold` = 0: expected a fraction of black pixels in (0, 1]"
/// );
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// With the `serde` feature it reads the fields of a [`Preprocessor`]'s file (unchecked: the
/// checks are `build`'s).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[must_use = "a builder does nothing until `build` is called"]
pub struct PreprocessorBuilder {
    width: usize,
    height: usize,
    cols: usize,
    rows: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    threshold: f64,
    black_level: u8,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    blur: Vec<f32>,
    distance: CellDistance,
    combine: BlurCombine,
}

impl Default for PreprocessorBuilder {
    fn default() -> Self {
        Preprocessor::builder()
    }
}

impl PreprocessorBuilder {
    /// The paper's parameters (the same as [`Preprocessor::builder`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// Images of `width x height` pixels (each >= 1, the count fitting in `usize`).
    ///
    /// ```
    /// let pre = robot_model::Preprocessor::builder().image(320, 240).build()?;
    /// let frame = robot_model::GrayImage::new(320, 240, 255)?;
    /// assert_eq!(pre.cells(&frame)?.len(), 108);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn image(mut self, width: usize, height: usize) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    /// `cols x rows` cells (at least one, at most one per pixel across and down).
    ///
    /// ```
    /// let pre = robot_model::Preprocessor::builder().cells(16, 12).build()?;
    /// assert_eq!((pre.cols(), pre.rows()), (16, 12));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn cells(mut self, cols: usize, rows: usize) -> Self {
        self.cols = cols;
        self.rows = rows;
        self
    }

    setter!(
        /// The fraction of black pixels, in (0, 1], at which a cell is 1.
        ///
        /// ```
        /// assert!(robot_model::Preprocessor::builder().threshold(0.5).build().is_ok());
        /// assert!(robot_model::Preprocessor::builder().threshold(1.5).build().is_err());
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        threshold: f64
    );

    setter!(
        /// The gray level at or below which a pixel is black.
        ///
        /// ```
        /// let pre = robot_model::Preprocessor::builder().black_level(0).build()?;
        /// // A gray of 1 is no longer black.
        /// assert_eq!(pre.cells(&robot_model::GrayImage::new(160, 120, 1)?)?, vec![0; 108]);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        black_level: u8
    );

    setter!(
        /// The blur weights C(0), C(1), ... (each in [0, 1], at most [`Preprocessor::MAX_BLUR`] of
        /// them, within [`Preprocessor::MAX_BLUR_WORK`]; empty: no blur).
        ///
        /// ```
        /// let pre = robot_model::Preprocessor::builder().blur(vec![1.0, 0.5]).build()?;
        /// let mut cells = vec![0u8; 108];
        /// cells[0] = 1;
        /// assert_eq!(&pre.blur(&cells)?[..3], &[1.0, 0.5, 0.0]);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        blur: Vec<f32>
    );

    /// How the distance between cells is measured for the blur.
    ///
    /// ```
    /// use robot_model::{CellDistance, Preprocessor};
    /// let pre = Preprocessor::builder().cell_distance(CellDistance::Manhattan).build()?;
    /// let mut cells = vec![0u8; 108];
    /// cells[0] = 1;
    /// assert_eq!(pre.blur(&cells)?[13], 0.33); // the diagonal neighbour is 2 steps away
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn cell_distance(mut self, distance: CellDistance) -> Self {
        self.distance = distance;
        self
    }

    setter!(
        /// How overlapping blur contributions combine.
        ///
        /// ```
        /// use robot_model::{BlurCombine, Preprocessor};
        /// let pre = Preprocessor::builder().combine(BlurCombine::SumCapped).build()?;
        /// let mut cells = vec![0u8; 108];
        /// (cells[0], cells[2]) = (1, 1);
        /// assert_eq!(pre.blur(&cells)?[1], 1.0); // 0.66 + 0.66, capped
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        combine: BlurCombine
    );

    /// The preprocessing, once every parameter is checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `width x height` if the image has no pixel or more
    /// than `usize` holds; `cols x rows` if there is no cell, more cells than pixels across or
    /// down, or a side whose product with the image's side overflows `usize`; `threshold` if it
    /// is not in (0, 1]; `blur` for a weight outside [0, 1] or more than
    /// [`Preprocessor::MAX_BLUR`] weights; `cols x rows x (2 blur - 1)^2` beyond
    /// [`Preprocessor::MAX_BLUR_WORK`].
    ///
    /// ```
    /// let err = robot_model::Preprocessor::builder().cells(0, 9).build().unwrap_err();
    /// assert!(err.to_string().contains("`cols x rows`"));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn build(self) -> Result<Preprocessor> {
        self.check()
    }
}

impl ParamGuard for PreprocessorBuilder {
    type Checked = Preprocessor;
    type Error = Error;

    fn check(self) -> Result<Preprocessor> {
        let PreprocessorBuilder {
            width,
            height,
            cols,
            rows,
            threshold,
            black_level,
            blur,
            distance,
            combine,
        } = self;
        pixel_count(width, height)?;
        // The cell bounds are i * width / cols for i < cols, and likewise down: the products
        // must fit.
        if cols == 0
            || rows == 0
            || cols > width
            || rows > height
            || cols.checked_mul(width).is_none()
            || rows.checked_mul(height).is_none()
        {
            return Err(InvalidParameter::new(
                "cols x rows",
                cols as f64 * rows as f64,
                "between 1 cell and one cell per pixel, with cols x width and rows x height fitting in usize",
            )
            .into());
        }
        param::check(
            "threshold",
            threshold,
            threshold > 0.0 && threshold <= 1.0,
            "a fraction of black pixels in (0, 1]",
        )?;
        param::at_most(
            "blur",
            blur.len(),
            Preprocessor::MAX_BLUR,
            "at most 64 blur weights (Preprocessor::MAX_BLUR)",
        )?;
        // The blur visits (2 len - 1)^2 cells around each set cell: bound the whole image's work.
        let reach = (2 * blur.len()).saturating_sub(1).max(1);
        if (cols as u128) * (rows as u128) * (reach as u128).pow(2)
            > Preprocessor::MAX_BLUR_WORK as u128
        {
            return Err(InvalidParameter::new(
                "cols x rows x (2 blur - 1)^2",
                cols as f64 * rows as f64 * (reach as f64).powi(2),
                "at most 2^28 cell updates of the blur per image (Preprocessor::MAX_BLUR_WORK)",
            )
            .into());
        }
        if let Some(w) = blur.iter().find(|w| !(0.0..=1.0).contains(*w)) {
            return Err(
                InvalidParameter::new("blur", f64::from(*w), "blur weights in [0, 1]").into(),
            );
        }
        Ok(Preprocessor {
            width,
            height,
            cols,
            rows,
            threshold,
            black_level,
            blur,
            distance,
            combine,
        })
    }
}

mod runs;
pub(crate) use runs::RunCounts;

#[cfg(test)]
mod tests;
