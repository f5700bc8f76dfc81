use crate::arena::Arena;
use crate::error::{Error, Result, non_negative, positive};
use crate::geometry::direction;
use crate::pose::Pose;
use rand::{Rng, RngExt};

/// An ultrasonic range sensor as Webots models a sonar: the nearest echo among several rays
/// spread evenly over a cone, in whole centimetres 0-255, 255 meaning no echo (the NXT sensor's
/// range), with uniform noise, a minimum range, and optionally the specular loss of echo of a
/// real ultrasonic sensor: a ray that meets a surface more obliquely than the specular limit is
/// reflected away and returns no echo ([`Ultrasonic::with_specular_limit`]).
///
/// Defaults ([`Ultrasonic::nxt`]): facing forward, a cone of +-15 degrees sampled by 5 rays,
/// mounted at the front of the body, noise +-3 cm, minimum range 3 cm (nearer echoes read 3),
/// maximum 255, no specular loss (an ideal cone that hears every surface it meets; the NXT
/// world turns the loss on, see `NxtConfig::paper`).
///
/// ```
/// use robot_model::{Arena, Pose, Ultrasonic};
/// let arena = Arena::new(200.0, 100.0)?;
/// let sonar = Ultrasonic::nxt().with_noise(0.0)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// // 8 cm body radius: the sensor sits at x = 108, 92 cm from the wall at x = 200.
/// let d = sonar.read(&arena, &Pose::new(100.0, 50.0, 0.0)?, 8.0, &mut rng);
/// assert_eq!(d, 92);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds every field; loading checks it as the builder methods do.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "UltrasonicRaw")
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

/// A sensor as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct UltrasonicRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    angle: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    half_cone: f64,
    rays: usize,
    #[serde(with = "somrl_traits::serde_float::value")]
    noise: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    min_range: f64,
    #[serde(default)]
    #[serde(with = "somrl_traits::serde_float::option")]
    specular_limit: Option<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<UltrasonicRaw> for Ultrasonic {
    type Error = Error;
    fn try_from(raw: UltrasonicRaw) -> Result<Self> {
        let sensor = Self::nxt()
            .with_cone(raw.half_cone, raw.rays)?
            .with_noise(raw.noise)?
            .with_min_range(raw.min_range)?
            .facing(raw.angle)?;
        match raw.specular_limit {
            Some(limit) => sensor.with_specular_limit(limit),
            None => Ok(sensor),
        }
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

    /// The same sensor with specular reflection: a ray whose angle of incidence on the surface
    /// it meets ([`crate::Segment::incidence`], 0 head-on) exceeds `max_incidence` rad returns no
    /// echo, as the sound of a real sonar glances off a smooth oblique wall; the reading is the
    /// nearest echo of the rays that return one, 255 when none does. The cone's half-angle adds
    /// to it: with a +-15 degree cone and a 35 degree limit the sonar still hears a flat wall
    /// faced up to 50 degrees off its normal.
    ///
    /// ```
    /// use robot_model::{Arena, Pose, Ultrasonic};
    /// let arena = Arena::new(200.0, 1000.0)?;
    /// let sonar = Ultrasonic::nxt().with_noise(0.0)?.with_specular_limit(35f64.to_radians())?;
    /// # use rand::SeedableRng;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    /// // Facing the wall at x = 200 head-on: an echo; 60 degrees off its normal (rays at 45 to
    /// // 75 degrees): none, though the wall is within 255 cm.
    /// let (head_on, oblique) = (Pose::new(100.0, 500.0, 0.0)?, Pose::new(100.0, 500.0, 60f64.to_radians())?);
    /// assert_eq!(sonar.read(&arena, &head_on, 8.0, &mut rng), 92);
    /// assert_eq!(sonar.read(&arena, &oblique, 8.0, &mut rng), 255);
    /// assert!(sonar.without_specular().read(&arena, &oblique, 8.0, &mut rng) < 255);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] unless `max_incidence` is finite and in (0, pi/2) rad (at
    /// pi/2 or more nothing is lost: use [`Ultrasonic::without_specular`]).
    pub fn with_specular_limit(mut self, max_incidence: f64) -> Result<Self> {
        let m = positive("max_incidence", max_incidence)?;
        if m >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidParameter {
                name: "max_incidence",
                value: m,
                expected: "a specular limit in (0, pi/2) rad",
            });
        }
        self.specular_limit = Some(m);
        Ok(self)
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

    /// The same sensor with `rays` rays (at least 1, at most [`MAX_RAYS`](Self::MAX_RAYS))
    /// over a half-cone of `half_cone` rad (in [0, pi/2)).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `half_cone` or `rays` if it is out of range.
    pub fn with_cone(mut self, half_cone: f64, rays: usize) -> Result<Self> {
        let half_cone = non_negative("half_cone", half_cone)?;
        if half_cone >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::InvalidParameter {
                name: "half_cone",
                value: half_cone,
                expected: "a half-cone angle in [0, pi/2) rad",
            });
        }
        if rays == 0 || rays > Self::MAX_RAYS {
            return Err(Error::InvalidParameter {
                name: "rays",
                value: rays as f64,
                expected: "between 1 and 1024 rays (Ultrasonic::MAX_RAYS)",
            });
        }
        self.half_cone = half_cone;
        self.rays = rays;
        Ok(self)
    }

    /// The same sensor with uniform noise of +-`noise` cm (finite, >= 0).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `noise` if it is out of range.
    pub fn with_noise(mut self, noise: f64) -> Result<Self> {
        self.noise = non_negative("noise", noise)?;
        Ok(self)
    }

    /// The same sensor with a minimum range of `min_range` cm (in (0, 255)).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `min_range` if it is out of range.
    pub fn with_min_range(mut self, min_range: f64) -> Result<Self> {
        let m = positive("min_range", min_range)?;
        if m >= 255.0 {
            return Err(Error::InvalidParameter {
                name: "min_range",
                value: m,
                expected: "a minimum range below 255 cm",
            });
        }
        self.min_range = m;
        Ok(self)
    }

    /// The same sensor facing `angle` rad from the heading.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `angle` if it is not finite.
    pub fn facing(mut self, angle: f64) -> Result<Self> {
        self.angle = crate::error::finite("angle", angle)?;
        Ok(self)
    }

    /// The distance in cm without noise (`None`: no echo within 255 cm, or, with a specular
    /// limit, none from a surface met at a small enough angle), from a sensor at the edge of a
    /// body of `radius` cm at `pose`.
    #[inline]
    pub fn range(&self, arena: &Arena, pose: &Pose, radius: f64) -> Option<f64> {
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
    pub fn read<R: Rng + ?Sized>(
        &self,
        arena: &Arena,
        pose: &Pose,
        radius: f64,
        rng: &mut R,
    ) -> u8 {
        match self.range(arena, pose, radius) {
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
