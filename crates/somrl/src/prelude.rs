//! The traits of the family and the types of its common tasks, for `use somrl::prelude::*`.
//!
//! Traits: [`Quantizer`], [`AdaptiveQuantizer`], [`QuantizerExt`] (`map_input`),
//! [`Environment`], [`ActionValues`], [`Policy`], [`Schedule`], and rand's [`Rng`], [`RngExt`]
//! (`random_range`) and [`SeedableRng`] (`seed_from_u64`). Types: the ids and steps; schedules;
//! a map and what builds it; a Q-table, an agent and its parts; a state-action map and its
//! choices; the VSAM world; the SVM generalizer (feature `svm`); and [`Error`] (not `Result`,
//! which would shadow std's `Result<T, E>`: write `somrl::Result<T>`).
//! Functions stay in their modules (`somrl::vsam::record_random`), so that a name says where
//! it comes from.
//!
//! ```
//! use somrl::prelude::*;
//!
//! let mut rng = StdRng::seed_from_u64(1);
//! let a: usize = rng.random_range(0..6);
//! let table = QTable::new(4, 6, 0.0)?;
//! assert_eq!(table.greedy(&StateId::new(0))?, ActionId::new(0));
//! assert!(a < 6);
//! # Ok::<(), somrl::Error>(())
//! ```

// `Result` stays out: a one-parameter alias would shadow std's `Result<T, E>` in a glob import.
pub use crate::Error;

pub use somrl_traits::rand::rngs::StdRng;
pub use somrl_traits::rand::{Rng, RngExt, SeedableRng};
pub use somrl_traits::{
    ActionId, ActionValues, AdaptiveQuantizer, Constant, Environment, Exponential, InverseTime,
    LinearDecay, Policy, Quantizer, QuantizerExt, Scaled, Schedule, StateId, Step, Transition,
};

pub use som_core::{Dataset, Distance, Gaussian, Lattice, Linear, Som};

pub use qlearn::{
    Adaptive, Agent, EpsilonGreedy, Fixed, Greedy, QLearning, QTable, Sarsa, StepSize, Tabular,
};

pub use vsam::{StateActionMap, Unvisited};

pub use robot_model::{ActionSet, Pose, VsamConfig, VsamObservation, VsamWorld};

#[cfg(feature = "svm")]
#[cfg_attr(docsrs, doc(cfg(feature = "svm")))]
pub use qlearn_svm::{Generalizer, Kernel, LabelRule, SvmParams};
