//! A circular robot body moving in an arena: collision and contact.

use crate::arena::Arena;
use crate::drive::DiffDrive;
use crate::error::{Error, Result, positive};
use crate::pose::Pose;

/// A circular body of `radius` cm at a pose in an arena.
///
/// [`move_by`](Body::move_by) follows Stage's convention with a refinement: a move that would
/// overlap a wall is cut at the point of contact and the body is reported as stalled. The arc is
/// checked in pieces of at most half the radius (so thin walls are not jumped over), and the
/// contact is found by bisection within the first blocked piece, to 1/1024 of it; the body is
/// never left inside a wall.
///
/// ```
/// use robot_model::{Arena, Body, DiffDrive, Pose};
/// let arena = Arena::new(100.0, 100.0)?;
/// let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0)?, 5.0)?;
/// let drive = DiffDrive::new(10.0, 30.0)?;
/// let stalled = body.move_by(&arena, &drive, 30.0, 30.0, 2.0); // 60 cm: into the wall at x = 100
/// assert!(stalled);
/// assert!(body.pose().x <= 95.0 && body.pose().x > 94.9);
/// assert!(Body::place(&arena, Pose::new(2.0, 50.0, 0.0)?, 5.0).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Body {
    pose: Pose,
    radius: f64,
}

impl Body {
    /// A body of `radius` cm (> 0) at `pose`, which must leave it clear of every wall.
    pub fn place(arena: &Arena, pose: Pose, radius: f64) -> Result<Self> {
        let radius = positive("radius", radius)?;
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

    /// Drives at wheel speeds `left`, `right` cm/s for `dt` s; returns whether the move was cut
    /// short by a wall (stalled).
    pub fn move_by(
        &mut self,
        arena: &Arena,
        drive: &DiffDrive,
        left: f64,
        right: f64,
        dt: f64,
    ) -> bool {
        let fits = |f: f64| {
            let p = drive.advance(&self.pose, left, right, dt * f);
            arena.circle_fits(&p.position(), self.radius)
        };
        // Sweep the arc in pieces no longer than half the radius, so that no wall thinner than
        // the body is jumped over; find the first piece that ends in contact.
        let length = 0.5 * (left + right).abs() * dt;
        let pieces = (length / (0.5 * self.radius)).ceil().max(1.0) as usize;
        let blocked = (1..=pieces).find(|k| !fits(*k as f64 / pieces as f64));
        let Some(k) = blocked else {
            self.pose = drive.advance(&self.pose, left, right, dt);
            return false;
        };
        // The largest fraction that fits, by bisection within that piece.
        let (mut lo, mut hi) = ((k - 1) as f64 / pieces as f64, k as f64 / pieces as f64);
        for _ in 0..10 {
            let mid = 0.5 * (lo + hi);
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        if lo > 0.0 {
            self.pose = drive.advance(&self.pose, left, right, dt * lo);
        }
        true
    }
}
