//! Where a robot is: position (cm) and heading (rad).

use crate::error::{Result, finite};
use crate::geometry::{Point, Vector, direction};

/// A robot's position (cm) and heading (rad, counter-clockwise from +x, kept in (-pi, pi]).
///
/// ```
/// use robot_model::Pose;
/// let p = Pose::new(10.0, 20.0, 3.0 * std::f64::consts::PI)?;
/// assert!((p.theta - std::f64::consts::PI).abs() < 1e-12);
/// assert!(Pose::new(f64::NAN, 0.0, 0.0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose {
    /// x, cm.
    pub x: f64,
    /// y, cm.
    pub y: f64,
    /// Heading, rad.
    pub theta: f64,
}

impl Pose {
    /// A pose with finite coordinates; the heading is wrapped into (-pi, pi].
    pub fn new(x: f64, y: f64, theta: f64) -> Result<Self> {
        Ok(Self {
            x: finite("x", x)?,
            y: finite("y", y)?,
            theta: wrap_angle(finite("theta", theta)?),
        })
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

/// `a` wrapped into (-pi, pi].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}
