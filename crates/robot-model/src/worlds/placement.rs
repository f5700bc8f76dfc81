//! Random placement of a robot where it fits.

use crate::arena::Arena;
use crate::error::{Error, Result};
use crate::pose::Pose;
use rand::{Rng, RngExt};

/// A pose drawn uniformly over the arena (and a uniform heading) where a body of `radius` fits,
/// by rejection; an error after 10,000 misses (an arena with no room).
pub(crate) fn random_pose<R: Rng + ?Sized>(
    arena: &Arena,
    radius: f64,
    rng: &mut R,
) -> Result<Pose> {
    for _ in 0..10_000 {
        let x = rng.random::<f64>() * arena.width();
        let y = rng.random::<f64>() * arena.height();
        let theta = (rng.random::<f64>() * 2.0 - 1.0) * std::f64::consts::PI;
        // A draw of exactly 0 gives -pi, outside the pose's (-pi, pi]: the same heading is pi.
        let theta = if theta == -std::f64::consts::PI {
            std::f64::consts::PI
        } else {
            theta
        };
        let p = Pose { x, y, theta };
        if arena.circle_fits(&p.position(), radius) {
            return Ok(p);
        }
    }
    Err(Error::RobotInObstacle {
        x: arena.width() / 2.0,
        y: arena.height() / 2.0,
        radius,
    })
}
