#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod action_values;
mod environment;
mod error;
mod ids;
pub mod memory;
mod policy;
mod quantizer;
pub mod save;
pub mod schedule;
mod transition;

pub use action_values::ActionValues;
pub use environment::{Environment, Step};
pub use error::{Error, Result};
pub use ids::{ActionId, StateId};
pub use policy::Policy;
pub use quantizer::{AdaptiveQuantizer, Quantizer};
pub use schedule::{
    AnySchedule, Constant, Exponential, InverseTime, LinearDecay, Scaled, Schedule,
};
pub use transition::Transition;

/// The random number generator traits every drawing function takes (`rng: &mut R` with
/// `R: Rng + ?Sized`), re-exported so that implementers name the same `rand` version.
pub use rand::Rng;
