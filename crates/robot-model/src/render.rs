//! Top-down pictures of an arena with a trajectory, for figures.

use crate::arena::Arena;
use crate::error::Result;
use crate::geometry::{Point, Polygon};
use crate::pose::Pose;
use somrl_traits::param::{self, InvalidParameter};

/// An RGB image, row by row from the top, three bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

impl RgbImage {
    /// An image from its pixels: row by row, R, G, B, exactly `3 x width x height` bytes.
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`](crate::Error::ImageSize) (with the bytes given as a found width of
    /// that many and a height of 3) if a side is 0 or the byte count is not `3 x width x height`.
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<u8>) -> crate::Result<Self> {
        if width == 0
            || height == 0
            || Some(pixels.len()) != width.checked_mul(height).and_then(|n| n.checked_mul(3))
        {
            return Err(crate::Error::ImageSize {
                width,
                height,
                found_width: pixels.len(),
                found_height: 3,
            });
        }
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// Width, pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height, pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels, row by row, R, G, B.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    /// The colour at column `x`, row `y`.
    pub fn get(&self, x: usize, y: usize) -> Option<[u8; 3]> {
        (x < self.width && y < self.height).then(|| {
            let i = 3 * (y * self.width + x);
            [self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]
        })
    }

    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let i = 3 * (y as usize * self.width + x as usize);
            self.pixels[i..i + 3].copy_from_slice(&c);
        }
    }
}

/// Draws an arena seen from above at `scale` pixels per cm (> 0), with y up.
///
/// ```
/// use robot_model::{Arena, Pose, TopDown};
/// let arena = Arena::new(90.0, 180.0)?;
/// let path = [Pose::new(20.0, 20.0, 0.0)?, Pose::new(60.0, 150.0, 0.0)?];
/// let img = TopDown::new(&arena, 2.0)?.trajectory(&path, [200, 0, 0]).robot(&path[1], 10.0, [0, 0, 200]).finish();
/// assert_eq!((img.width(), img.height()), (180 + 1, 360 + 1));
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct TopDown {
    img: RgbImage,
    scale: f64,
    height_cm: f64,
}

impl TopDown {
    /// The most pixels a picture has (2^24, e.g. 4096 x 4096; 48 MiB of RGB): drawing costs
    /// time in proportion to the pixels of each shape's bounding box.
    pub const MAX_PIXELS: usize = 1 << 24;

    /// The floor (white), walls and obstacles (dark gray), at most
    /// [`MAX_PIXELS`](Self::MAX_PIXELS) pixels.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `scale` if it is not
    /// finite and > 0, or if the picture would have more than `MAX_PIXELS` pixels or its memory
    /// cannot be reserved.
    pub fn new(arena: &Arena, scale: f64) -> Result<Self> {
        let scale = param::positive("scale", scale)?;
        let (wf, hf) = (
            (arena.width() * scale).ceil() + 1.0,
            (arena.height() * scale).ceil() + 1.0,
        );
        let too_big = |expected| InvalidParameter::new("scale", scale, expected);
        // Checked in floating point before any cast (the sides are finite or +inf, never NaN):
        // the sides are then exact integers.
        if wf * hf > Self::MAX_PIXELS as f64 {
            return Err(too_big(
                "a scale that draws the arena in at most 2^24 pixels (TopDown::MAX_PIXELS)",
            )
            .into());
        }
        let (w, h) = (wf as usize, hf as usize);
        let pixels = somrl_traits::__private::try_filled(3 * w * h, 255u8)
            .ok_or_else(|| too_big("a picture that fits in memory"))?;
        let mut t = Self {
            img: RgbImage {
                width: w,
                height: h,
                pixels,
            },
            scale,
            height_cm: arena.height(),
        };
        for o in arena.obstacles() {
            t = t.region(o, [90, 90, 90]);
        }
        for s in arena.segments() {
            t.line(s.a, s.b, [40, 40, 40]);
        }
        Ok(t)
    }

