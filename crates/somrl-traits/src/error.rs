//! The error type of this crate.

/// What went wrong when building a schedule or choosing among values.
///
/// Every variant names the offending parameter and what was expected, so that the message can
/// be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter was NaN, infinite, or outside its allowed range.
    #[error(transparent)]
    InvalidParameter(#[from] crate::param::InvalidParameter),
    /// A choice was asked for among zero actions.
    #[error("cannot choose among zero actions: the action values are empty")]
    NoActions,
    /// An action value was NaN or infinite (`what` is "action value", `index` its action).
    #[error(transparent)]
    NonFinite(#[from] crate::param::NonFinite),
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
