//! The three papers' worlds as [`somrl_traits::Environment`]s.

mod ko;
mod nxt;
mod placement;
mod vsam;

pub use ko::{KoConfig, KoObservation, KoWorld};
pub use nxt::{
    MotorEncoding, NXT_FULL_SPEED, NXT_MAX_SIDE_SONARS, NXT_SPECULAR_LIMIT_DEG, NxtConfig,
    NxtObservation, NxtWorld,
};
pub use vsam::{VsamConfig, VsamObservation, VsamWorld};
