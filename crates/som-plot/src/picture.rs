//! [`Picture`]: how values are drawn (cell size, colour map, range, scale bar), and the drawing.

use crate::error::Result;
use crate::layout::{Layout, MARGIN};
use crate::{ColourMap, NeighborDistance, UnitValues, font};
use som_core::Lattice;
use somrl_traits::InvalidParameter;
use std::io::Write;

/// How a picture is drawn: `cell_pixels` pixels per grid spacing (default 24), a
/// [`ColourMap`] (default [`ColourMap::Viridis`]), the range of values the colour map spans
/// (default: the smallest to the largest value drawn; values outside a given range take the
/// end colours), a scale bar under the map (default on: the colour map from left to right, the
/// range's ends written under its ends), and, for a U-matrix, the width of the borders between
/// neighbouring cells that show the distance between their weights (default 0.3 of a spacing;
/// 0 draws the units only).
///
/// A constant picture (all values equal, no range given) is drawn in the colour map's middle.
/// The background is white. See [`Layout`] for where units go; a picture has at most
/// [`MAX_SIDE`](crate::MAX_SIDE) pixels a side and [`MAX_PIXELS`](crate::MAX_PIXELS) pixels.
///
/// ```
/// use som_plot::{ColourMap, Picture};
///
/// let picture = Picture::builder()
///     .cell_pixels(16)
///     .colour_map(ColourMap::Greys)
///     .range(0.0, 10.0)
///     .scale_bar(false)
///     .border(0.0)
///     .build()?;
/// assert_eq!(picture.colour(10.0, (0.0, 10.0)), [0, 0, 0]);
/// assert!(Picture::builder().range(1.0, 1.0).build().is_err());
/// # Ok::<(), som_plot::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    cell_pixels: u32,
    colour_map: ColourMap,
    range: Option<(f64, f64)>,
    scale_bar: bool,
    border: f64,
}

impl Default for Picture {
    fn default() -> Self {
        Self {
            cell_pixels: 24,
            colour_map: ColourMap::Viridis,
            range: None,
            scale_bar: true,
            border: 0.3,
        }
    }
}

/// The builder of a [`Picture`]: [`Picture::builder`], one method per option, then
/// [`build`](Self::build), which checks them.
///
/// ```
/// let picture = som_plot::Picture::builder().cell_pixels(40).build()?;
/// assert_eq!(picture, som_plot::Picture::builder().cell_pixels(40).build()?);
/// assert!(som_plot::Picture::builder().cell_pixels(5_000).build().is_err());
/// # Ok::<(), som_plot::Error>(())
/// ```
#[derive(Debug, Clone, Default)]
#[must_use = "a builder does nothing until build() is called"]
pub struct PictureBuilder {
    picture: Picture,
}

/// The smallest and largest `cell_pixels`.
const CELL_PIXELS: (u32, u32) = (2, 1024);

impl PictureBuilder {
    /// Pixels per grid spacing (the side of a square cell, the width of a hexagon across its
    /// flats): 2 to 1024.
    pub fn cell_pixels(mut self, pixels: u32) -> Self {
        self.picture.cell_pixels = pixels;
        self
    }

    /// The colour map.
    pub fn colour_map(mut self, colour_map: ColourMap) -> Self {
        self.picture.colour_map = colour_map;
        self
    }

    /// The values drawn in the colour map's ends: `low` and below in the colour of 0, `high`
    /// and above in that of 1 (for several pictures on one scale). Finite, `low < high`.
    pub fn range(mut self, low: f64, high: f64) -> Self {
        self.picture.range = Some((low, high));
        self
    }

    /// Whether to draw the scale bar.
    pub fn scale_bar(mut self, on: bool) -> Self {
        self.picture.scale_bar = on;
        self
    }

    /// The width of a U-matrix's borders, in grid spacings: 0 (no borders) to 0.8.
    pub fn border(mut self, width: f64) -> Self {
        self.picture.border = width;
        self
    }

    /// The checked picture.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for `cell_pixels` outside 2..=1024, a range that is not
    /// finite with `low < high`, a border outside [0, 0.8].
    pub fn build(self) -> Result<Picture> {
        let p = self.picture;
        if !(CELL_PIXELS.0..=CELL_PIXELS.1).contains(&p.cell_pixels) {
            return Err(InvalidParameter::new(
                "cell_pixels",
                f64::from(p.cell_pixels),
                "2 to 1024 pixels per grid spacing",
            )
            .into());
        }
        if let Some((lo, hi)) = p.range {
            for (name, v) in [("range low", lo), ("range high", hi)] {
                if !v.is_finite() {
                    return Err(InvalidParameter::new(name, v, "a finite number").into());
                }
            }
            if lo >= hi {
                return Err(InvalidParameter::new(
                    "range high",
                    hi,
                    "a number above the range's low end",
                )
                .into());
            }
        }
        if !(0.0..=0.8).contains(&p.border) {
            return Err(InvalidParameter::new(
                "border",
                p.border,
                "a width of 0 to 0.8 grid spacings",
            )
            .into());
        }
        Ok(p)
    }
}

impl Picture {
    /// A builder starting from the defaults.
    pub fn builder() -> PictureBuilder {
        PictureBuilder::default()
    }

    /// Pixels per grid spacing.
    pub fn cell_pixels(&self) -> u32 {
        self.cell_pixels
    }

    /// The colour map.
    pub fn colour_map(&self) -> ColourMap {
        self.colour_map
    }

