#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod agent;
mod discretize;
pub mod env;
mod episode;
mod error;
pub mod policy;
mod step_size;
mod table;
pub mod update;

pub use agent::{Adaptive, Agent, Encoder, Fixed};
pub use discretize::{Bins, Product, Tabular};
pub use env::{Cell, Chain, GridWorld};
pub use episode::{Episode, EpisodeEnd, run_episode};
pub use error::{Error, Result};
pub use policy::{EpsilonGreedy, EpsilonProportional, Greedy, Softmax};
pub use step_size::StepSize;
pub use table::QTable;
pub use update::{DoubleQLearning, ExpectedSarsa, QLearning, QLearningForm, Sarsa, UpdateRule};
