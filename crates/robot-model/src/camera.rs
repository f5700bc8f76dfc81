//! A forward-looking pinhole camera that sees the floor, the black band at the base of the wall,
//! and the wall.

use crate::arena::Arena;
use crate::builder::setter;
use crate::error::{Error, Result, extent};
use crate::geometry::direction;
use crate::image::GrayImage;
use crate::pose::Pose;
use somrl_traits::param::{self, InvalidParameter, ParamGuard};

/// What the camera sees, and in which gray levels.
///
/// Defaults ([`Scene::vsam`], the VSAM arena): the wall is 40 cm high and the boundary line at its
/// base, 5 cm high, is black (0); the floor is light (230), the wall gray (180), what is above the
/// wall darker gray (120).
///
/// The fields are private so that every scene holds what [`Scene::new`] checks; a file holds
/// every field and loading checks it the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SceneRaw")
)]
pub struct Scene {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    band_height: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    wall_height: f64,
    floor: u8,
    band: u8,
    wall: u8,
    above: u8,
}

/// A scene as a file holds it, before the checks of [`Scene::new`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SceneRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    band_height: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    wall_height: f64,
    floor: u8,
    band: u8,
    wall: u8,
    above: u8,
}

#[cfg(feature = "serde")]
impl TryFrom<SceneRaw> for Scene {
    type Error = Error;
    fn try_from(r: SceneRaw) -> Result<Self> {
        Self::new(
            r.band_height,
            r.wall_height,
            [r.floor, r.band, r.wall, r.above],
        )
    }
}

impl Scene {
    /// The VSAM paper's arena: a 40 cm wall with a 5 cm black line at its base.
    pub fn vsam() -> Self {
        Self {
            band_height: 5.0,
            wall_height: 40.0,
            floor: 230,
            band: 0,
            wall: 180,
            above: 120,
        }
    }

    /// A wall `wall_height` cm high (finite, > 0, at most
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE)) with a band `band_height` cm high at its base
    /// (finite, in [0, wall_height]), and the gray levels `[floor, band, wall, above]`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `wall_height` or `band_height` if it is out of range.
    pub fn new(band_height: f64, wall_height: f64, levels: [u8; 4]) -> Result<Self> {
        let wall_height = extent("wall_height", wall_height)?;
        let band_height = param::non_negative("band_height", band_height)?;
        param::check(
            "band_height",
            band_height,
            band_height <= wall_height,
            "a band no higher than the wall",
        )?;
        let [floor, band, wall, above] = levels;
        Ok(Self {
            band_height,
            wall_height,
            floor,
            band,
            wall,
            above,
        })
    }

    /// Height of the black band at the base of the wall, cm.
    pub fn band_height(&self) -> f64 {
        self.band_height
    }

    /// Height of the wall, cm.
    pub fn wall_height(&self) -> f64 {
        self.wall_height
    }

    /// Gray level of the floor.
    pub fn floor(&self) -> u8 {
        self.floor
    }

    /// Gray level of the band.
    pub fn band(&self) -> u8 {
        self.band
    }

    /// Gray level of the wall.
    pub fn wall(&self) -> u8 {
        self.wall
    }

    /// Gray level above the wall.
    pub fn above(&self) -> u8 {
        self.above
    }
}

