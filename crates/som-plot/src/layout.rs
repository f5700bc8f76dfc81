//! Where each unit is drawn: the picture's size and the cell (square or hexagon) of each pixel.

use crate::error::{Error, Result};
use crate::font;
use som_core::{Lattice, Topology};

/// The most pixels a side of a picture may have.
pub const MAX_SIDE: u64 = 8192;
/// The most pixels a picture may have (16 Mi: 48 MiB of RGB).
pub const MAX_PIXELS: u64 = 1 << 24;

/// Blank pixels around the map and the scale bar.
pub(crate) const MARGIN: usize = 8;
/// The scale bar's height, and the gaps above and below it.
const BAR_GAP: usize = 6;
const BAR_HEIGHT: usize = 12;
const LABEL_GAP: usize = 4;

/// The geometry of one picture of a lattice: its size in pixels, where each unit's cell is,
/// where the scale bar is.
///
/// Units sit where [`Lattice::position`] puts them, row 0 at the top and column 0 at the left
/// (as the lattice's (row, column) reads, and as SOM Toolbox draws maps), `cell_pixels` pixels
/// per grid spacing. A pixel belongs to the unit whose centre is nearest to the pixel's centre
/// among all the points of the infinite lattice, and is background if that point is not a unit:
/// so a rectangular lattice's cells are squares and a hexagonal lattice's are regular hexagons
/// ("pointy top", one spacing across the flats, odd rows shifted right by half a cell as
/// som-core's odd-r layout puts them). A toroidal lattice is drawn unrolled, cut along its
/// seams: each unit once at its planar position, so units that are neighbours across a seam
/// sit at opposite edges of the picture (their U-matrix values include those neighbours; the
/// border between them is not drawn).
///
/// ```
/// use som_core::Lattice;
/// use som_plot::Picture;
///
/// let layout = Picture::builder().cell_pixels(20).scale_bar(false).build()?.layout(&Lattice::hexagonal(3, 4)?)?;
/// let (w, h) = layout.size();
/// assert!(w > 4 * 20 && h > 2 * 20);
/// for unit in 0..12 {
///     let (x, y) = layout.unit_pixel(unit);
///     assert_eq!(layout.unit_at(x, y), Some(unit));
/// }
/// assert_eq!(layout.unit_at(0, 0), None); // the margin
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    lattice: Lattice,
    scale: f64,
    /// The lattice coordinates of the map area's top-left corner.
    origin: (f64, f64),
    map: (usize, usize),
    bar: Option<usize>,
    size: (usize, usize),
}

/// Row spacing of a hexagonal lattice.
fn row_step(topology: Topology) -> f64 {
    match topology {
        Topology::Hexagonal => 3f64.sqrt() / 2.0,
        _ => 1.0,
    }
}

impl Layout {
    /// The layout of `lattice` at `cell_pixels` pixels per spacing, with a scale bar or not.
    pub(crate) fn new(lattice: &Lattice, cell_pixels: u32, scale_bar: bool) -> Result<Self> {
        let s = f64::from(cell_pixels);
        let (rows, cols) = (lattice.rows() as f64, lattice.cols() as f64);
        let hex = lattice.topology() == Topology::Hexagonal;
        // Half a cell beyond the outermost centres: 0.5 across the flats, the circumradius
        // 1/sqrt 3 at a hexagon's points; odd rows reach half a spacing further right.
        let (half_y, shift) = if hex {
            (
                1.0 / 3f64.sqrt(),
                if lattice.rows() > 1 { 0.5 } else { 0.0 },
            )
        } else {
            (0.5, 0.0)
        };
        let extent_x = cols + shift;
        let extent_y = (rows - 1.0) * row_step(lattice.topology()) + 2.0 * half_y;
        let map_w = (extent_x * s).ceil();
        let map_h = (extent_y * s).ceil();
        let label_w = (2 * font::MAX_CHARS * font::ADVANCE + MARGIN) as f64;
        let inner_w = if scale_bar { map_w.max(label_w) } else { map_w };
        let bar_h = if scale_bar {
            (BAR_GAP + BAR_HEIGHT + LABEL_GAP + font::HEIGHT) as f64
        } else {
            0.0
        };
        let width = inner_w + 2.0 * MARGIN as f64;
        let height = map_h + bar_h + 2.0 * MARGIN as f64;
        // The sizes are below 2^33 * 1024 + a few pixels, exact in f64.
        let too_large = Error::ImageTooLarge {
            width: width as u64,
            height: height as u64,
            max_side: MAX_SIDE,
            max_pixels: MAX_PIXELS,
        };
        if width > MAX_SIDE as f64 || height > MAX_SIDE as f64 || width * height > MAX_PIXELS as f64
        {
            return Err(too_large);
        }
        Ok(Self {
            lattice: *lattice,
            scale: s,
            origin: (-0.5, -half_y),
            map: (map_w as usize, map_h as usize),
            bar: scale_bar.then_some(MARGIN + map_h as usize + BAR_GAP),
            size: (width as usize, height as usize),
        })
    }

