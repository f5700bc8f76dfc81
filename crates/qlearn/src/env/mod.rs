//! Reference environments for tests, docs and benchmarks: a chain, a gridworld with walls, and
//! Sutton and Barto's cliff walking. Each observes a [`StateId`](somrl_traits::StateId) and
//! exposes its model, so that a test can compute Q* by value iteration.

mod chain;
mod dyna_maze;
mod gridworld;

pub use chain::Chain;
pub use gridworld::{Cell, GridWorld};
