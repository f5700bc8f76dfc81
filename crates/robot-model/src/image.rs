//! Grayscale images, as the camera renders them.

use crate::error::{Error, Result};
use somrl_traits::InvalidParameter;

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
///
/// A file holds `{"width": .., "height": .., "pixels": [..]}`; loading refuses what
/// [`GrayImage::from_pixels`] refuses (no allocation beyond the pixels the file holds).
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "GrayImageRaw")
)]
pub struct GrayImage {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

/// An image as a file holds it, before the checks of [`GrayImage::from_pixels`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct GrayImageRaw {
    width: usize,
    height: usize,
    pixels: Vec<u8>,
}

#[cfg(feature = "serde")]
impl TryFrom<GrayImageRaw> for GrayImage {
    type Error = Error;
    fn try_from(raw: GrayImageRaw) -> Result<Self> {
        Self::from_pixels(raw.width, raw.height, raw.pixels)
    }
}

/// `width x height` if both are >= 1 and the product fits in `usize`.
pub(crate) fn pixel_count(width: usize, height: usize) -> Result<usize> {
    match width.checked_mul(height) {
        Some(n) if n > 0 => Ok(n),
        _ => Err(InvalidParameter::new(
            "width x height",
            width as f64 * height as f64,
            "an image of at least 1 x 1 pixels whose pixel count fits in usize",
        )
        .into()),
    }
}

impl GrayImage {
    /// A `width x height` image (both >= 1) filled with `value`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `width x height` if a side is 0, the pixel count
    /// overflows `usize`, or the memory for the pixels cannot be reserved.
    pub fn new(width: usize, height: usize, value: u8) -> Result<Self> {
        let n = pixel_count(width, height)?;
        let pixels = somrl_traits::__private::try_filled(n, value).ok_or(InvalidParameter::new(
            "width x height",
            width as f64 * height as f64,
            "an image that fits in memory",
        ))?;
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// An image from its pixels (row by row; exactly `width x height` of them). Allocates
    /// nothing: the sizes are checked against the pixels given.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `width x height` if a side is 0 or the pixel count
    /// overflows `usize`; [`Error::ImageSize`] (with the pixels given as a found width of that
    /// many and a height of 1) if there are not exactly `width x height` pixels.
    pub fn from_pixels(width: usize, height: usize, pixels: Vec<u8>) -> Result<Self> {
        if pixel_count(width, height)? != pixels.len() {
            return Err(Error::ImageSize {
                width,
                height,
                found_width: pixels.len(),
                found_height: 1,
            });
        }
        Ok(Self {
            width,
            height,
            pixels,
        })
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
