use crate::arena::Arena;
use crate::body::Body;
use crate::builder::setter;
use crate::error::{Error, Result};
use crate::geometry::direction;
use rand::{Rng, RngExt};
use somrl_traits::param::{self, InvalidParameter, ParamGuard};

/// An ultrasonic range sensor as Webots models a sonar: the nearest echo among several rays
/// spread evenly over a cone, in whole centimetres 0-255, 255 meaning no echo (the NXT sensor's
/// range), with uniform noise, a minimum range, and optionally the specular loss of echo of a
/// real ultrasonic sensor: a ray that meets a surface more obliquely than the specular limit is
/// reflected away and returns no echo ([`UltrasonicBuilder::specular_limit`]).
///
/// Defaults ([`Ultrasonic::nxt`]): facing forward, a cone of +-15 degrees sampled by 5 rays,
/// mounted at the front of the body, noise +-3 cm, minimum range 3 cm (nearer echoes read 3),
/// maximum 255, no specular loss (an ideal cone that hears every surface it meets; the NXT
/// world turns the loss on, see `NxtConfig::paper`).
///
/// ```
/// use robot_model::{Arena, Body, Pose, Ultrasonic};
/// let arena = Arena::new(200.0, 100.0)?;
/// let sonar = Ultrasonic::builder().noise(0.0).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// // 8 cm body radius: the sensor sits at x = 108, 92 cm from the wall at x = 200.
/// let robot = Body::place(&arena, Pose::new(100.0, 50.0, 0.0)?, 8.0)?;
/// let d = sonar.read(&arena, &robot, &mut rng);
/// assert_eq!(d, 92);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds every field; loading checks it as [`UltrasonicBuilder::build`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "UltrasonicBuilder")
)]
pub struct Ultrasonic {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    angle: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    half_cone: f64,
    rays: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    min_range: f64,
    /// The largest angle of incidence (rad) that still returns an echo; `None`: every angle.
    #[cfg_attr(feature = "serde", serde(default))]
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::option"))]
    specular_limit: Option<f64>,
}

// A file is read as the parameters it holds, then built with their checks.
#[cfg(feature = "serde")]
impl TryFrom<UltrasonicBuilder> for Ultrasonic {
    type Error = Error;
    fn try_from(parameters: UltrasonicBuilder) -> Result<Self> {
        parameters.build()
    }
}

impl Ultrasonic {
    /// The most rays a cone has (1024): a reading casts each of them against every wall piece.
    pub const MAX_RAYS: usize = 1024;

    /// The NXT ultrasonic sensor (see the type's docs for the values).
    pub fn nxt() -> Self {
        Self {
            angle: 0.0,
            half_cone: 15f64.to_radians(),
            rays: 5,
            noise: 3.0,
            min_range: 3.0,
            specular_limit: None,
        }
    }

    /// The parameters of a sensor, each at the NXT sensor's value until set (see
    /// [`UltrasonicBuilder`]).
    ///
    /// ```
    /// use robot_model::Ultrasonic;
    /// let narrow = Ultrasonic::builder().half_cone(0.1).rays(3).noise(0.0).build()?;
    /// assert_eq!(narrow.rays(), 3);
    /// assert_eq!(Ultrasonic::builder().build()?, Ultrasonic::nxt());
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn builder() -> UltrasonicBuilder {
        Self::nxt().to_builder()
    }

