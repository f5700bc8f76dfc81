//! Grayscale images, as the camera renders them.

use crate::error::{Error, Result};

/// A grayscale image, row by row from the top, one byte per pixel (0 black, 255 white).
///
/// ```
/// use robot_model::GrayImage;
/// let mut img = GrayImage::new(4, 3, 255)?;
/// img.set(1, 2, 0);
/// assert_eq!(img.get(1, 2), Some(0));
/// assert_eq!(img.get(4, 0), None);
/// assert!(GrayImage::new(0, 3, 0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GrayImage {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

impl GrayImage {
    /// A `width x height` image (both >= 1) filled with `value`.
    pub fn new(width: usize, height: usize, value: u8) -> Result<Self> {
        if width == 0 || height == 0 || width.checked_mul(height).is_none() {
            return Err(Error::InvalidParameter {
                name: "width x height",
                value: width as f64 * height as f64,
                expected: "an image of at least 1 x 1 pixels",
            });
        }
        let pixels = somrl_traits::memory::try_filled(width * height, value).ok_or(
            Error::InvalidParameter {
                name: "width x height",
                value: width as f64 * height as f64,
                expected: "an image that fits in memory",
            },
        )?;
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// An image from its pixels (row by row; exactly `width x height` of them).
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<u8>) -> Result<Self> {
        let mut img = Self::new(width, height, 0)?;
        if pixels.len() != img.pixels.len() {
            return Err(Error::ImageSize {
                width,
                height,
                found_width: pixels.len(),
                found_height: 1,
            });
        }
        img.pixels = pixels;
        Ok(img)
    }

    /// Ok if the image is `width x height`, else the error that names both sizes.
    pub(crate) fn check_size(&self, width: usize, height: usize) -> Result<()> {
        if self.width == width && self.height == height {
            return Ok(());
        }
        Err(Error::ImageSize {
            width,
            height,
            found_width: self.width,
            found_height: self.height,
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

    /// Every pixel, row by row.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    /// Every pixel, to draw on.
    pub fn pixels_mut(&mut self) -> &mut [u8] {
        &mut self.pixels
    }

    /// The pixel at column `x`, row `y`.
    pub fn get(&self, x: usize, y: usize) -> Option<u8> {
        (x < self.width && y < self.height).then(|| self.pixels[y * self.width + x])
    }

    /// Sets the pixel at column `x`, row `y`; returns `false` (and changes nothing) beyond the
    /// image, so that drawing clips at the edges.
    pub fn set(&mut self, x: usize, y: usize, value: u8) -> bool {
        let inside = x < self.width && y < self.height;
        if inside {
            self.pixels[y * self.width + x] = value;
        }
        inside
    }
}
