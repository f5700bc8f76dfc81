//! A forward-looking pinhole camera that sees the floor, the black band at the base of the wall,
//! and the wall.

use crate::arena::Arena;
use crate::builder::setter;
use crate::error::{Error, Result, extent};
use crate::geometry::direction;
use crate::image::GrayImage;
use crate::pose::Pose;
use crate::preprocess::{Preprocessor, RunCounts};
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

    /// The gray levels of a column's runs, top to bottom: above the wall, wall, band, floor.
    pub(crate) fn levels(&self) -> [u8; 4] {
        [self.above, self.wall, self.band, self.floor]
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
    /// Per column: the library's sine and cosine of the azimuth, for the directions from the
    /// angle sum (`rays`).
    azimuth_sin_cos: Vec<(f64, f64)>,
    /// Per pixel: rise per cm of horizontal travel of the pixel's ray; row by row on a
    /// `monotone` camera (so that the walks of neighbouring columns read the same cache lines),
    /// else column by column (each column a slice for the binary search).
    slope: Vec<f64>,
    /// Whether every column's slopes fall (or stay) from top to bottom, as a pinhole camera's
    /// do: then each run boundary is found by walking from the previous column's (else by a
    /// binary search, whose answer on a monotone column is the same).
    monotone: bool,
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
        self.render_runs(arena, pose, scene, img, &mut ());
        Ok(())
    }

    /// Renders into `img` (as [`Camera::render_into`]) and returns its features,
    /// `pre.features(img)` bit for bit: the black pixels of each cell are counted from the runs
    /// of each column (above the wall, wall, band, floor) as they are rendered, not from the
    /// pixels (two updates a black run rather than a test a pixel).
    ///
    /// # Errors
    ///
    /// [`Error::ImageSize`] if `img` is not the camera's size or `pre` does not take images of
    /// that size; [`Error::InvalidParameter`] if the counts' memory cannot be reserved.
    ///
    /// ```
    /// use robot_model::{Arena, Camera, GrayImage, Pose, Preprocessor, Scene};
    /// let (arena, cam, pre) = (Arena::new(90.0, 180.0)?, Camera::vsam()?, Preprocessor::vsam());
    /// let mut img = GrayImage::new(160, 120, 0)?;
    /// let pose = Pose::new(20.0, 150.0, 1.0)?;
    /// let features = cam.render_features(&arena, &pose, &Scene::vsam(), &pre, &mut img)?;
    /// assert_eq!(features, pre.features(&img)?);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn render_features(
        &self,
        arena: &Arena,
        pose: &Pose,
        scene: &Scene,
        pre: &Preprocessor,
        img: &mut GrayImage,
    ) -> Result<Vec<f32>> {
        img.check_size(self.width, self.height)?;
        img.check_size(pre.image_size().0, pre.image_size().1)?;
        let mut counts = RunCounts::new(pre, scene.levels())?;
        self.render_runs(arena, pose, scene, img, &mut counts);
        Ok(pre.features_of_cells(counts.cells()))
    }

    /// [`Camera::render_into`]'s work on an image of the camera's size, with each block of
    /// columns' run ends (as [`Camera::column_ends`] gives them) handed to `runs` in order.
    fn render_runs(
        &self,
        arena: &Arena,
        pose: &Pose,
        scene: &Scene,
        img: &mut GrayImage,
        runs: &mut impl RunSink,
    ) {
        if self.height <= usize::from(u8::MAX) {
            self.render_blocks::<u8>(arena, pose, scene, img.pixels_mut(), runs);
        } else {
            self.render_blocks::<u32>(arena, pose, scene, img.pixels_mut(), runs);
        }
    }

    /// [`Camera::render_into`]'s work on an image of the camera's size, the run ends held as
    /// `E` (which must hold the height).
    fn render_blocks<E: RunEnd>(
        &self,
        arena: &Arena,
        pose: &Pose,
        scene: &Scene,
        pixels: &mut [u8],
        runs: &mut impl RunSink,
    ) {
        let origin = pose.position() + pose.heading() * self.forward;
        let range = 2.0 * (arena.width() + arena.height());
        let (w, h) = (self.width, self.height);
        let levels = scene.levels();
        // The previous column's boundaries: the wall's distance changes little from one column
        // to the next, so each boundary is searched for from there.
        let mut hint = [h / 2; 3];
        let mut ends = [[E::default(); COLUMN_BLOCK]; 3];
        let (mut dx, mut dy, mut walls) = (
            [0.0; COLUMN_BLOCK],
            [0.0; COLUMN_BLOCK],
            [0.0; COLUMN_BLOCK],
        );
        // The directions from the angle sum, bounded (`rays`), on a monotone camera: the
        // binary search's columns take the library's.
        let bounded = self.monotone && pose.theta.abs() <= rays::MAX_HEADING;
        let (sin, cos) = pose.theta.sin_cos();
        let (mut lo, mut hi) = ([0.0; COLUMN_BLOCK], [0.0; COLUMN_BLOCK]);
        for u0 in (0..w).step_by(COLUMN_BLOCK) {
            let n = COLUMN_BLOCK.min(w - u0);
            if bounded {
                for i in 0..n {
                    let (s, c) = self.azimuth_sin_cos[u0 + i];
                    (dx[i], dy[i]) = (cos * c - sin * s, sin * c + cos * s);
                }
                rays::wall_bounds(
                    arena,
                    &origin,
                    &dx[..n],
                    &dy[..n],
                    range,
                    &mut lo[..n],
                    &mut hi[..n],
                );
                for i in 0..n {
                    let u = u0 + i;
                    let column = match self.ends_between(u, lo[i], hi[i], scene, &mut hint) {
                        Some(column) => column,
                        // The ends may differ within the bounds: the library's direction.
                        None => {
                            rays::note_library_column();
                            let d = direction(pose.theta + self.azimuth[u]);
                            let mut wall = [range];
                            arena.ray_cast_many(&origin, &[d.x], &[d.y], range, &mut wall);
                            self.column_ends(u, wall[0], scene, &mut hint)
                        }
                    };
                    for (end, e) in ends.iter_mut().zip(column) {
                        end[i] = E::narrow(e);
                    }
                }
            } else {
                // The block's rays, cast together (as `Arena::ray_cast`, bit for bit).
                for i in 0..n {
                    let d = direction(pose.theta + self.azimuth[u0 + i]);
                    (dx[i], dy[i]) = (d.x, d.y);
                }
                arena.ray_cast_many(&origin, &dx[..n], &dy[..n], range, &mut walls[..n]);
                for (i, wall) in walls[..n].iter().enumerate() {
                    let column = self.column_ends(u0 + i, *wall, scene, &mut hint);
                    for (end, e) in ends.iter_mut().zip(column) {
                        end[i] = E::narrow(e);
                    }
                }
            }
            let [above, wall, band] = &ends;
            let block = [&above[..n], &wall[..n], &band[..n]];
            fill_rows(pixels, w, u0, block, levels);
            runs.block(u0, block);
        }
    }

    /// Where column `u`'s runs end, top to bottom, for a wall `wall` cm away along its azimuth:
    /// above the wall in rows `0..ends[0]`, the wall to `ends[1]`, the band to `ends[2]`, the
    /// floor to the bottom. `hint` holds the previous column's boundaries and is updated.
    #[inline(always)]
    fn column_ends(&self, u: usize, wall: f64, scene: &Scene, hint: &mut [usize; 3]) -> [usize; 3] {
        let h = self.height;
        let ends = if self.monotone {
            self.walks(u, wall, scene, hint)
        } else {
            let slopes = &self.slope[u * h..(u + 1) * h];
            let h0 = self.cam_height;
            let search =
                |k: usize| slopes.partition_point(|s| boundary_test(k, *s, wall, h0, scene));
            [search(0), search(1), search(2)]
        };
        nest(ends)
    }

    /// [`Camera::column_ends`] for every wall distance in [`lo`, `hi`] on a monotone camera, if
    /// they are the same throughout (else `None`; `lo` NaN: not known). Each boundary's test is
    /// monotone in the distance for each row (z = H + wall s moves one way as the wall moves
    /// away), so where the boundaries at `lo` also hold at `hi`, every row's test is the same
    /// at both ends of the interval and so within it.
    #[inline(always)]
    fn ends_between(
        &self,
        u: usize,
        lo: f64,
        hi: f64,
        scene: &Scene,
        hint: &mut [usize; 3],
    ) -> Option<[usize; 3]> {
        if lo.is_nan() {
            return None;
        }
        let (w, h, h0) = (self.width, self.height, self.cam_height);
        let ends = self.walks(u, lo, scene, hint);
        let slope = |v: usize| self.slope[v * w + u];
        let holds = |k: usize| {
            let end = ends[k];
            (end == 0 || boundary_test(k, slope(end - 1), hi, h0, scene))
                && (end == h || !boundary_test(k, slope(end), hi, h0, scene))
        };
        (holds(0) & holds(1) & holds(2)).then(|| nest(ends))
    }

    /// The three boundaries of monotone column `u` for a wall `wall` cm away, each walked to
    /// from `hint` (updated), before [`nest`].
    #[inline(always)]
    fn walks(&self, u: usize, wall: f64, scene: &Scene, hint: &mut [usize; 3]) -> [usize; 3] {
        let (w, h, h0) = (self.width, self.height, self.cam_height);
        let slope = |v: usize| self.slope[v * w + u];
        // Each boundary by name (not a loop over k): the tests' match folds away.
        [
            walk(h, slope, &mut hint[0], |s| {
                boundary_test(0, s, wall, h0, scene)
            }),
            walk(h, slope, &mut hint[1], |s| {
                boundary_test(1, s, wall, h0, scene)
            }),
            walk(h, slope, &mut hint[2], |s| {
                boundary_test(2, s, wall, h0, scene)
            }),
        ]
    }
}

