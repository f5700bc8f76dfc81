//! Differential-drive kinematics: two wheels, the exact arc between them.

use crate::builder::setter;
use crate::error::{Error, Result};
use crate::pose::Pose;
use rand::{Rng, RngExt};
use somrl_traits::param::{self, ParamGuard};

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
            param::check(
                name,
                v,
                (-1.0..=1.0).contains(&v),
                "a motor command in [-1, 1]",
            )?;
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
/// let drive = DiffDrive::builder().wheel_base(10.0).max_speed(20.0).build()?;
/// let start = Pose::new(0.0, 0.0, 0.0)?;
/// let ahead = drive.advance(&start, 20.0, 20.0, 1.0)?;
/// assert!((ahead.x() - 20.0).abs() < 1e-12 && ahead.y().abs() < 1e-12);
/// let spun = drive.advance(&start, -5.0, 5.0, 1.0)?; // w = 1 rad/s in place
/// assert!((spun.theta() - 1.0).abs() < 1e-12 && spun.x().abs() < 1e-12);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"wheel_base": .., "max_speed": .., "noise": ..}`; loading checks it as
/// [`DiffDriveBuilder::build`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "DiffDriveBuilder")
)]
pub struct DiffDrive {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    wheel_base: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    max_speed: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
}

// A file is read as the parameters it holds, then built with their checks.
#[cfg(feature = "serde")]
impl TryFrom<DiffDriveBuilder> for DiffDrive {
    type Error = Error;
    fn try_from(parameters: DiffDriveBuilder) -> Result<Self> {
        parameters.build()
    }
}

impl DiffDrive {
    /// The parameters of a drive, named (the wheel base and the top speed have no default).
    ///
    /// ```
    /// use robot_model::DiffDrive;
    /// let nxt = DiffDrive::builder().wheel_base(11.5).max_speed(44.0).noise(0.05).build()?;
    /// assert_eq!((nxt.wheel_base(), nxt.max_speed(), nxt.noise()), (11.5, 44.0, 0.05));
    /// assert!(DiffDrive::builder().wheel_base(11.5).build().is_err()); // no top speed
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn builder() -> DiffDriveBuilder {
        DiffDriveBuilder::new()
    }

    /// This drive's parameters, to change some of them.
    ///
    /// ```
    /// use robot_model::DiffDrive;
    /// let quiet = DiffDrive::new(20.0, 10.0)?;
    /// let noisy = quiet.to_builder().noise(0.1).build()?;
    /// assert_eq!((noisy.wheel_base(), noisy.noise()), (20.0, 0.1));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn to_builder(&self) -> DiffDriveBuilder {
        DiffDriveBuilder {
            wheel_base: Some(self.wheel_base),
            max_speed: Some(self.max_speed),
            noise: self.noise,
        }
    }

    /// Wheels `wheel_base` cm apart (> 0) with top speed `max_speed` cm/s (> 0), no noise: a
    /// shorthand for [`DiffDrive::builder`] with those two set.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `wheel_base` or `max_speed` if it is not finite and
    /// > 0.
    pub fn new(wheel_base: f64, max_speed: f64) -> Result<Self> {
        Self::builder()
            .wheel_base(wheel_base)
            .max_speed(max_speed)
            .build()
    }

    /// The same drive with wheel-speed noise `noise` in [0, 1): a shorthand for
    /// `self.to_builder().noise(noise).build()`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `noise` if it is NaN or outside [0, 1).
    pub fn with_noise(self, noise: f64) -> Result<Self> {
        self.to_builder().noise(noise).build()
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

/// The parameters of a [`DiffDrive`], checked together by [`build`](DiffDriveBuilder::build):
/// the wheel base and the top speed must be set (two lengths per second and a length that
/// would compile swapped as positional arguments), the noise is 0 unless set.
///
/// With the `serde` feature it reads the fields of a [`DiffDrive`]'s file (unchecked: the
/// checks are `build`'s).
///
/// ```
/// use robot_model::{DiffDrive, DiffDriveBuilder};
/// let drive = DiffDriveBuilder::new().max_speed(10.0).wheel_base(20.0).build()?;
/// assert_eq!(drive, DiffDrive::new(20.0, 10.0)?);
/// let err = DiffDrive::builder().max_speed(10.0).build().unwrap_err();
/// assert!(err.to_string().contains("`wheel_base`"), "{err}");
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize))]
#[must_use = "a builder does nothing until `build` is called"]
pub struct DiffDriveBuilder {
    #[cfg_attr(
        feature = "serde",
        serde(default, with = "somrl_traits::serde_float::option")
    )]
    wheel_base: Option<f64>,
    #[cfg_attr(
        feature = "serde",
        serde(default, with = "somrl_traits::serde_float::option")
    )]
    max_speed: Option<f64>,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    noise: f64,
}

impl DiffDriveBuilder {
    /// No wheel base, no top speed, no noise.
    pub fn new() -> Self {
        Self::default()
    }

    /// The distance between the wheels, cm (finite, > 0).
    ///
    /// ```
    /// let d = robot_model::DiffDrive::builder().wheel_base(12.0).max_speed(30.0).build()?;
    /// assert_eq!(d.wheel_base(), 12.0);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn wheel_base(mut self, cm: f64) -> Self {
        self.wheel_base = Some(cm);
        self
    }

    /// The speed of a wheel at command 1, cm/s (finite, > 0).
    ///
    /// ```
    /// let d = robot_model::DiffDrive::builder().wheel_base(12.0).max_speed(30.0).build()?;
    /// assert_eq!(d.max_speed(), 30.0);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn max_speed(mut self, cm_per_s: f64) -> Self {
        self.max_speed = Some(cm_per_s);
        self
    }

    setter!(
        /// The wheel-speed noise factor, in [0, 1): each wheel's speed is multiplied by a
        /// factor drawn uniformly from [1 - noise, 1 + noise].
        ///
        /// ```
        /// let d = robot_model::DiffDrive::builder().wheel_base(12.0).max_speed(30.0).noise(0.05).build()?;
        /// assert_eq!(d.noise(), 0.05);
        /// # Ok::<(), robot_model::Error>(())
        /// ```
        noise: f64
    );

    /// The drive, once every parameter is checked.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `wheel_base` or `max_speed` if it is not set (given as
    /// NaN in the message), not finite or not > 0, `noise` if it is NaN or outside [0, 1).
    ///
    /// ```
    /// let err = robot_model::DiffDrive::builder().wheel_base(0.0).max_speed(1.0).build().unwrap_err();
    /// assert!(err.to_string().contains("`wheel_base`"));
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    pub fn build(self) -> Result<DiffDrive> {
        self.check()
    }
}

impl ParamGuard for DiffDriveBuilder {
    type Checked = DiffDrive;
    type Error = Error;

    fn check(self) -> Result<DiffDrive> {
        // An unset length is checked as NaN, so that the message names it.
        let wheel_base = param::positive("wheel_base", self.wheel_base.unwrap_or(f64::NAN))?;
        let max_speed = param::positive("max_speed", self.max_speed.unwrap_or(f64::NAN))?;
        let noise = param::non_negative("noise", self.noise)?;
        Ok(DiffDrive {
            wheel_base,
            max_speed,
            noise: param::check("noise", noise, noise < 1.0, "a noise factor in [0, 1)")?,
        })
    }
}
