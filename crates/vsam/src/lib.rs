#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod compiled;
mod dyna;
mod error;
mod goal_directed;
mod greedy;
mod map;
mod model;
mod move_map;
mod prioritized;
mod record;
mod replay;
mod report;
mod step_size;
mod table1;
mod unvisited;
mod value_iteration;

pub use dyna::{DynaOutcome, DynaQ, DynaQBuilder, dyna_q};
pub use error::{Error, Result};
pub use goal_directed::{GoalDirected, GoalDirectedBuilder};
pub use greedy::{RecordedGreedy, greedy_recorded};
pub use map::{StateActionMap, Successor};
pub use model::{ExplicitModel, Outcome, TransitionModel};
pub use move_map::MoveMap;
pub use prioritized::{PrioritizedSweeping, PrioritizedSweepingBuilder, prioritized_sweeping};
pub use record::{record_random, record_random_observed};
pub use replay::{
    ReplayQLearning, ReplayQLearningBuilder, ReplayReward, replay_q_learning,
    replay_q_learning_rewarded,
};
pub use report::Report;
pub use table1::Table1;
pub use unvisited::Unvisited;
pub use value_iteration::{ValueIteration, ValueIterationBuilder, value_iteration};
