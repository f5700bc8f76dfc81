//! Reference environments for tests, docs and benchmarks: a chain, a gridworld with walls, and
//! Sutton and Barto's cliff walking; a world given by its model ([`FiniteMdp`]); Gymnasium's
//! FrozenLake and Taxi, entry for entry; and wrappers (a time limit, observation noise, sticky
//! actions). The worlds observe a [`StateId`](somrl_traits::StateId) and expose their model, so
//! that a test can compute Q* by value iteration.

mod chain;
mod dyna_maze;
mod finite_mdp;
mod frozen_lake;
mod gridworld;
mod taxi;
pub mod wrappers;

pub use chain::Chain;
pub use finite_mdp::{FiniteMdp, FiniteMdpBuilder};
pub use frozen_lake::{FrozenLake, FrozenLakeBuilder};
pub use gridworld::{Cell, GridWorld};
pub use taxi::{Taxi, TaxiState};
pub use wrappers::{ObservationNoise, StickyActions, TimeLimit};
