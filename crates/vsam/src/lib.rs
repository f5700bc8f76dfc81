#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod compiled;
mod dyna;
mod dyna_planner;
mod error;
mod goal_directed;
mod greedy;
mod map;
mod model;
mod move_map;
mod policy_iteration;
mod prioritized;
mod record;
mod replay;
mod report;
mod step_size;
mod sweeping_planner;
mod table1;
mod unvisited;
mod value_iteration;

pub use dyna::{DynaOutcome, DynaQ, DynaQBuilder, dyna_q};
pub use dyna_planner::{DynaQPlanner, DynaQPlannerBuilder, DynaSampling};
pub use error::{Error, Result};
pub use goal_directed::{GoalDirected, GoalDirectedBuilder};
pub use greedy::{RecordedGreedy, greedy_recorded};
pub use map::{StateActionMap, Successor};
pub use model::{ExplicitModel, Outcome, TransitionModel};
pub use move_map::MoveMap;
pub use policy_iteration::{
    ModifiedPolicyIteration, ModifiedPolicyIterationBuilder, PolicyIteration,
    PolicyIterationBuilder,
};
pub use prioritized::{PrioritizedSweeping, PrioritizedSweepingBuilder, prioritized_sweeping};
pub use record::{record_random, record_random_observed};
pub use replay::{
    ReplayQLearning, ReplayQLearningBuilder, ReplayReward, replay_q_learning,
    replay_q_learning_rewarded,
};
pub use report::Report;
pub use sweeping_planner::{PrioritizedSweepingPlanner, PrioritizedSweepingPlannerBuilder};
pub use table1::Table1;
pub use unvisited::Unvisited;
pub use value_iteration::{ValueIteration, ValueIterationBuilder, value_iteration};
