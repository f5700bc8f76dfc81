//! Wrappers: each an [`Environment`](somrl_traits::Environment) around any `Environment`,
//! changing one thing about it (Gymnasium's wrappers).

mod observation_noise;
mod sticky_actions;
mod time_limit;

pub use observation_noise::ObservationNoise;
pub use sticky_actions::StickyActions;
pub use time_limit::TimeLimit;