    /// This sensor's parameters, to change some of them.
    ///
    /// ```
    /// use robot_model::Ultrasonic;
    /// let quiet = Ultrasonic::nxt().to_builder().noise(0.0).build()?;
    /// assert_eq!(quiet.noise(), 0.0);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn to_builder(&self) -> UltrasonicBuilder {
        UltrasonicBuilder {
            angle: self.angle,
            half_cone: self.half_cone,
            rays: self.rays,
            noise: self.noise,
            min_range: self.min_range,
            specular_limit: self.specular_limit,
        }
    }

    /// The same sensor as an ideal cone that hears every surface it meets, whatever the angle.
    pub fn without_specular(mut self) -> Self {
        self.specular_limit = None;
        self
    }

    /// The specular limit (rad), if the sensor has one.
    pub fn specular_limit(&self) -> Option<f64> {
        self.specular_limit
    }

    /// The direction the sensor faces, rad from the heading.
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// The cone's half-angle, rad.
    pub fn half_cone(&self) -> f64 {
        self.half_cone
    }

    /// The rays spread over the cone.
    pub fn rays(&self) -> usize {
        self.rays
    }

    /// The noise, +- cm.
    pub fn noise(&self) -> f64 {
        self.noise
    }

    /// The minimum range, cm.
    pub fn min_range(&self) -> f64 {
        self.min_range
    }

    /// The distance in cm without noise (`None`: no echo within 255 cm, or, with a specular
    /// limit, none from a surface met at a small enough angle), from a sensor on the rim of
    /// `body`.
    #[inline]
    pub fn range(&self, arena: &Arena, body: &Body) -> Option<f64> {
        let (pose, radius) = (body.pose(), body.radius());
        let facing = pose.theta + self.angle;
        let origin = pose.position() + direction(facing) * radius;
        let mut best: Option<f64> = None;
        // incidence <= limit exactly when cos(incidence) >= cos(limit), both in [0, pi/2].
        let min_cos = self.specular_limit.map(f64::cos);
        for i in 0..self.rays {
            let off = if self.rays == 1 {
                0.0
            } else {
                -self.half_cone + 2.0 * self.half_cone * i as f64 / (self.rays - 1) as f64
            };
            let echo = match min_cos {
                None => arena.ray_cast(&origin, &direction(facing + off), 255.0),
                // The ray stops at the first surface; glancing off it, it returns nothing.
                Some(min_cos) => arena
                    .ray_cast_incidence_cos(&origin, &direction(facing + off), 255.0)
                    .and_then(|(d, cos)| (cos >= min_cos).then_some(d)),
            };
            if let Some(d) = echo {
                best = Some(best.map_or(d, |b: f64| b.min(d)));
            }
        }
        best
    }

    /// A reading: the range plus noise, rounded to whole cm, at least the minimum range, 255 for
    /// no echo (or an echo that noise pushes to 255 or beyond). Draws one number from `rng` when
    /// there is an echo and noise.
    pub fn read<R: Rng + ?Sized>(&self, arena: &Arena, body: &Body, rng: &mut R) -> u8 {
        match self.range(arena, body) {
            None => 255,
            Some(d) => {
                let noisy = if self.noise > 0.0 {
                    d + self.noise * (2.0 * rng.random::<f64>() - 1.0)
                } else {
                    d
                };
                noisy.round().clamp(self.min_range.round(), 255.0) as u8
            }
        }
    }
}

/// The parameters of an [`Ultrasonic`] sensor, checked together by
/// [`build`](UltrasonicBuilder::build); each starts at the NXT sensor's value
/// ([`Ultrasonic::nxt`]: facing forward, +-15 degrees, 5 rays, noise +-3 cm, minimum range 3 cm,
/// no specular loss).
///
/// ```
/// use robot_model::{Ultrasonic, UltrasonicBuilder};
/// let side = UltrasonicBuilder::new().angle(90f64.to_radians()).min_range(5.0).build()?;
/// assert_eq!(side.min_range(), 5.0);
/// let err = Ultrasonic::builder().rays(0).build().unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "invalid parameter `rays` = 0: expected between 1 and 1024 rays (Ultrasonic::MAX_RAYS)"
/// );
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// With the `serde` feature it reads the fields of an [`Ultrasonic`]'s file (unchecked: the
/// checks are `build`'s; a file without `specular_limit` has none).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[must_use = "a builder does nothing until `build` is called"]
pub struct UltrasonicBuilder {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    angle: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    half_cone: f64,
    rays: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    min_range: f64,
    #[cfg_attr(
        feature = "serde",
        serde(default, with = "somrl_traits::serde_float::option")
    )]
    specular_limit: Option<f64>,
}

impl Default for UltrasonicBuilder {
    fn default() -> Self {
        Ultrasonic::builder()
    }
}

impl UltrasonicBuilder {
    /// The NXT sensor's parameters (the same as [`Ultrasonic::builder`]).
    pub fn new() -> Self {
        Self::default()
    }

    setter!(
        /// The direction the sensor faces, rad from the heading (finite).
        ///
        /// ```
        /// let side = robot_model::Ultrasonic::builder().angle(1.0).build()?;
        /// assert_eq!(side.angle(), 1.0);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        angle: f64
    );

    setter!(
        /// The cone's half-angle, rad, in [0, pi/2).
        ///
        /// ```
        /// let s = robot_model::Ultrasonic::builder().half_cone(0.0).build()?;
        /// assert_eq!(s.half_cone(), 0.0);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        half_cone: f64
    );

    setter!(
        /// The rays spread evenly over the cone (at least 1, at most [`Ultrasonic::MAX_RAYS`]).
        ///
        /// ```
        /// let s = robot_model::Ultrasonic::builder().rays(9).build()?;
        /// assert_eq!(s.rays(), 9);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        rays: usize
    );