    /// The picture's (width, height) in pixels.
    pub fn size(&self) -> (usize, usize) {
        self.size
    }

    /// The pixel (x, y) at the centre of `unit`'s cell (x from the left, y from the top).
    ///
    /// # Panics
    ///
    /// If `unit` is not below the lattice's number of units.
    pub fn unit_pixel(&self, unit: usize) -> (usize, usize) {
        assert!(
            unit < self.lattice.n_units(),
            "unit {unit} beyond the lattice"
        );
        let (x, y) = self.lattice.position(unit);
        (
            MARGIN + ((x - self.origin.0) * self.scale) as usize,
            MARGIN + ((y - self.origin.1) * self.scale) as usize,
        )
    }

    /// The unit whose cell holds pixel (x, y), or `None` for the background (the margins, the
    /// scale bar, the corners between hexagons).
    pub fn unit_at(&self, x: usize, y: usize) -> Option<usize> {
        self.locate(x, y).map(|(u, _)| u)
    }

    /// The unit of pixel (x, y) and the pixel centre's position in lattice coordinates.
    pub(crate) fn locate(&self, x: usize, y: usize) -> Option<(usize, (f64, f64))> {
        let (mx, my) = (x.checked_sub(MARGIN)?, y.checked_sub(MARGIN)?);
        if mx >= self.map.0 || my >= self.map.1 {
            return None;
        }
        let px = self.origin.0 + (mx as f64 + 0.5) / self.scale;
        let py = self.origin.1 + (my as f64 + 0.5) / self.scale;
        let (r, c) = match self.lattice.topology() {
            Topology::Hexagonal => nearest_hexagonal(px, py),
            _ => (py.round() as i64, px.round() as i64),
        };
        let (r, c) = (usize::try_from(r).ok()?, usize::try_from(c).ok()?);
        Some((self.lattice.unit(r, c)?, (px, py)))
    }

    /// The map's pixel rows and columns (the area [`locate`](Self::locate) may find units in).
    pub(crate) fn map_pixels(&self) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        (MARGIN..MARGIN + self.map.0, MARGIN..MARGIN + self.map.1)
    }

    /// The scale bar's top row, if the picture has one; it spans the picture less the margins.
    pub(crate) fn bar(&self) -> Option<(usize, usize, usize)> {
        self.bar
            .map(|top| (top, BAR_HEIGHT, top + BAR_HEIGHT + LABEL_GAP))
    }
}

/// The (row, column) of the point of the infinite odd-r hexagonal lattice nearest to (x, y):
/// the nearest point lies in one of the two rows around y (any other row is at least one row
/// spacing, sqrt 3 / 2, further in y, more than the half spacing a nearer row can be off in x),
/// and in each row at the rounded column. Ties go to the upper row.
fn nearest_hexagonal(x: f64, y: f64) -> (i64, i64) {
    let h = row_step(Topology::Hexagonal);
    let r0 = (y / h).floor() as i64;
    let mut best = (r0, 0, f64::INFINITY);
    for r in [r0, r0 + 1] {
        let shift = 0.5 * (r.rem_euclid(2)) as f64;
        let c = (x - shift).round() as i64;
        let (dx, dy) = (x - (c as f64 + shift), y - r as f64 * h);
        let d2 = dx * dx + dy * dy;
        if d2 < best.2 {
            best = (r, c, d2);
        }
    }
    (best.0, best.1)
}