    fn to_px(&self, p: Point) -> (f64, f64) {
        (p.x * self.scale, (self.height_cm - p.y) * self.scale)
    }

    /// Draws the segment from `a` to `b`, one dot per pixel along its longer side. Only the
    /// part within the picture is stepped through, so that the cost is bounded by the
    /// picture's size whatever the ends (a segment with a non-finite end is not drawn).
    fn line(&mut self, a: Point, b: Point, c: [u8; 3]) {
        let (a, b) = (self.to_px(a), self.to_px(b));
        if ![a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) {
            return;
        }
        let n = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().max(1.0);
        // The range of t in [0, 1] over which the dot lies within a pixel of the picture
        // (Liang-Barsky clipping against [-1, w] x [-1, h]).
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p0, d, hi) in [
            (a.0, b.0 - a.0, self.img.width as f64),
            (a.1, b.1 - a.1, self.img.height as f64),
        ] {
            if d == 0.0 {
                if p0 < -1.0 || p0 > hi {
                    return;
                }
            } else {
                let (ta, tb) = ((-1.0 - p0) / d, (hi - p0) / d);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
        }
        if t0 > t1 {
            return;
        }
        // Whole steps i with i / n in [t0, t1], stepping through at most the picture's extent.
        let (i0, i1) = ((t0 * n).floor() as usize, (t1 * n).ceil() as usize);
        let n_steps = n as usize;
        for i in i0..=i1.min(n_steps) {
            let t = i as f64 / n;
            self.img.put(
                (a.0 + (b.0 - a.0) * t).round() as i64,
                (a.1 + (b.1 - a.1) * t).round() as i64,
                c,
            );
        }
    }

    /// Fills `region` (a light, a goal) with colour `c` (the part of it within the picture).
    pub fn region(mut self, region: &Polygon, c: [u8; 3]) -> Self {
        let (x0, y0, x1, y1) = region.bounds();
        let (px0, py1) = self.to_px(Point::new(x0, y0));
        let (px1, py0) = self.to_px(Point::new(x1, y1));
        // Clamped to the picture, so that a region far larger than it costs no more than it.
        let (w, h) = (self.img.width as f64, self.img.height as f64);
        let (px0, px1) = (px0.floor().clamp(0.0, w), px1.ceil().clamp(-1.0, w - 1.0));
        let (py0, py1) = (py0.floor().clamp(0.0, h), py1.ceil().clamp(-1.0, h - 1.0));
        for py in py0 as i64..=py1 as i64 {
            for px in px0 as i64..=px1 as i64 {
                let p = Point::new(
                    px as f64 / self.scale,
                    self.height_cm - py as f64 / self.scale,
                );
                if region.contains(&p) {
                    self.img.put(px, py, c);
                }
            }
        }
        self
    }

    /// Draws the path through `poses` in colour `c`.
    pub fn trajectory(mut self, poses: &[Pose], c: [u8; 3]) -> Self {
        for w in poses.windows(2) {
            self.line(w[0].position(), w[1].position(), c);
        }
        self
    }

    /// Draws a robot of `radius` cm at `pose`: its outline and a heading tick.
    pub fn robot(mut self, pose: &Pose, radius: f64, c: [u8; 3]) -> Self {
        let n = 64;
        for i in 0..n {
            let (a0, a1) = (
                i as f64 / n as f64 * std::f64::consts::TAU,
                (i + 1) as f64 / n as f64 * std::f64::consts::TAU,
            );
            let p0 = pose.position() + crate::geometry::direction(a0) * radius;
            let p1 = pose.position() + crate::geometry::direction(a1) * radius;
            self.line(p0, p1, c);
        }
        self.line(
            pose.position(),
            pose.position() + pose.heading() * radius,
            c,
        );
        self
    }

    /// The picture.
    pub fn finish(self) -> RgbImage {
        self.img
    }
}
