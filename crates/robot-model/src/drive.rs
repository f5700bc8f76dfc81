//! Differential-drive kinematics: two wheels, the exact arc between them.

use crate::error::{Error, Result, non_negative, positive};
use crate::pose::Pose;
use rand::{Rng, RngExt};

/// A motor command for the (left, right) wheels, each in [-1, 1] of the maximum speed, as the
/// papers give them: VSAM's a1 = (1, 1) ... a6 = (0, 1).
///
/// The fields are private so that every command holds what [`MotorCommand::new`] checks; a file
/// holds `{"left": .., "right": ..}` and loading checks it the same way.
///
/// ```
/// use robot_model::MotorCommand;
/// let a2 = MotorCommand::new(1.0, 0.0)?;
/// assert_eq!((a2.left(), a2.right()), (1.0, 0.0));
/// assert!(MotorCommand::new(1.5, 0.0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "MotorCommandRaw")
)]
pub struct MotorCommand {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub(crate) left: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub(crate) right: f64,
}

/// A motor command as a file holds it, before the checks of [`MotorCommand::new`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct MotorCommandRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    left: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    right: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<MotorCommandRaw> for MotorCommand {
    type Error = Error;
    fn try_from(raw: MotorCommandRaw) -> Result<Self> {
        Self::new(raw.left, raw.right)
    }
}

impl MotorCommand {
    /// A command with both parts in [-1, 1] (values beyond are refused, not clamped).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `left` or `right` if it is NaN or outside [-1, 1].
    pub fn new(left: f64, right: f64) -> Result<Self> {
        for (name, v) in [("left", left), ("right", right)] {
            if !(-1.0..=1.0).contains(&v) {
                return Err(Error::InvalidParameter {
                    name,
                    value: v,
                    expected: "a motor command in [-1, 1]",
                });
            }
        }
        Ok(Self { left, right })
    }

    /// Left wheel, in [-1, 1].
    #[inline]
    pub fn left(&self) -> f64 {
        self.left
    }

    /// Right wheel, in [-1, 1].
    #[inline]
    pub fn right(&self) -> f64 {
        self.right
    }
}

/// A differential drive: two wheels `wheel_base` cm apart, each moving at command x
/// `max_speed` cm/s, optionally with Enki-style noise: each wheel's speed is multiplied by a
/// factor drawn uniformly from [1 - noise, 1 + noise].
///
/// [`advance`](DiffDrive::advance) integrates the exact arc: with wheel speeds v_l, v_r the robot
/// moves at v = (v_l + v_r)/2 and turns at w = (v_r - v_l)/wheel_base, so over dt it follows a
/// circle of radius v/w (a straight line when the wheels are equal, a rotation in place when they
/// are opposite).
///
/// ```
/// use robot_model::{DiffDrive, Pose};
/// let drive = DiffDrive::new(10.0, 20.0)?;
/// let start = Pose::new(0.0, 0.0, 0.0)?;
/// let ahead = drive.advance(&start, 20.0, 20.0, 1.0)?;
/// assert!((ahead.x() - 20.0).abs() < 1e-12 && ahead.y().abs() < 1e-12);
/// let spun = drive.advance(&start, -5.0, 5.0, 1.0)?; // w = 1 rad/s in place
/// assert!((spun.theta() - 1.0).abs() < 1e-12 && spun.x().abs() < 1e-12);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"wheel_base": .., "max_speed": .., "noise": ..}`; loading checks it as
/// [`DiffDrive::new`] and [`DiffDrive::with_noise`] do.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "DiffDriveRaw")
)]
pub struct DiffDrive {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    wheel_base: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    max_speed: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
}

/// A drive as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct DiffDriveRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    wheel_base: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    max_speed: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    noise: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<DiffDriveRaw> for DiffDrive {
    type Error = Error;
    fn try_from(raw: DiffDriveRaw) -> Result<Self> {
        Self::new(raw.wheel_base, raw.max_speed)?.with_noise(raw.noise)
    }
}

impl DiffDrive {
    /// Wheels `wheel_base` cm apart (> 0) with top speed `max_speed` cm/s (> 0), no noise.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `wheel_base` or `max_speed` if it is not finite and
    /// > 0.
    pub fn new(wheel_base: f64, max_speed: f64) -> Result<Self> {
        Ok(Self {
            wheel_base: positive("wheel_base", wheel_base)?,
            max_speed: positive("max_speed", max_speed)?,
            noise: 0.0,
        })
    }

    /// The same drive with wheel-speed noise `noise` in [0, 1).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `noise` if it is NaN or outside [0, 1).
    pub fn with_noise(mut self, noise: f64) -> Result<Self> {
        let noise = non_negative("noise", noise)?;
        if noise >= 1.0 {
            return Err(Error::InvalidParameter {
                name: "noise",
                value: noise,
                expected: "a noise factor in [0, 1)",
            });
        }
        self.noise = noise;
        Ok(self)
    }

    /// The distance between the wheels, cm.
    pub fn wheel_base(&self) -> f64 {
        self.wheel_base
    }

    /// The speed of a wheel at command 1, cm/s.
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// The wheel-speed noise factor, in [0, 1).
    pub fn noise(&self) -> f64 {
        self.noise
    }

    /// The wheel speeds (cm/s) for `cmd`, with noise drawn from `rng` if the drive has any (no
    /// draw otherwise).
    pub fn wheel_speeds<R: Rng + ?Sized>(&self, cmd: MotorCommand, rng: &mut R) -> (f64, f64) {
        let (mut l, mut r) = (cmd.left * self.max_speed, cmd.right * self.max_speed);
        if self.noise > 0.0 {
            l *= 1.0 + self.noise * (2.0 * rng.random::<f64>() - 1.0);
            r *= 1.0 + self.noise * (2.0 * rng.random::<f64>() - 1.0);
        }
        (l, r)
    }

    /// The pose after `dt` s at wheel speeds `left`, `right` cm/s (the exact arc).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if the pose reached is not a [`Pose`]: a coordinate beyond
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE) or not finite, or a turn that overflows (from
    /// non-finite inputs, or finite ones whose products overflow).
    #[inline]
    pub fn advance(&self, pose: &Pose, left: f64, right: f64, dt: f64) -> Result<Pose> {
        let (v, w) = self.velocities(left, right);
        let dtheta = w * dt;
        let (x, y) = if dtheta.abs() < 1e-12 {
            let (s, c) = pose.theta.sin_cos();
            (pose.x + v * dt * c, pose.y + v * dt * s)
        } else {
            let r = v / w;
            let (s0, c0) = pose.theta.sin_cos();
            let (s1, c1) = (pose.theta + dtheta).sin_cos();
            (pose.x + r * (s1 - s0), pose.y - r * (c1 - c0))
        };
        Pose::new(x, y, pose.theta + dtheta)
    }

    /// The forward speed v (cm/s) and the turn rate w (rad/s) at wheel speeds `left`, `right`
    /// cm/s, as [`advance`](Self::advance) computes them.
    #[inline]
    pub(crate) fn velocities(&self, left: f64, right: f64) -> (f64, f64) {
        (0.5 * (left + right), (right - left) / self.wheel_base)
    }
}