/// A pinhole camera mounted on the robot at `height` cm, `forward` cm ahead of the body's
/// centre, looking along the heading, pitched down by `tilt` rad, with a horizontal field of view
/// `hfov` rad and square pixels.
///
/// Rendering casts one ray per column in the floor plane, at the column's azimuth, and classifies
/// each pixel of the column by where its ray meets the floor or the wall along that azimuth:
/// floor, band (wall height below `band_height`), wall, or above the wall. With no tilt this is
/// the exact pinhole image of a scene of vertical walls; with a tilt it is exact on the centre
/// column and on every row's horizon, and off-centre columns take the azimuth of their centre row
/// (an error of about 2 degrees at the corners of the default camera's image).
///
/// The default ([`Camera::vsam`]): 160 x 120 pixels, 60 degrees horizontal field of view, 20 cm
/// high, 20 degrees down, 5 cm ahead of the centre, so that the bottom row sees the floor 21 cm
/// ahead of the camera. (The paper gives only the image size.)
///
/// ```
/// use robot_model::{Arena, Camera, Pose, Scene};
/// let arena = Arena::new(90.0, 180.0)?;
/// let cam = Camera::vsam()?;
/// let img = cam.render(&arena, &Pose::new(45.0, 90.0, 0.0)?, &Scene::vsam())?;
/// assert_eq!((img.width(), img.height()), (160, 120));
/// // The bottom row sees the floor, the top row the wall.
/// assert_eq!(img.get(80, 119), Some(230));
/// assert_eq!(img.get(80, 0), Some(180));
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    width: usize,
    height: usize,
    cam_height: f64,
    forward: f64,
    tilt: f64,
    hfov: f64,
    /// Per column: azimuth relative to the heading, rad.
    azimuth: Vec<f64>,
    /// Per column, then per row: rise per cm of horizontal travel of the pixel's ray.
    slope: Vec<f64>,
}

impl Camera {
    /// The most pixels a camera has (2^22, e.g. 2048 x 2048): building a camera and rendering
    /// an image cost time in proportion to its pixels (a camera of 2^28 pixels, the limit before,
    /// took 27 s to build on the project's 2-core VM).
    pub const MAX_PIXELS: usize = 1 << 22;

    /// The parameters of a camera, each at the default camera's value until set (see
    /// [`CameraBuilder`]).
    ///
    /// ```
    /// use robot_model::Camera;
    /// let wide = Camera::builder().resolution(320, 240).hfov(90f64.to_radians()).build()?;
    /// assert_eq!((wide.width(), wide.height()), (320, 240));
    /// assert_eq!(Camera::builder().build()?, Camera::vsam()?);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn builder() -> CameraBuilder {
        CameraBuilder::new()
    }

    /// The default camera (see the type's docs): `Camera::builder().build()`.
    ///
    /// # Errors
    ///
    /// None in practice: the default parameters are valid (the `Result` is that of
    /// [`CameraBuilder::build`]).
    pub fn vsam() -> Result<Self> {
        Self::builder().build()
    }

    /// Width, pixels.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height, pixels.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Mounting height, cm.
    pub fn mounting_height(&self) -> f64 {
        self.cam_height
    }

    /// Pitch down, rad.
    pub fn tilt(&self) -> f64 {
        self.tilt
    }

    /// Horizontal field of view, rad.
    pub fn hfov(&self) -> f64 {
        self.hfov
    }

    /// The focal length, pixels.
    pub fn focal_length(&self) -> f64 {
        (self.width as f64 / 2.0) / (self.hfov / 2.0).tan()
    }

    /// Renders the view from a robot at `pose` into a new image.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if the image's memory cannot be reserved.
    pub fn render(&self, arena: &Arena, pose: &Pose, scene: &Scene) -> Result<GrayImage> {
        let mut img = GrayImage::new(self.width, self.height, scene.floor)?;
        self.render_into(arena, pose, scene, &mut img)?;
        Ok(img)
    }

    /// Renders into `img`, which must be the camera's size (no allocation).
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`] if `img` is not the camera's size.
    pub fn render_into(
        &self,
        arena: &Arena,
        pose: &Pose,
        scene: &Scene,
        img: &mut GrayImage,
    ) -> Result<()> {
        img.check_size(self.width, self.height)?;
        let origin = pose.position() + pose.heading() * self.forward;
        let range = 2.0 * (arena.width() + arena.height());
        let (w, h) = (self.width, self.height);
        let pixels = img.pixels_mut();
        for u in 0..w {
            let wall = arena
                .ray_cast(&origin, &direction(pose.theta + self.azimuth[u]), range)
                .unwrap_or(range);
            let slopes = &self.slope[u * h..(u + 1) * h];
            // The slopes fall monotonically down the column, and so does the height z = H + wall
            // s at which each ray meets the wall: the column is above / wall / band / floor from
            // top to bottom, with boundaries found by binary search.
            let h0 = self.cam_height;
            let above = slopes.partition_point(|s| h0 + wall * s >= scene.wall_height);
            let wall_end = slopes.partition_point(|s| h0 + wall * s >= scene.band_height);
            let band_end = slopes.partition_point(|s| !(*s < 0.0 && h0 <= -s * wall));
            let runs = [
                (0, above, scene.above),
                (above, wall_end.max(above), scene.wall),
                (
                    wall_end.max(above),
                    band_end.max(wall_end).max(above),
                    scene.band,
                ),
                (band_end.max(wall_end).max(above), h, scene.floor),
            ];
            for (start, end, value) in runs {
                for v in start..end {
                    pixels[v * w + u] = value;
                }
            }
        }
        Ok(())
    }
}

/// The parameters of a [`Camera`], checked together by [`build`](CameraBuilder::build); each
/// starts at the default camera's value ([`Camera::vsam`]: 160 x 120 pixels, 60 degrees of
/// horizontal field of view, 20 cm high, 5 cm ahead of the centre, 20 degrees down).
///
/// ```
/// use robot_model::{Camera, CameraBuilder};
/// let low = CameraBuilder::new().mounting_height(10.0).tilt(10f64.to_radians()).build()?;
/// assert_eq!(low.mounting_height(), 10.0);
/// assert!(Camera::builder().hfov(4.0).build().is_err()); // more than pi rad
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct CameraBuilder {
    width: usize,
    height: usize,
    hfov: f64,
    mounting_height: f64,
    forward: f64,
    tilt: f64,
}

