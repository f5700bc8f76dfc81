//! The error type of this crate.

/// Everything that can go wrong in robot-model. Every variant says what was wrong and what was
/// expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter out of its range (units in the message: cm, s, rad).
    #[error("invalid parameter `{name}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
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
    /// A schedule or traits parameter error.
    #[error(transparent)]
    Traits(#[from] somrl_traits::Error),
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks a parameter that must be finite and > 0.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected: "a finite number > 0",
        })
    }
}

/// Checks a parameter that must be finite and >= 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected: "a finite number >= 0",
        })
    }
}

/// Checks a coordinate or length (cm) that must be finite and at most
/// [`MAX_COORDINATE`](crate::MAX_COORDINATE) in magnitude.
pub(crate) fn coordinate(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value.abs() <= crate::geometry::MAX_COORDINATE {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected: "a finite coordinate of magnitude at most 1e9 cm",
        })
    }
}

/// Checks a length (cm) that must be finite, > 0 and at most
/// [`MAX_COORDINATE`](crate::MAX_COORDINATE).
pub(crate) fn extent(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 && value <= crate::geometry::MAX_COORDINATE {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected: "a finite length in (0, 1e9] cm",
        })
    }
}

/// Checks a parameter that must be finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::InvalidParameter {
            name,
            value,
            expected: "a finite number",
        })
    }
}
