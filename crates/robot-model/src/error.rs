//! The error type of this crate, and the checks of lengths and coordinates that are its own
//! (the others are [`somrl_traits::param`]'s).

use somrl_traits::param::{self, InvalidParameter};

/// Everything that can go wrong in robot-model. Every variant says what was wrong and what was
/// expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter out of its range (units in the message: cm, s, rad): the family's one
    /// parameter error, [`somrl_traits::InvalidParameter`], which names the parameter, the
    /// value given and what was expected.
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// A polygon with fewer than 3 vertices, a repeated vertex, or no area.
    #[error("degenerate polygon: {0}")]
    DegeneratePolygon(&'static str),
    /// A segment whose two ends coincide.
    #[error("degenerate segment: both ends at ({x}, {y})")]
    DegenerateSegment {
        /// x of the end, cm.
        x: f64,
        /// y of the end, cm.
        y: f64,
    },
    /// A shape outside the arena's bounds.
    #[error("{0} lies outside the arena")]
    OutsideArena(&'static str),
    /// A robot placed where its body overlaps a wall or an obstacle.
    #[error("a robot of radius {radius} cm at ({x}, {y}) overlaps a wall or an obstacle")]
    RobotInObstacle {
        /// x of the centre, cm.
        x: f64,
        /// y of the centre, cm.
        y: f64,
        /// The body's radius, cm.
        radius: f64,
    },
    /// A camera whose rays never reach the floor.
    #[error("the camera cannot see the floor: {0}")]
    CameraCannotSeeFloor(&'static str),
    /// An image of the wrong size for a preprocessing step.
    #[error("image of {found_width} x {found_height} pixels: expected {width} x {height}")]
    ImageSize {
        /// Width expected.
        width: usize,
        /// Height expected.
        height: usize,
        /// Width given.
        found_width: usize,
        /// Height given.
        found_height: usize,
    },
    /// An action index beyond the action set.
    #[error("action {action} is out of range: the action set has {n_actions} actions")]
    ActionOutOfRange {
        /// The index given.
        action: usize,
        /// Actions in the set.
        n_actions: usize,
    },
    /// A world stepped before `reset`.
    #[error("the world has not been reset: call `reset` before `step`")]
    NotReset,
    /// An error of somrl-traits that is not a parameter error (its parameter errors become
    /// [`Error::InvalidParameter`], see the `From` impl).
    #[error(transparent)]
    Traits(somrl_traits::Error),
}

/// An error of somrl-traits (a schedule's, say): its parameter error becomes this crate's
/// [`Error::InvalidParameter`], so that a parameter error reads and matches the same whichever
/// call found it; anything else [`Error::Traits`].
///
/// ```
/// use robot_model::Error;
/// let e: Error = somrl_traits::Constant::new(-1.0).unwrap_err().into();
/// assert!(matches!(e, Error::InvalidParameter(p) if p.name == "value"));
/// ```
impl From<somrl_traits::Error> for Error {
    fn from(e: somrl_traits::Error) -> Self {
        e.lift(Self::Traits)
    }
}

/// A NaN or infinite input value of somrl-traits' (robot-model reports its own NaN inputs as
/// parameters, naming them): kept as the somrl-traits error it is.
impl From<somrl_traits::NonFinite> for Error {
    fn from(n: somrl_traits::NonFinite) -> Self {
        Self::Traits(n.into())
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks a coordinate or length (cm) that must be finite and at most
/// [`MAX_COORDINATE`](crate::MAX_COORDINATE) in magnitude.
pub(crate) fn coordinate(
    name: &'static str,
    value: f64,
) -> std::result::Result<f64, InvalidParameter> {
    param::check(
        name,
        value,
        value.is_finite() && value.abs() <= crate::geometry::MAX_COORDINATE,
        "a finite coordinate of magnitude at most 1e9 cm",
    )
}

/// Checks a length (cm) that must be finite, > 0 and at most
/// [`MAX_COORDINATE`](crate::MAX_COORDINATE).
pub(crate) fn extent(name: &'static str, value: f64) -> std::result::Result<f64, InvalidParameter> {
    param::check(
        name,
        value,
        value > 0.0 && value <= crate::geometry::MAX_COORDINATE,
        "a finite length in (0, 1e9] cm",
    )
}

/// Checks a value that must be finite and at most `max` in magnitude (a field value, a sensor
/// reading): `expected` names the limit.
pub(crate) fn bounded(
    name: &'static str,
    value: f64,
    max: f64,
    expected: &'static str,
) -> std::result::Result<f64, InvalidParameter> {
    param::check(
        name,
        param::finite(name, value)?,
        value.abs() <= max,
        expected,
    )
}