impl Default for CameraBuilder {
    fn default() -> Self {
        Self {
            width: 160,
            height: 120,
            hfov: 60f64.to_radians(),
            mounting_height: 20.0,
            forward: 5.0,
            tilt: 20f64.to_radians(),
        }
    }
}

impl CameraBuilder {
    /// The default camera's parameters (the same as [`Camera::builder`]).
    ///
    /// ```
    /// assert_eq!(robot_model::CameraBuilder::new().build()?, robot_model::Camera::vsam()?);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// `width x height` pixels (each >= 1, at most [`Camera::MAX_PIXELS`] in all).
    ///
    /// ```
    /// let cam = robot_model::Camera::builder().resolution(80, 60).build()?;
    /// assert_eq!((cam.width(), cam.height()), (80, 60));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// ```
    /// let cam = robot_model::Camera::builder().resolution(80, 60).build()?;
    /// assert_eq!((cam.width(), cam.height()), (80, 60));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn resolution(mut self, width: usize, height: usize) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    setter!(
            /// The horizontal field of view, rad, in (0, pi).
    ///
    /// ```
    /// let cam = robot_model::Camera::builder().hfov(1.0).build()?;
    /// assert_eq!(cam.hfov(), 1.0);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
            ///
            /// ```
            /// let cam = robot_model::Camera::builder().hfov(1.0).build()?;
            /// assert_eq!(cam.hfov(), 1.0);
            /// # Ok::<(), robot_model::Error>(())
            /// ```
            hfov: f64
        );

    setter!(
        /// The height of the lens above the floor, cm (> 0, at most
        /// [`MAX_COORDINATE`](crate::MAX_COORDINATE)).
        ///
        /// ```
        /// let cam = robot_model::Camera::builder().mounting_height(30.0).build()?;
        /// assert_eq!(cam.mounting_height(), 30.0);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        mounting_height: f64
    );

    setter!(
        /// How far ahead of the body's centre the lens sits, cm (>= 0, at most
        /// [`MAX_COORDINATE`](crate::MAX_COORDINATE)).
        ///
        /// ```
        /// let cam = robot_model::Camera::builder().forward(0.0).build()?;
        /// assert_ne!(cam, robot_model::Camera::vsam()?);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        forward: f64
    );

    setter!(
        /// The pitch down from the horizontal, rad (finite; the camera must still see the floor).
        ///
        /// ```
        /// let cam = robot_model::Camera::builder().tilt(0.3).build()?;
        /// assert_eq!(cam.tilt(), 0.3);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        tilt: f64
    );

    /// The camera, once every parameter is checked. Building it costs `width x height` steps
    /// and 8 bytes per pixel (a table of the rays' slopes).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming the parameter out of range (`width x height` also
    /// when there are more than [`Camera::MAX_PIXELS`] pixels or the tables cannot be
    /// allocated); [`Error::CameraCannotSeeFloor`] if a row of pixels looks backward or no pixel
    /// sees the floor.
    ///
    /// ```
    /// let err = robot_model::Camera::builder().tilt(-1.0).build().unwrap_err();
    /// assert!(matches!(err, robot_model::Error::CameraCannotSeeFloor(_)));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn build(self) -> Result<Camera> {
        self.check()
    }
}

