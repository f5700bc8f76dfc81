#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod action_map;
mod agent;
mod agent_builder;
mod bounds;
mod discretize;
pub mod env;
mod episode;
mod error;
mod evaluate;
mod planner;
pub mod policy;
mod soft_agent;
mod step_size;
mod table;
mod table_builder;
pub mod traces;
mod trainer;
pub mod update;

pub use action_map::{ActionMapAgent, ActionMapAgentBuilder};
pub use agent::{Adaptive, Agent, Encoder, Fixed};
pub use agent_builder::AgentBuilder;
pub use discretize::{Bins, Product, Tabular};
pub use env::{Cell, Chain, GridWorld};
pub use env::{
    FiniteMdp, FiniteMdpBuilder, FrozenLake, FrozenLakeBuilder, ObservationNoise, StickyActions,
    Taxi, TaxiState, TimeLimit,
};
pub use episode::{Episode, EpisodeEnd, Rewards, StepRecord, run_episode};
pub use error::{Error, Result};
pub use evaluate::{evaluate, rollout};
pub use planner::Planner;
pub use policy::{EpsilonGreedy, EpsilonGreedyRandomTies, EpsilonProportional, Greedy, Softmax};
pub use soft_agent::{SoftAgent, SoftAgentBuilder};
pub use step_size::StepSize;
pub use table::QTable;
pub use table_builder::QTableBuilder;
pub use traces::{SarsaLambda, TrueOnlineSarsaLambda, WatkinsQLambda};
pub use trainer::{Observer, OnEpisode, Trainer, TrainerBuilder, TrainingReport};
pub use update::{DoubleQLearning, ExpectedSarsa, QLearning, QLearningForm, Sarsa, UpdateRule};
pub use update::{
    HystereticQLearning, MaxminQLearning, RLearning, RhoUpdate, SpeedyPrevious, SpeedyQLearning,
    SpeedyStepSize, VarianceWeights, WeightedQLearning,
};
