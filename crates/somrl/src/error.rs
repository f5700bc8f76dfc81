//! One error for the whole family, so that `?` works across the crates in one function.

use somrl_traits::save::SaveError;
use somrl_traits::{InvalidParameter, NonFinite};
use std::error::Error as StdError;

/// Any error of the somrl crates, of the shared parameter checks, of a save, or of the user's
/// own code (an environment's or an encoder's error, boxed).
///
/// Every crate's error converts into it with `From`, so a function returning
/// [`somrl::Result`](crate::Result) can use `?` on a map's, a table's, a world's and a
/// state-action map's results alike. The message is the wrapped error's own, unchanged.
///
/// ```
/// use somrl::prelude::*;
///
/// fn build() -> somrl::Result<(Som<f64>, QTable)> {
///     let som = Som::new(Lattice::rectangular(3, 3)?, 2, Gaussian::minisom(0.5, 1.0, 100)?.into())?; // som_core::Error, somrl_traits::Error
///     let table = QTable::new(som.n_units(), 4, 0.0)?; // qlearn::Error
///     Ok((som, table))
/// }
/// let (som, table) = build()?;
/// assert_eq!(table.n_states(), som.n_units());
///
/// // A parameter error reads the same whichever crate found it, and can be picked out.
/// let err: somrl::Error = Constant::new(f64::NAN).unwrap_err().into();
/// assert_eq!(err.invalid_parameter().map(|p| p.name), Some("value"));
/// # Ok::<(), somrl::Error>(())
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// From som-core: building, training or querying a map.
    #[error(transparent)]
    Som(#[from] som_core::Error),
    /// From qlearn: tables, policies, update rules, the agent, episodes.
    #[error(transparent)]
    Qlearn(#[from] qlearn::Error),
    /// From vsam: state-action maps, models, offline planning.
    #[error(transparent)]
    Vsam(#[from] vsam::Error),
    /// From robot-model: geometry, sensors, cameras, worlds.
    #[error(transparent)]
    Robot(#[from] robot_model::Error),
    /// From qlearn-svm: SVMs, the generalizer, the classifier.
    #[cfg(feature = "svm")]
    #[cfg_attr(docsrs, doc(cfg(feature = "svm")))]
    #[error(transparent)]
    Svm(#[from] qlearn_svm::Error),
    /// From som-plot: a picture's options, sizes, or its writing.
    #[cfg(feature = "plot")]
    #[cfg_attr(docsrs, doc(cfg(feature = "plot")))]
    #[error(transparent)]
    Plot(#[from] som_plot::Error),
    /// From somrl-traits: schedules, policy choices.
    #[error(transparent)]
    Traits(#[from] somrl_traits::Error),
    /// A parameter out of its range, from one of the shared checks
    /// ([`somrl_traits::param`]) called directly.
    #[error(transparent)]
    InvalidParameter(#[from] InvalidParameter),
    /// A NaN or infinite input value, from one of the shared checks called directly.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A file save that failed ([`somrl_traits::save::write_atomic`]).
    #[error(transparent)]
    Save(#[from] SaveError),
    /// An input or output error (reading a saved model, say).
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The user's own error (an environment's, an encoder's, a file format's), boxed; see
    /// [`Error::other`].
    #[error(transparent)]
    Other(#[from] Box<dyn StdError + Send + Sync>),
}

/// `Result` with [`enum@Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Wraps any other error (a `serde_json::Error`, a user's environment error), for
    /// `.map_err(somrl::Error::other)?` where no `From` applies.
    ///
    /// ```
    /// let err = somrl::Error::other("the robot's battery is flat");
    /// assert_eq!(err.to_string(), "the robot's battery is flat");
    /// let parse: somrl::Result<f64> = "x".parse::<f64>().map_err(somrl::Error::other);
    /// assert!(parse.is_err());
    /// ```
    pub fn other(e: impl Into<Box<dyn StdError + Send + Sync>>) -> Self {
        Error::Other(e.into())
    }

    /// The shared parameter error inside this error, whichever crate (or a user's boxed error
    /// wrapping one of them) reported it: the parameter's name, the value given and what was
    /// expected.
    ///
    /// ```
    /// use somrl::prelude::*;
    ///
    /// let err: somrl::Error = InverseTime::new(1.0, -1.0).unwrap_err().into();
    /// let p = err.invalid_parameter().expect("a parameter error");
    /// assert_eq!((p.name, p.value), ("k", -1.0));
    /// assert!(somrl::Error::other("not a parameter").invalid_parameter().is_none());
    /// ```
    pub fn invalid_parameter(&self) -> Option<&InvalidParameter> {
        find(self)
    }

    /// The shared "NaN or infinite input" error inside this error, whichever crate (or a
    /// user's boxed error wrapping one of them) reported it.
    ///
    /// ```
    /// use somrl::traits::NonFinite;
    ///
    /// let err = somrl::Error::from(NonFinite::new("reward", f64::NAN));
    /// assert_eq!(err.non_finite().map(|n| n.what), Some("reward"));
    /// ```
    pub fn non_finite(&self) -> Option<&NonFinite> {
        find(self)
    }
}

/// The first error of type `T` on the way from `e` down through the wrapped errors.
fn find<'a, T: StdError + 'static>(e: &'a (dyn StdError + 'static)) -> Option<&'a T> {
    let mut e = e;
    loop {
        if let Some(t) = e.downcast_ref::<T>() {
            return Some(t);
        }
        e = wrapped(e)?;
    }
}

/// The error that `e` wraps. The family's errors wrap theirs in `#[error(transparent)]`
/// variants, whose `source()` skips the wrapped error itself, so each is looked into by
/// name; any other error (a user's) by its `source()`.
fn wrapped<'a>(e: &'a (dyn StdError + 'static)) -> Option<&'a (dyn StdError + 'static)> {
    if let Some(e) = e.downcast_ref::<Error>() {
        return Some(match e {
            Error::Som(e) => e,
            Error::Qlearn(e) => e,
            Error::Vsam(e) => e,
            Error::Robot(e) => e,
            #[cfg(feature = "svm")]
            Error::Svm(e) => e,
            #[cfg(feature = "plot")]
            Error::Plot(e) => e,
            Error::Traits(e) => e,
            Error::InvalidParameter(e) => e,
            Error::NonFinite(e) => e,
            Error::Save(e) => e,
            Error::Io(e) => e,
            Error::Other(e) => e.as_ref(),
        });
    }
    if let Some(e) = e.downcast_ref::<somrl_traits::Error>() {
        return match e {
            somrl_traits::Error::InvalidParameter(p) => Some(p),
            somrl_traits::Error::NonFinite(n) => Some(n),
            _ => None,
        };
    }
    if let Some(e) = e.downcast_ref::<som_core::Error>() {
        return match e {
            som_core::Error::InvalidParameter(p) => Some(p),
            som_core::Error::NonFinite(n) => Some(n),
            som_core::Error::Schedule(e) => Some(e),
            _ => None,
        };
    }
    if let Some(e) = e.downcast_ref::<qlearn::Error>() {
        return match e {
            qlearn::Error::InvalidParameter(p) => Some(p),
            qlearn::Error::NonFinite(n) => Some(n),
            qlearn::Error::Traits(e) => Some(e),
            qlearn::Error::Encoder(e)
            | qlearn::Error::Environment(e)
            | qlearn::Error::Policy(e) => Some(e.as_ref()),
            _ => None,
        };
    }
    if let Some(e) = e.downcast_ref::<vsam::Error>() {
        return match e {
            vsam::Error::InvalidParameter(p) => Some(p),
            vsam::Error::NonFinite(n) => Some(n),
            vsam::Error::Qlearn(e) => Some(e),
            vsam::Error::Traits(e) => Some(e),
            vsam::Error::Encoder(e) | vsam::Error::Policy(e) | vsam::Error::Environment(e) => {
                Some(e.as_ref())
            }
            _ => None,
        };
    }
    if let Some(e) = e.downcast_ref::<robot_model::Error>() {
        return match e {
            robot_model::Error::InvalidParameter(p) => Some(p),
            robot_model::Error::Traits(e) => Some(e),
            _ => None,
        };
    }
    #[cfg(feature = "svm")]
    if let Some(e) = e.downcast_ref::<qlearn_svm::Error>() {
        return match e {
            qlearn_svm::Error::InvalidParameter(p) => Some(p),
            qlearn_svm::Error::NonFinite(n) => Some(n),
            qlearn_svm::Error::Qlearn(e) => Some(e),
            qlearn_svm::Error::Robot(e) => Some(e),
            _ => None,
        };
    }
    #[cfg(feature = "plot")]
    if let Some(e) = e.downcast_ref::<som_plot::Error>() {
        return match e {
            som_plot::Error::InvalidParameter(p) => Some(p),
            som_plot::Error::NonFinite(n) => Some(n),
            som_plot::Error::Som(e) => Some(e),
            som_plot::Error::Io(e) => Some(e),
            _ => None,
        };
    }
    e.source()
}