    setter!(
        /// Uniform noise of +-`noise` cm (finite, >= 0).
        ///
        /// ```
        /// let s = robot_model::Ultrasonic::builder().noise(1.0).build()?;
        /// assert_eq!(s.noise(), 1.0);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        noise: f64
    );

    setter!(
        /// The minimum range, cm, in (0, 255): nearer echoes read it.
        ///
        /// ```
        /// let s = robot_model::Ultrasonic::builder().min_range(6.0).build()?;
        /// assert_eq!(s.min_range(), 6.0);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        min_range: f64
    );

    /// Specular reflection: a ray whose angle of incidence on the surface
    /// it meets ([`crate::Segment::incidence`], 0 head-on) exceeds `max_incidence` rad returns no
    /// echo, as the sound of a real sonar glances off a smooth oblique wall; the reading is the
    /// nearest echo of the rays that return one, 255 when none does. The cone's half-angle adds
    /// to it: with a +-15 degree cone and a 35 degree limit the sonar still hears a flat wall
    /// faced up to 50 degrees off its normal.
    ///
    /// ```
    /// use robot_model::{Arena, Body, Pose, Ultrasonic};
    /// let arena = Arena::new(200.0, 1000.0)?;
    /// let sonar = Ultrasonic::builder().noise(0.0).specular_limit(35f64.to_radians()).build()?;
    /// # use rand::SeedableRng;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    /// // Facing the wall at x = 200 head-on: an echo; 60 degrees off its normal (rays at 45 to
    /// // 75 degrees): none, though the wall is within 255 cm.
    /// let head_on = Body::place(&arena, Pose::new(100.0, 500.0, 0.0)?, 8.0)?;
    /// let oblique = Body::place(&arena, Pose::new(100.0, 500.0, 60f64.to_radians())?, 8.0)?;
    /// assert_eq!(sonar.read(&arena, &head_on, &mut rng), 92);
    /// assert_eq!(sonar.read(&arena, &oblique, &mut rng), 255);
    /// assert!(sonar.without_specular().read(&arena, &oblique, &mut rng) < 255);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// Checked by [`build`](Self::build): finite and in (0, pi/2) rad (at pi/2 or more nothing
    /// is lost: use [`without_specular`](Self::without_specular)).
    pub fn specular_limit(mut self, max_incidence: f64) -> Self {
        self.specular_limit = Some(max_incidence);
        self
    }

    /// No specular loss: an ideal cone that hears every surface it meets.
    ///
    /// ```
    /// let s = robot_model::Ultrasonic::builder().specular_limit(0.5).without_specular().build()?;
    /// assert_eq!(s.specular_limit(), None);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn without_specular(mut self) -> Self {
        self.specular_limit = None;
        self
    }

    /// The sensor, once every parameter is checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `angle` if it is not finite, `half_cone` outside
    /// [0, pi/2), `rays` outside 1..=[`Ultrasonic::MAX_RAYS`], `noise` negative or not finite,
    /// `min_range` outside (0, 255), `max_incidence` (the specular limit) outside (0, pi/2).
    ///
    /// ```
    /// let err = robot_model::Ultrasonic::builder().half_cone(2.0).build().unwrap_err();
    /// assert!(err.to_string().contains("`half_cone`"));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn build(self) -> Result<Ultrasonic> {
        self.check()
    }
}

impl ParamGuard for UltrasonicBuilder {
    type Checked = Ultrasonic;
    type Error = Error;

    fn check(self) -> Result<Ultrasonic> {
        use std::f64::consts::FRAC_PI_2;
        let half_cone = param::non_negative("half_cone", self.half_cone)?;
        param::check(
            "half_cone",
            half_cone,
            half_cone < FRAC_PI_2,
            "a half-cone angle in [0, pi/2) rad",
        )?;
        if self.rays == 0 || self.rays > Ultrasonic::MAX_RAYS {
            return Err(InvalidParameter::new(
                "rays",
                self.rays as f64,
                "between 1 and 1024 rays (Ultrasonic::MAX_RAYS)",
            )
            .into());
        }
        let min_range = param::positive("min_range", self.min_range)?;
        param::check(
            "min_range",
            min_range,
            min_range < 255.0,
            "a minimum range below 255 cm",
        )?;
        let specular_limit = match self.specular_limit {
            None => None,
            Some(limit) => {
                let m = param::positive("max_incidence", limit)?;
                Some(param::check(
                    "max_incidence",
                    m,
                    m < FRAC_PI_2,
                    "a specular limit in (0, pi/2) rad",
                )?)
            }
        };
        Ok(Ultrasonic {
            angle: param::finite("angle", self.angle)?,
            half_cone,
            rays: self.rays,
            noise: param::non_negative("noise", self.noise)?,
            min_range,
            specular_limit,
        })
    }
}
