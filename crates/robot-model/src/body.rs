//! A circular robot body moving in an arena: collision and contact.

use crate::arena::Arena;
use crate::drive::{DiffDrive, MotorCommand};
use crate::error::{Error, Result};
use crate::pose::Pose;
use rand::Rng;
use somrl_traits::param::{self, InvalidParameter};

/// A circular body of `radius` cm at a pose in an arena.
///
/// [`move_by`](Body::move_by) follows Stage's convention with a refinement: a move that would
/// overlap a wall is cut at the point of contact and the body is reported as stalled. The arc is
/// checked in pieces of at most half the radius (so thin walls are not jumped over), and the
/// contact is found by bisection within the first blocked piece, to 1/1024 of it; the body is
/// never left inside a wall.
///
/// The cost of a move does not grow with its length beyond what the arena can hold: no arc
/// inside an arena of diagonal D is longer than pi D unless it closes into a full circle, so at
/// most min(pi D, one full turn) of the path is checked, in at most
/// [`MAX_PIECES`](Body::MAX_PIECES) pieces.
///
/// ```
/// use robot_model::{Arena, Body, DiffDrive, Pose};
/// let arena = Arena::new(100.0, 100.0)?;
/// let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0)?, 5.0)?;
/// let drive = DiffDrive::new(10.0, 30.0)?;
/// let stalled = body.move_by(&arena, &drive, 30.0, 30.0, 2.0)?; // 60 cm: into the wall at x = 100
/// assert!(stalled);
/// assert!(body.pose().x() <= 95.0 && body.pose().x() > 94.9);
/// assert!(Body::place(&arena, Pose::new(2.0, 50.0, 0.0)?, 5.0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    pose: Pose,
    radius: f64,
}

impl Body {
    /// The most pieces of half the radius that one [`move_by`](Body::move_by) checks (2^20):
    /// a move needing more (a body tiny for its arena, say a radius below about 1/167,000 of the
    /// arena's diagonal (2 pi d / r + 2 pieces > 2^20), on a long move) is refused rather than run for minutes.
    pub const MAX_PIECES: usize = 1 << 20;

    /// A body of `radius` cm (> 0) at `pose`, which must leave it clear of every wall.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `radius` if it is not finite and > 0;
    /// [`Error::RobotInObstacle`] if the body at `pose` overlaps a wall or an obstacle.
    pub fn place(arena: &Arena, pose: Pose, radius: f64) -> Result<Self> {
        let radius = param::positive("radius", radius)?;
        if !arena.circle_fits(&pose.position(), radius) {
            return Err(Error::RobotInObstacle {
                x: pose.x,
                y: pose.y,
                radius,
            });
        }
        Ok(Self { pose, radius })
    }

    /// The pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The radius, cm.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Drives at motor command `cmd` for `dt` s: the drive's wheel speeds for it (with its
    /// noise, drawn from `rng`, if it has any), then [`move_by`](Body::move_by). Returns whether
    /// the move was cut short by a wall; on an error the body does not move.
    ///
    /// ```
    /// use robot_model::{Arena, Body, DiffDrive, MotorCommand, Pose};
    /// # use rand::SeedableRng;
    /// let arena = Arena::new(100.0, 100.0)?;
    /// let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0)?, 5.0)?;
    /// let drive = DiffDrive::new(10.0, 20.0)?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    /// let forward = MotorCommand::new(1.0, 1.0)?;
    /// assert!(!body.drive(&arena, &drive, forward, 1.0, &mut rng)?); // 20 cm
    /// assert_eq!(body.pose().x(), 70.0);
    /// # Ok::<(), robot_model::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`move_by`](Body::move_by), for `dt` negative or not finite.
    pub fn drive<R: Rng + ?Sized>(
        &mut self,
        arena: &Arena,
        drive: &DiffDrive,
        cmd: MotorCommand,
        dt: f64,
        rng: &mut R,
    ) -> Result<bool> {
        let (left, right) = drive.wheel_speeds(cmd, rng);
        self.move_by(arena, drive, left, right, dt)
    }

    /// Drives at wheel speeds `left`, `right` cm/s for `dt` s; returns whether the move was cut
    /// short by a wall (stalled). On an error the body does not move.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if `left` or `right` is not finite, `dt` is negative or not
    /// finite, the turn rate (right - left) / wheel base or the turn over `dt` overflows, or the
    /// move needs more than [`MAX_PIECES`](Body::MAX_PIECES) pieces of half the radius.
    pub fn move_by(
        &mut self,
        arena: &Arena,
        drive: &DiffDrive,
        left: f64,
        right: f64,
        dt: f64,
    ) -> Result<bool> {
        param::finite("left", left)?;
        param::finite("right", right)?;
        param::non_negative("dt", dt)?;
        let (v, w) = drive.velocities(left, right);
        for (name, value) in [("v", v), ("w", w), ("w dt", w * dt)] {
            param::check(
                name,
                value,
                value.is_finite(),
                "wheel speeds and a duration whose speed, turn rate and turn are finite",
            )?;
        }
        let fits = |f: f64| {
            drive
                .advance(&self.pose, left, right, dt * f)
                .is_ok_and(|p| arena.circle_fits(&p.position(), self.radius))
        };
        // Sweep the arc in pieces no longer than half the radius, so that no wall thinner than
        // the body is jumped over; find the first piece that ends in contact. Only the part of
        // the path that can stay in the arena is swept: a full turn (the arc then repeats) or
        // pi times the diagonal (no open arc in the arena is longer), whichever is shorter.
        let length = v.abs() * dt;
        let turn = if w == 0.0 {
            f64::INFINITY
        } else {
            std::f64::consts::TAU * (v / w).abs()
        };
        let reach = std::f64::consts::PI * arena.width().hypot(arena.height()) + self.radius;
        let swept = length.min(turn).min(reach);
        // The fraction of dt swept (1 for every move shorter than both bounds). Computed from
        // the speed, not from the length, which may overflow to infinity (v and dt finite).
        let end = if swept < length {
            swept / v.abs() / dt
        } else {
            1.0
        };
        let pieces = (swept / (0.5 * self.radius)).ceil().max(1.0);
        // Finite: every input was checked finite, and the sweep is at most `reach`.
        if pieces > Self::MAX_PIECES as f64 {
            return Err(InvalidParameter::new(
                "pieces",
                pieces,
                "a move of at most 2^20 pieces of half the body's radius",
            )
            .into());
        }
        let pieces = pieces as usize;
        let fraction = |k: usize| {
            if end == 1.0 {
                k as f64 / pieces as f64
            } else {
                end * k as f64 / pieces as f64
            }
        };
        let blocked = (1..=pieces).find(|k| !fits(fraction(*k)));
        let Some(k) = blocked else {
            // The whole sweep fits. A move that was cut to a full turn ends on that circle, and
            // so fits; one cut to the arena's reach cannot fit (it would have left the arena),
            // and stops at the end of the sweep.
            match drive.advance(&self.pose, left, right, dt) {
                Ok(p) if arena.circle_fits(&p.position(), self.radius) => {
                    self.pose = p;
                    return Ok(false);
                }
                _ => {
                    self.pose = drive.advance(&self.pose, left, right, dt * end)?;
                    return Ok(true);
                }
            }
        };
        // The largest fraction that fits, by bisection within that piece.
        let (mut lo, mut hi) = (fraction(k - 1), fraction(k));
        for _ in 0..10 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo > 0.0 {
            self.pose = drive.advance(&self.pose, left, right, dt * lo)?;
        }
        Ok(true)
    }
}
