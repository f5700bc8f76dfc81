use crate::arena::Arena;
use crate::body::Body;
use crate::error::Result;
use crate::geometry::direction;
use somrl_traits::param;

/// A touch or bump switch on the rim of a circular body at `angle` rad from the heading: pressed
/// when a wall or obstacle lies within `reach` cm of the rim anywhere over the switch's coverage
/// (+-`half_width` around `angle`). A body whose move was cut at a wall ([`Body::move_by`]) ends
/// within a hair of it, so the switch on that side reads pressed.
///
/// [`Body::move_by`]: crate::Body::move_by
///
/// [`Tactile::front_left`] and [`Tactile::front_right`] are the NXT bumpers (+-30 degrees, 1 cm
/// reach, +-45 degrees of coverage); [`Tactile::vsam_pair`] the VSAM robot's two tactile
/// sensors "in front of the hand": the R3's gripper reaches ahead of the body, so the pair sits
/// 15 cm beyond the rim (+-10 degrees, 15 cm reach, +-10 degrees of coverage). Touching does not
/// mean the camera sees the black line: close to the wall the line can be out of view. In
/// the VSAM reproduction's training images (docs/reproductions/vsam.md, seeds 1-10) 43% of the
/// images taken touching are blank with one random walk (an image after each action), 35% with
/// an image every 10th action, and every blank image was taken touching.
///
/// ```
/// use robot_model::{Arena, Body, Pose, Tactile};
/// let arena = Arena::new(100.0, 100.0)?;
/// // Radius 5: the rim is 0.5 cm from x = 100.
/// let near_wall = Body::place(&arena, Pose::new(94.5, 50.0, 0.0)?, 5.0)?;
/// assert!(Tactile::front_left().pressed(&arena, &near_wall));
/// let centre = Body::place(&arena, Pose::new(50.0, 50.0, 0.0)?, 5.0)?;
/// assert!(!Tactile::front_left().pressed(&arena, &centre));
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"angle": .., "reach": .., "half_width": ..}`; loading checks it as
/// [`Tactile::new`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "TactileRaw")
)]
pub struct Tactile {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    angle: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    reach: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    half_width: f64,
}

/// A switch as a file holds it, before the checks of [`Tactile::new`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct TactileRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    angle: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    reach: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    half_width: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<TactileRaw> for Tactile {
    type Error = crate::Error;
    fn try_from(raw: TactileRaw) -> Result<Self> {
        Self::new(raw.angle, raw.reach, raw.half_width)
    }
}

impl Tactile {
    /// A switch at `angle` rad (finite) reaching `reach` cm (> 0) and covering
    /// +-`half_width` rad (> 0) of the rim.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `angle`, `reach` or
    /// `half_width` if it is out of range.
    pub fn new(angle: f64, reach: f64, half_width: f64) -> Result<Self> {
        Ok(Self {
            angle: param::finite("angle", angle)?,
            reach: param::positive("reach", reach)?,
            half_width: param::positive("half_width", half_width)?,
        })
    }

    /// The NXT's front-left bumper.
    pub fn front_left() -> Self {
        Self {
            angle: 30f64.to_radians(),
            reach: 1.0,
            half_width: 45f64.to_radians(),
        }
    }

    /// The NXT's front-right bumper.
    pub fn front_right() -> Self {
        Self {
            angle: -(30f64.to_radians()),
            ..Self::front_left()
        }
    }

    /// The VSAM robot's two tactile sensors in front of the hand (left, right).
    pub fn vsam_pair() -> [Self; 2] {
        let s = Self {
            angle: 10f64.to_radians(),
            reach: 15.0,
            half_width: 10f64.to_radians(),
        };
        [
            s,
            Self {
                angle: -s.angle,
                ..s
            },
        ]
    }

    /// Whether the switch on the rim of `body` touches something: three rays over its
    /// coverage (centre and both edges), each `radius + reach` long from the centre. The body
    /// holds a checked radius ([`Body::place`]), so that no NaN or negative radius reads as no
    /// contact.
    #[inline]
    pub fn pressed(&self, arena: &Arena, body: &Body) -> bool {
        let (pose, c) = (body.pose(), body.pose().position());
        let range = body.radius() + self.reach;
        // Nothing within reach of the body at all: no ray can hit (the common case, and cheap).
        if arena.clearance(&c) > range {
            return false;
        }
        [0.0, -self.half_width, self.half_width].iter().any(|off| {
            arena
                .ray_cast(&c, &direction(pose.theta + self.angle + off), range)
                .is_some()
        })
    }
}
