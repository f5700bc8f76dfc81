//! The traits of the family and the types and runners of its common tasks, for
//! `use somrl::prelude::*`.
//!
//! Traits: [`Quantizer`], [`AdaptiveQuantizer`], [`QuantizerExt`] (`map_input`,
//! `map_input_ref`), [`Environment`], [`ActionValues`], [`Policy`], [`Schedule`], and rand's
//! [`Rng`], [`RngExt`] (`random_range`) and [`SeedableRng`] (`seed_from_u64`). Types: the ids
//! and steps; schedules; a map (built by [`Som::builder`]) and its quality options; a Q-table,
//! an agent and its parts (each with a `builder()`), the [`Trainer`] and what an episode gives;
//! a state-action map, its planners (each with a `builder()`) and the paper's
//! [`RecordedGreedy`] policy; the VSAM world; the SVM generalizer (feature `svm`); and
//! [`Error`] (not `Result`, which would shadow std's `Result<T, E>`: write `somrl::Result<T>`).
//! Runners: [`evaluate`] (an agent's policy, learning nothing), [`rollout`] (any chooser of
//! actions) and [`record_random`] (random exploration into a state-action map). Other
//! functions stay in their modules (`somrl::som::...`), so that a name says where it comes
//! from.
//!
//! ```
//! use somrl::prelude::*;
//!
//! let mut rng = StdRng::seed_from_u64(1);
//! let a: usize = rng.random_range(0..6);
//! let table = QTable::builder().n_states(4).n_actions(6).build()?;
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

pub use som_core::{Adjacency, Dataset, Distance, Gaussian, Lattice, Linear, Som, Topology};

pub use qlearn::{
    Adaptive, Agent, Episode, EpisodeEnd, EpsilonGreedy, Fixed, Greedy, GridWorld, QLearning,
    QTable, Rewards, Sarsa, StepSize, Tabular, Trainer, evaluate, rollout,
};

pub use vsam::{
    DynaQ, PrioritizedSweeping, RecordedGreedy, ReplayQLearning, StateActionMap, Unvisited,
    ValueIteration, record_random,
};

// Planning inside the loop (docs/planning.md) and policy iteration.
pub use qlearn::{EpsilonGreedyRandomTies, Planner};
pub use vsam::{
    DynaQPlanner, ModifiedPolicyIteration, PolicyIteration, PrioritizedSweepingPlanner,
};

pub use robot_model::{ActionSet, Pose, VsamConfig, VsamObservation, VsamWorld};

#[cfg(feature = "svm")]
#[cfg_attr(docsrs, doc(cfg(feature = "svm")))]
pub use qlearn_svm::{Generalizer, Kernel, LabelRule, Scaling, Selection, SvmParams, TrainingSet};