/// Whether the ray of slope `s` (rise per cm) from a lens `h0` cm high passes above boundary
/// `k` on a wall `wall` cm away: 0, the top of the wall; 1, the top of the band; 2, the foot of
/// the wall (the floor's test: the ray meets the floor beyond the wall, or not at all). The
/// slopes fall down a column (`monotone`), and so does the height z = h0 + wall s at which each
/// ray meets the wall: each test is true down to its boundary and false below it.
#[inline(always)]
fn boundary_test(k: usize, s: f64, wall: f64, h0: f64, scene: &Scene) -> bool {
    match k {
        0 => h0 + wall * s >= scene.wall_height,
        1 => h0 + wall * s >= scene.band_height,
        _ => !(s < 0.0 && h0 <= -s * wall),
    }
}

/// Each run starts where the one above it ends (the floor's test can end before the band's,
/// where the ray meets the floor short of the wall).
#[inline(always)]
fn nest(mut ends: [usize; 3]) -> [usize; 3] {
    ends[1] = ends[1].max(ends[0]);
    ends[2] = ends[2].max(ends[1]);
    ends
}

/// Columns rendered together: their boundaries are kept on the stack and their pixels written
/// row by row (contiguous bytes) rather than column by column.
const COLUMN_BLOCK: usize = 64;

