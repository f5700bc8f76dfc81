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

impl Error {
    /// This error as a crate's own error `E`: the shared parameter and non-finite errors into
    /// `E`'s variants for them (through `From`), so that one pattern matches them whichever
    /// crate found them, and anything else through `other` (`E`'s variant wrapping this crate's
    /// error). Every crate of the family writes its `From<somrl_traits::Error>` with it.
    ///
    /// ```
    /// use somrl_traits::{Constant, Error, InvalidParameter, NonFinite};
    ///
    /// #[derive(Debug)]
    /// enum MyError { Param(InvalidParameter), NaN(NonFinite), Traits(Error) }
    /// impl From<InvalidParameter> for MyError { fn from(p: InvalidParameter) -> Self { Self::Param(p) } }
    /// impl From<NonFinite> for MyError { fn from(n: NonFinite) -> Self { Self::NaN(n) } }
    ///
    /// let e: MyError = Constant::new(-1.0).unwrap_err().lift(MyError::Traits);
    /// assert!(matches!(e, MyError::Param(p) if p.name == "value"));
    /// let e: MyError = Error::NoActions.lift(MyError::Traits);
    /// assert!(matches!(e, MyError::Traits(Error::NoActions)));
    /// ```
    pub fn lift<E>(self, other: impl FnOnce(Error) -> E) -> E
    where
        E: From<crate::param::InvalidParameter> + From<crate::param::NonFinite>,
    {
        match self {
            Error::InvalidParameter(p) => p.into(),
            Error::NonFinite(n) => n.into(),
            e => other(e),
        }
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
