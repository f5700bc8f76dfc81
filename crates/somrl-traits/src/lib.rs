#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod action_values;
mod dyn_environment;
mod dyn_policy;
mod environment;
mod error;
mod ids;
mod map_input;
mod memory;
mod outcome;
pub mod param;
mod policy;
mod prototypes;
mod quantizer;
pub mod save;
pub mod schedule;
#[cfg(feature = "serde")]
#[cfg_attr(docsrs, doc(cfg(feature = "serde")))]
pub mod serde_float;
mod soft_quantizer;
mod transition;

pub use action_values::ActionValues;
pub use dyn_environment::DynEnvironment;
pub use dyn_policy::DynPolicy;
pub use environment::{Environment, Step};
pub use error::{Error, Result};
pub use ids::{ActionId, StateId};
pub use map_input::{MapInput, MapInputRef, QuantizerExt};
pub use outcome::Outcome;
pub use param::{InvalidParameter, NonFinite, ParamGuard};
pub use policy::Policy;
pub use prototypes::PrototypeMap;
pub use quantizer::{AdaptiveQuantizer, Quantizer};
pub use schedule::{
    AnySchedule, Constant, Exponential, InverseTime, LinearDecay, Scaled, Schedule,
};
pub use soft_quantizer::SoftQuantizer;
pub use transition::Transition;

/// Not public API: helpers the other crates of the family share, exempt from semver.
///
/// `memory::try_filled` (allocation that reports failure) is used by som-core, qlearn,
/// robot-model and vsam; it lives here once rather than five times, and is hidden because it is
/// no part of what the family offers its users. Do not use it from outside the family: it may
/// change or go in any release.
#[doc(hidden)]
pub mod __private {
    pub use crate::memory::try_filled;
}

/// The random number generator traits every drawing function takes (`rng: &mut R` with
/// `R: Rng + ?Sized`), and [`RngExt`] for its drawing methods (`random_range`, `random_bool`),
/// re-exported so that users and implementers name the same `rand` version without adding it.
///
/// ```
/// use somrl_traits::RngExt;
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// let mut rng = StdRng::seed_from_u64(7);
/// let x: usize = rng.random_range(0..6);
/// assert!(x < 6);
/// ```
pub use rand::{Rng, RngExt};

/// The `rand` crate this family is built on (seedable generators: `rand::rngs::StdRng`,
/// `rand::SeedableRng`), so that a user needs no `rand` dependency of a matching version.
pub use rand;
