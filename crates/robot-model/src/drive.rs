//! Differential-drive kinematics: two wheels, the exact arc between them.

use crate::error::{Error, Result, non_negative, positive};
use crate::pose::{Pose, wrap_angle};
use rand::{Rng, RngExt};

/// A motor command for the (left, right) wheels, each in [-1, 1] of the maximum speed, as the
/// papers give them: VSAM's a1 = (1, 1) ... a6 = (0, 1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotorCommand {
    /// Left wheel, in [-1, 1].
    pub left: f64,
    /// Right wheel, in [-1, 1].
    pub right: f64,
}

impl MotorCommand {
    /// A command with both parts in [-1, 1] (values beyond are refused, not clamped).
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
/// let ahead = drive.advance(&start, 20.0, 20.0, 1.0);
/// assert!((ahead.x - 20.0).abs() < 1e-12 && ahead.y.abs() < 1e-12);
/// let spun = drive.advance(&start, -5.0, 5.0, 1.0); // w = 1 rad/s in place
/// assert!((spun.theta - 1.0).abs() < 1e-12 && spun.x.abs() < 1e-12);
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DiffDrive {
    wheel_base: f64,
    max_speed: f64,
    noise: f64,
}

impl DiffDrive {
    /// Wheels `wheel_base` cm apart (> 0) with top speed `max_speed` cm/s (> 0), no noise.
    pub fn new(wheel_base: f64, max_speed: f64) -> Result<Self> {
        Ok(Self {
            wheel_base: positive("wheel_base", wheel_base)?,
            max_speed: positive("max_speed", max_speed)?,
            noise: 0.0,
        })
    }

    /// The same drive with wheel-speed noise `noise` in [0, 1).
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
    #[inline]
    pub fn advance(&self, pose: &Pose, left: f64, right: f64, dt: f64) -> Pose {
        let v = 0.5 * (left + right);
        let w = (right - left) / self.wheel_base;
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
        Pose {
            x,
            y,
            theta: wrap_angle(pose.theta + dtheta),
        }
    }
}
