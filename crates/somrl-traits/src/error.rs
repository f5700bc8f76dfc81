//! The error type of this crate.

/// What went wrong when building a schedule or choosing among values.
///
/// Every variant names the offending parameter and what was expected, so that the message can
/// be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter was NaN, infinite, or outside its allowed range.
    #[error("invalid parameter `{name}` = {value}: expected {expected}")]
    InvalidParameter {
        /// The parameter's name, as in the constructor's signature.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// What the parameter must be, in words.
        expected: &'static str,
    },
    /// A choice was asked for among zero actions.
    #[error("cannot choose among zero actions: the action values are empty")]
    NoActions,
    /// An action value was NaN or infinite.
    #[error("action value {index} is {value}: expected a finite number")]
    NonFiniteValue {
        /// The index of the offending value.
        index: usize,
        /// The value itself.
        value: f64,
    },
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and at least zero.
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

/// Checks that `value` is finite and strictly positive.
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
