use crate::arena::Arena;
use crate::error::{Error, Result, non_negative, positive};
use crate::geometry::direction;
use crate::pose::Pose;
use rand::{Rng, RngExt};

/// An ultrasonic range sensor as Webots models a sonar: the nearest echo among several rays
/// spread evenly over a cone, in whole centimetres 0-255, 255 meaning no echo (the NXT sensor's
/// range), with uniform noise and a minimum range.
///
/// Defaults ([`Ultrasonic::nxt`]): facing forward, a cone of +-15 degrees sampled by 5 rays,
/// mounted at the front of the body, noise +-3 cm, minimum range 3 cm (nearer echoes read 3),
/// maximum 255.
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
    angle: f64,
    half_cone: f64,
    rays: usize,
    noise: f64,
    min_range: f64,
}

/// A sensor as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct UltrasonicRaw {
    angle: f64,
    half_cone: f64,
    rays: usize,
    noise: f64,
    min_range: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<UltrasonicRaw> for Ultrasonic {
    type Error = Error;
    fn try_from(raw: UltrasonicRaw) -> Result<Self> {
        Self::nxt()
            .with_cone(raw.half_cone, raw.rays)?
            .with_noise(raw.noise)?
            .with_min_range(raw.min_range)?
            .facing(raw.angle)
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
        }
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

    /// The distance in cm without noise (`None`: no echo within 255 cm), from a sensor at the
    /// edge of a body of `radius` cm at `pose`.
    #[inline]
    pub fn range(&self, arena: &Arena, pose: &Pose, radius: f64) -> Option<f64> {
        let facing = pose.theta + self.angle;
        let origin = pose.position() + direction(facing) * radius;
        let mut best: Option<f64> = None;
        for i in 0..self.rays {
            let off = if self.rays == 1 {
                0.0
            } else {
                -self.half_cone + 2.0 * self.half_cone * i as f64 / (self.rays - 1) as f64
            };
            if let Some(d) = arena.ray_cast(&origin, &direction(facing + off), 255.0) {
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