impl ParamGuard for CameraBuilder {
    type Checked = Camera;
    type Error = Error;

    fn check(self) -> Result<Camera> {
        let (width, height) = (self.width, self.height);
        let too_big = |expected| {
            Error::from(InvalidParameter::new(
                "width x height",
                width as f64 * height as f64,
                expected,
            ))
        };
        let n = match width.checked_mul(height) {
            Some(n) if n > 0 && n <= Camera::MAX_PIXELS => n,
            _ => return Err(too_big("between 1 and 2^22 pixels (Camera::MAX_PIXELS)")),
        };
        let hfov = param::positive("hfov", self.hfov)?;
        param::check(
            "hfov",
            hfov,
            hfov < std::f64::consts::PI,
            "a field of view below pi rad",
        )?;
        // Lengths within the arena's scale, so that rays from the camera stay finite.
        let cam_height = extent("mounting_height", self.mounting_height)?;
        let forward = param::check(
            "forward",
            self.forward,
            (0.0..=crate::MAX_COORDINATE).contains(&self.forward),
            "a finite length in [0, 1e9] cm",
        )?;
        let tilt = param::finite("tilt", self.tilt)?;
        let f = (width as f64 / 2.0) / (hfov / 2.0).tan();
        let (st, ct) = tilt.sin_cos();
        // Reserved fallibly: a camera too large for the machine is an error, not an abort.
        let mut slope = Vec::new();
        let mut azimuth = Vec::new();
        slope
            .try_reserve_exact(n)
            .and_then(|()| azimuth.try_reserve_exact(width))
            .map_err(|_| too_big("a camera whose tables (8 bytes per pixel) fit in memory"))?;
        for u in 0..width {
            let xc = (u as f64 + 0.5 - width as f64 / 2.0) / f;
            if ct <= 0.0 {
                return Err(Error::CameraCannotSeeFloor(
                    "the tilt points the camera backward",
                ));
            }
            azimuth.push((-xc).atan2(ct));
            for v in 0..height {
                let yc = (v as f64 + 0.5 - height as f64 / 2.0) / f;
                let fwd = ct - yc * st;
                if fwd <= 0.0 {
                    return Err(Error::CameraCannotSeeFloor(
                        "some rows of pixels look backward (tilt plus half the vertical field of view reaches pi/2)",
                    ));
                }
                let up = -st - yc * ct;
                slope.push(up / (fwd * fwd + xc * xc).sqrt());
            }
        }
        // The bottom row of the centre column looks down the most.
        if slope[(width / 2) * height + height - 1] >= 0.0 {
            return Err(Error::CameraCannotSeeFloor(
                "every pixel looks at or above the horizon",
            ));
        }
        Ok(Camera {
            width,
            height,
            cam_height,
            forward,
            tilt,
            hfov,
            azimuth,
            slope,
        })
    }
}
