#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod error;
pub mod prelude;

pub use error::{Error, Result};

/// The shared vocabulary ([`somrl_traits`]): ids, transitions, the quantizer, environment,
/// action-value, policy and schedule traits, the mapped-input adapters, checked parameters.
pub use somrl_traits as traits;

/// Kohonen self-organizing maps ([`som_core`]).
pub use som_core as som;

/// Tabular reinforcement learning ([`qlearn`]): Q-tables, update rules, policies, the agent.
pub use qlearn;

/// The Visual State-Action Map ([`vsam`]): recording, models, offline planning.
pub use vsam;

/// The papers' robots, sensors, cameras, arenas and worlds ([`robot_model`]).
pub use robot_model as robot;

/// Generalizing a Q-table with SVMs ([`qlearn_svm`]); feature `svm`, off by default because
/// it brings linfa, ndarray and a second `rand` major.
#[cfg(feature = "svm")]
#[cfg_attr(docsrs, doc(cfg(feature = "svm")))]
pub use qlearn_svm as svm;

/// Pictures of maps ([`som_plot`]): U-matrix, hit maps and component planes as PNG and CSV;
/// feature `plot`, off by default because it brings a PNG encoder.
#[cfg(feature = "plot")]
#[cfg_attr(docsrs, doc(cfg(feature = "plot")))]
pub use som_plot as plot;

/// The `rand` crate of the family (`rand::rngs::StdRng`, `rand::SeedableRng`), so that no
/// `rand` dependency of a matching version is needed.
pub use somrl_traits::rand;