/// The first row `v < len` at which `test(slope(v))` is false, for a test true down to a
/// boundary and false below it (a monotone column), found by walking from `hint` in as many
/// steps as the boundary is away from it (the same row as a binary search). `hint` becomes the
/// row found.
fn walk(
    len: usize,
    slope: impl Fn(usize) -> f64,
    hint: &mut usize,
    test: impl Fn(f64) -> bool,
) -> usize {
    let mut k = (*hint).min(len);
    while k > 0 && !test(slope(k - 1)) {
        k -= 1;
    }
    while k < len && test(slope(k)) {
        k += 1;
    }
    *hint = k;
    k
}

/// A run end as [`fill_rows`] compares it with the row index: a byte when the image has fewer
/// than 256 rows (so that the branch-free rows compare 16 pixels a vector), else a 32-bit word
/// (the height is below 2^22, [`Camera::MAX_PIXELS`]).
pub(crate) trait RunEnd: Copy + Ord + Default {
    /// The largest value.
    const MAX: Self;
    /// `x` (at most the height), narrowed.
    fn narrow(x: usize) -> Self;
    /// The value as an index.
    fn widen(self) -> usize;
    /// All ones where `row >= end`, else zero: a byte mask.
    #[inline(always)]
    fn past(row: Self, end: Self) -> u8 {
        0u8.wrapping_sub(u8::from(row >= end))
    }
}

impl RunEnd for u8 {
    const MAX: Self = u8::MAX;
    #[inline(always)]
    fn narrow(x: usize) -> Self {
        x as u8
    }
    #[inline(always)]
    fn widen(self) -> usize {
        usize::from(self)
    }
}

impl RunEnd for u32 {
    const MAX: Self = u32::MAX;
    #[inline(always)]
    fn narrow(x: usize) -> Self {
        x as u32
    }
    #[inline(always)]
    fn widen(self) -> usize {
        // A height below 2^22 (Camera::MAX_PIXELS).
        self as usize
    }
}

/// What is done with each block of columns' run ends besides filling the pixels.
pub(crate) trait RunSink {
    /// Columns `u0..u0 + n`'s run ends (`ends[k][i]`: column `u0 + i`'s `k`th, as
    /// [`Camera::column_ends`] gives them), blocks in order.
    fn block<E: RunEnd>(&mut self, u0: usize, ends: [&[E]; 3]);
}

