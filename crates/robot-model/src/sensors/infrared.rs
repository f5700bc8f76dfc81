use crate::arena::Arena;
use crate::body::Body;
use crate::error::{Result, bounded, coordinate};
use crate::geometry::direction;
use rand::{Rng, RngExt};
use somrl_traits::param::{self, InvalidParameter};

/// An infrared range sensor as Webots models one: a single ray, its distance turned into a
/// reading by a response curve (a lookup table, linearly interpolated; beyond the last distance,
/// the last reading), plus uniform noise in reading units.
///
/// The default curve ([`Infrared::sharp`]) is shaped like a Sharp GP2D12 on a 10-bit ADC:
/// 0 cm -> 1000, 5 -> 800, 10 -> 500, 20 -> 250, 30 -> 120, 40 -> 0; noise +-10. Ko et al.'s
/// robot has three, here at -45, 0 and +45 degrees ([`Infrared::ko_triplet`]).
///
/// ```
/// use robot_model::{Arena, Body, Infrared, Pose};
/// let arena = Arena::new(100.0, 100.0)?;
/// let ir = Infrared::sharp(0.0)?.with_noise(0.0)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// // Body radius 5 at x = 80: the wall is 15 cm from the sensor; halfway between 500 and 250.
/// let near = Body::place(&arena, Pose::new(80.0, 50.0, 0.0)?, 5.0)?;
/// assert_eq!(ir.read(&arena, &near, &mut rng), 375.0);
/// let far = Body::place(&arena, Pose::new(20.0, 50.0, 0.0)?, 5.0)?;
/// assert_eq!(ir.read(&arena, &far, &mut rng), 0.0);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"angle": .., "curve": [[d, reading], ..], "noise": ..}`; loading checks it as
/// [`Infrared::with_curve`] and [`Infrared::with_noise`] do.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "InfraredRaw")
)]
pub struct Infrared {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    angle: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::pairs"))]
    curve: Vec<(f64, f64)>,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
}

/// A sensor as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct InfraredRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    angle: f64,
    #[serde(with = "somrl_traits::serde_float::pairs")]
    curve: Vec<(f64, f64)>,
    #[serde(with = "somrl_traits::serde_float::value")]
    noise: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<InfraredRaw> for Infrared {
    type Error = crate::Error;
    fn try_from(raw: InfraredRaw) -> Result<Self> {
        Self::with_curve(raw.angle, raw.curve)?.with_noise(raw.noise)
    }
}

/// Checks a reading or a noise: finite and at most [`Infrared::MAX_READING`] in magnitude.
fn reading(name: &'static str, value: f64) -> std::result::Result<f64, InvalidParameter> {
    let expected = "a reading of magnitude at most 1e15 (Infrared::MAX_READING)";
    bounded(name, value, Infrared::MAX_READING, expected)
}

impl Infrared {
    /// The largest magnitude of a curve's reading and of the noise (1e15, far beyond any ADC):
    /// interpolating between readings and adding noise then never overflows.
    pub const MAX_READING: f64 = 1e15;

    /// A Sharp-like sensor facing `angle` rad from the heading.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `angle` if it is not finite.
    pub fn sharp(angle: f64) -> Result<Self> {
        Ok(Self::sharp_facing(param::finite("angle", angle)?))
    }

    /// The Sharp-like sensor at a finite `angle`.
    fn sharp_facing(angle: f64) -> Self {
        Self {
            angle,
            curve: vec![
                (0.0, 1000.0),
                (5.0, 800.0),
                (10.0, 500.0),
                (20.0, 250.0),
                (30.0, 120.0),
                (40.0, 0.0),
            ],
            noise: 10.0,
        }
    }

    /// Ko et al.'s three IR sensors: right (-45 degrees), front, left (+45 degrees).
    pub fn ko_triplet() -> [Self; 3] {
        [-45f64, 0.0, 45.0].map(|a| Self::sharp_facing(a.to_radians()))
    }

    /// A sensor facing `angle` rad (finite) with a curve of (distance cm, reading) pairs: at
    /// least two, distances starting at 0, strictly increasing and at most
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE), readings finite and at most
    /// [`MAX_READING`](Self::MAX_READING) in magnitude; no noise.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `angle`, `curve`, `curve distance` or `curve reading`
    /// for the first value out of range.
    pub fn with_curve(angle: f64, curve: Vec<(f64, f64)>) -> Result<Self> {
        param::finite("angle", angle)?;
        param::check(
            "curve",
            curve.len() as f64,
            curve.len() >= 2 && curve[0].0 == 0.0,
            "at least two points, the first at distance 0",
        )?;
        for (i, (d, v)) in curve.iter().enumerate() {
            coordinate("curve distance", *d)?;
            reading("curve reading", *v)?;
            param::check(
                "curve",
                *d,
                i == 0 || *d > curve[i - 1].0,
                "strictly increasing distances",
            )?;
        }
        Ok(Self {
            angle,
            curve,
            noise: 0.0,
        })
    }

    /// The same sensor with uniform noise of +-`noise` reading units (>= 0, at most
    /// [`MAX_READING`](Self::MAX_READING)).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `noise` if it is out of that range.
    pub fn with_noise(mut self, noise: f64) -> Result<Self> {
        self.noise = reading("noise", param::non_negative("noise", noise)?)?;
        Ok(self)
    }

    /// The response curve's reading at distance `d` cm.
    pub fn response(&self, d: f64) -> f64 {
        let last = self.curve[self.curve.len() - 1];
        if d >= last.0 {
            return last.1;
        }
        let i = self.curve.partition_point(|(x, _)| *x <= d).max(1);
        let ((d0, v0), (d1, v1)) = (self.curve[i - 1], self.curve[i]);
        v0 + (v1 - v0) * (d - d0) / (d1 - d0)
    }

    /// The reading without noise of the sensor on the rim of `body`.
    pub fn value(&self, arena: &Arena, body: &Body) -> f64 {
        let (pose, radius) = (body.pose(), body.radius());
        let facing = pose.theta + self.angle;
        let origin = pose.position() + direction(facing) * radius;
        let max = self.curve[self.curve.len() - 1].0;
        let d = arena
            .ray_cast(&origin, &direction(facing), max)
            .unwrap_or(max);
        self.response(d)
    }

    /// A reading: [`value`](Self::value) plus noise. Draws one number from `rng` when the
    /// sensor has noise.
    pub fn read<R: Rng + ?Sized>(&self, arena: &Arena, body: &Body, rng: &mut R) -> f64 {
        let v = self.value(arena, body);
        if self.noise > 0.0 {
            v + self.noise * (2.0 * rng.random::<f64>() - 1.0)
        } else {
            v
        }
    }
}
