//! The three papers' worlds as [`somrl_traits::Environment`]s.

mod ko;
mod nxt;
mod placement;
mod vsam;

pub use ko::{KoConfig, KoObservation, KoWorld};
pub use nxt::{NxtConfig, NxtObservation, NxtWorld};
pub use vsam::{VsamConfig, VsamObservation, VsamWorld};