/// Nothing besides the pixels.
impl RunSink for () {
    #[inline(always)]
    fn block<E: RunEnd>(&mut self, _: usize, _: [&[E]; 3]) {}
}

/// Writes columns `u0..u0 + n` of the `w`-wide image `pixels`, the n columns' run ends given
/// (`ends[0] <= ends[1] <= ends[2]` in each column, each at most the image's height), in the
/// gray levels `levels` (above, wall, band, floor). A row whose part is all one run is filled
/// whole.
#[inline(always)]
fn fill_rows<E: RunEnd>(pixels: &mut [u8], w: usize, u0: usize, ends: [&[E]; 3], levels: [u8; 4]) {
    let n = ends[0].len();
    let range = |e: &[E]| {
        e.iter().fold((E::MAX, E::default()), |(lo, hi), x| {
            (lo.min(*x), hi.max(*x))
        })
    };
    let [(a_lo, a_hi), (b_lo, b_hi), (c_lo, c_hi)] = ends.map(range);
    let [above, wall, band] = ends;
    let [l0, l1, l2, l3] = levels;
    let (d1, d2, d3) = (l0 ^ l1, l1 ^ l2, l2 ^ l3);
    // The rows in bands, top to bottom, each band's rows all one run (`Some(level)`) or mixed
    // (`None`): every column above the wall before the first column's wall starts (a_lo),
    // mixed to the last's (a_hi), all wall from there to the first band's start (b_lo), and so
    // on. Each band starts where the one before ends (a_hi can pass b_lo), so that the bands
    // cover the rows once, without a test per row.
    let h = pixels.len() / w;
    let mut start = 0;
    let bands = [
        (a_lo, Some(l0)),
        (a_hi, None),
        (b_lo, Some(l1)),
        (b_hi, None),
        (c_lo, Some(l2)),
        (c_hi, None),
        (E::narrow(h), Some(l3)),
    ];
    for (end, level) in bands {
        let end = end.widen().max(start);
        let rows = pixels[start * w..end * w].chunks_exact_mut(w);
        match level {
            Some(l) => {
                for row in rows {
                    let part = &mut row[u0..u0 + n];
                    match <&mut [u8; COLUMN_BLOCK]>::try_from(&mut *part) {
                        // A whole block's row at a constant size, written in place rather
                        // than by a call.
                        Ok(full) => *full = [l; COLUMN_BLOCK],
                        Err(_) => part.fill(l),
                    }
                }
            }
            // Branch-free, so that it runs on vectors: as the ends nest (a <= b <= c), each
            // boundary passed flips the level from one run's to the next's.
            None => {
                for (v, row) in (start..end).zip(rows) {
                    // Below the height, which the type holds (the caller's choice).
                    let v = E::narrow(v);
                    let part = &mut row[u0..u0 + n];
                    for (((p, a), b), c) in part.iter_mut().zip(above).zip(wall).zip(band) {
                        *p = l0
                            ^ (E::past(v, *a) & d1)
                            ^ (E::past(v, *b) & d2)
                            ^ (E::past(v, *c) & d3);
                    }
                }
            }
        }
        start = end;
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
    /// and 8 bytes per pixel (a table of the rays' slopes; 16 while it is built).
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
        let monotone = slope
            .chunks_exact(height)
            .all(|column| column.windows(2).all(|p| p[1] <= p[0]));
        if monotone {
            slope = rows_first(&slope, width, height)
                .map_err(|_| too_big("a camera whose tables (8 bytes per pixel) fit in memory"))?;
        }
        let mut azimuth_sin_cos = Vec::new();
        azimuth_sin_cos
            .try_reserve_exact(width)
            .map_err(|_| too_big("a camera whose tables (8 bytes per pixel) fit in memory"))?;
        azimuth_sin_cos.extend(azimuth.iter().map(|a| a.sin_cos()));
        Ok(Camera {
            width,
            height,
            cam_height,
            forward,
            tilt,
            hfov,
            azimuth,
            azimuth_sin_cos,
            slope,
            monotone,
        })
    }
}

/// The `width x height` table `columns` (column by column) row by row.
fn rows_first(
    columns: &[f64],
    width: usize,
    height: usize,
) -> std::result::Result<Vec<f64>, std::collections::TryReserveError> {
    let mut rows = Vec::new();
    rows.try_reserve_exact(columns.len())?;
    for v in 0..height {
        rows.extend((0..width).map(|u| columns[u * height + v]));
    }
    Ok(rows)
}

pub(crate) mod rays;

#[cfg(test)]
pub(crate) mod tests;
