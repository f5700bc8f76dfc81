//! Where a robot is: position (cm) and heading (rad).

use crate::error::{Result, coordinate};
use crate::geometry::{Point, Vector, direction};
use somrl_traits::param;

/// A robot's position (cm) and heading (rad, counter-clockwise from +x, kept in (-pi, pi]).
///
/// The fields are private so that every pose holds what [`Pose::new`] checks: coordinates
/// finite and within [`MAX_COORDINATE`](crate::MAX_COORDINATE), a heading in (-pi, pi]. A file
/// holds `{"x": .., "y": .., "theta": ..}`; loading refuses what `new` refuses and a heading
/// outside (-pi, pi] (a file written by this crate never has one).
///
/// ```
/// use robot_model::Pose;
/// let p = Pose::new(10.0, 20.0, 3.0 * std::f64::consts::PI)?;
/// assert!((p.theta() - std::f64::consts::PI).abs() < 1e-12);
/// assert!(Pose::new(f64::NAN, 0.0, 0.0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PoseRaw")
)]
pub struct Pose {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub(crate) x: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub(crate) y: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub(crate) theta: f64,
}

/// A pose as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct PoseRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    x: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    y: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    theta: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<PoseRaw> for Pose {
    type Error = crate::Error;
    fn try_from(raw: PoseRaw) -> Result<Self> {
        use std::f64::consts::PI;
        // The heading is taken as written (not wrapped again) so that a saved pose loads with
        // the same bits.
        param::check(
            "theta",
            raw.theta,
            raw.theta > -PI && raw.theta <= PI,
            "a heading in (-pi, pi] rad",
        )?;
        Ok(Self {
            x: coordinate("x", raw.x)?,
            y: coordinate("y", raw.y)?,
            theta: raw.theta,
        })
    }
}

impl Pose {
    /// A pose with coordinates within [`MAX_COORDINATE`](crate::MAX_COORDINATE); the heading
    /// (finite) is wrapped into (-pi, pi].
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `x`, `y` or `theta` if it is not finite, or if a
    /// coordinate is beyond [`MAX_COORDINATE`](crate::MAX_COORDINATE) in magnitude.
    pub fn new(x: f64, y: f64, theta: f64) -> Result<Self> {
        Ok(Self {
            x: coordinate("x", x)?,
            y: coordinate("y", y)?,
            theta: wrap_angle(param::finite("theta", theta)?),
        })
    }

    /// x, cm.
    #[inline]
    pub fn x(&self) -> f64 {
        self.x
    }

    /// y, cm.
    #[inline]
    pub fn y(&self) -> f64 {
        self.y
    }

    /// The heading, rad, in (-pi, pi].
    #[inline]
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// The position.
    #[inline]
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// The unit vector of the heading.
    #[inline]
    pub fn heading(&self) -> Vector {
        direction(self.theta)
    }
}

/// `a` wrapped into (-pi, pi] (NaN for a non-finite `a`).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}