    /// The range the colour map spans, if one was given (else each picture's own values').
    pub fn range(&self) -> Option<(f64, f64)> {
        self.range
    }

    /// Whether a scale bar is drawn.
    pub fn scale_bar(&self) -> bool {
        self.scale_bar
    }

    /// The width of a U-matrix's borders, in grid spacings.
    pub fn border(&self) -> f64 {
        self.border
    }

    /// The geometry of this picture of `lattice`: its size, each unit's cell.
    ///
    /// # Errors
    ///
    /// [`Error::ImageTooLarge`](crate::Error::ImageTooLarge) if the picture would exceed the size limits.
    pub fn layout(&self, lattice: &Lattice) -> Result<Layout> {
        Layout::new(lattice, self.cell_pixels, self.scale_bar)
    }

    /// The colour `value` is drawn in when the colour map spans `range` (low, high): the
    /// colour of (value - low) / (high - low), computed without overflow for any finite
    /// numbers; the middle colour if low == high.
    ///
    /// ```
    /// use som_plot::{ColourMap, Picture};
    /// let p = Picture::default();
    /// assert_eq!(p.colour(-f64::MAX, (-f64::MAX, f64::MAX)), ColourMap::Viridis.colour(0.0));
    /// assert_eq!(p.colour(0.0, (-f64::MAX, f64::MAX)), ColourMap::Viridis.colour(0.5));
    /// ```
    pub fn colour(&self, value: f64, (low, high): (f64, f64)) -> [u8; 3] {
        // Halves first: high - low and value - low overflow for ranges wider than f64::MAX.
        // A span that halves to 0 (subnormal ends) counts as constant too.
        let span = high / 2.0 - low / 2.0;
        let t = if span > 0.0 {
            (value / 2.0 - low / 2.0) / span
        } else {
            0.5
        };
        self.colour_map.colour(t)
    }

    /// Draws `values` (and, for a U-matrix, the borders of `edges`) and writes the PNG.
    pub(crate) fn render<W: Write>(
        &self,
        values: &UnitValues,
        edges: &[NeighborDistance],
        writer: W,
    ) -> Result<()> {
        let layout = self.layout(values.lattice())?;
        let (width, height) = layout.size();
        let range = self.range.unwrap_or_else(|| {
            let (lo, hi) = values.range();
            edges.iter().fold((lo, hi), |(lo, hi), e| {
                (lo.min(e.distance), hi.max(e.distance))
            })
        });
        let mut buf = Vec::new();
        // Within MAX_PIXELS: at most 48 MiB; an allocation failure is reported, not aborted on.
        buf.try_reserve_exact(3 * width * height)
            .map_err(|_| std::io::Error::from(std::io::ErrorKind::OutOfMemory))?;
        buf.resize(3 * width * height, 255);
        let borders = self.borders(values.lattice(), edges);
        let half = self.border / 2.0;
        let (xs, ys) = layout.map_pixels();
        for y in ys {
            for x in xs.clone() {
                let Some((u, (px, py))) = layout.locate(x, y) else {
                    continue;
                };
                let mut value = values.values()[u];
                let (ux, uy) = values.lattice().position(u);
                let own = (px - ux).powi(2) + (py - uy).powi(2);
                let mut nearest = half;
                for &(nx, ny, d) in borders.get(u).into_iter().flatten() {
                    // Distance to the bisector of two centres one spacing apart.
                    let to_bisector = ((px - nx).powi(2) + (py - ny).powi(2) - own) / 2.0;
                    if to_bisector < nearest {
                        (nearest, value) = (to_bisector, d);
                    }
                }
                let i = 3 * (y * width + x);
                buf[i..i + 3].copy_from_slice(&self.colour(value, range));
            }
        }
        if let Some((top, bar_height, label_top)) = layout.bar() {
            let bar_w = width - 2 * MARGIN;
            for x in 0..bar_w {
                let c = self.colour_map.colour((x as f64 + 0.5) / bar_w as f64);
                for y in top..top + bar_height {
                    let i = 3 * (y * width + MARGIN + x);
                    buf[i..i + 3].copy_from_slice(&c);
                }
            }
            let (lo, hi) = (font::label(range.0), font::label(range.1));
            font::draw(&mut buf, width, (MARGIN, label_top), &lo);
            let hi_x = width - MARGIN - hi.len() * font::ADVANCE;
            font::draw(&mut buf, width, (hi_x, label_top), &hi);
        }
        let (w, h) = (width as u32, height as u32); // below MAX_SIDE
        let mut encoder = png::Encoder::new(writer, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut png = encoder.write_header()?;
        png.write_image_data(&buf)?;
        png.finish()?;
        Ok(())
    }

    /// For each unit, the centres of its neighbours drawn beside it (one spacing away in the
    /// plane: not across a torus's seam) with the distance between their weights; empty when
    /// there are no edges or no border is drawn.
    fn borders(&self, lattice: &Lattice, edges: &[NeighborDistance]) -> Vec<Vec<(f64, f64, f64)>> {
        if edges.is_empty() || self.border == 0.0 {
            return Vec::new();
        }
        let mut out = vec![Vec::new(); lattice.n_units()];
        for e in edges {
            let (a, b) = (lattice.position(e.a), lattice.position(e.b));
            if (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2) < 1.5 {
                out[e.a].push((b.0, b.1, e.distance));
                out[e.b].push((a.0, a.1, e.distance));
            }
        }
        out
    }
}
