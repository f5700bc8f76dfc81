//! The experiment library of the somrl example binaries: the three papers' experiments as
//! functions (shared by the binaries and the tests), their figures, statistics, and the
//! options every binary takes.

// Not published: the library crates document every error and panic; this crate's helpers
// are internal to the binaries and tests.
#![allow(clippy::missing_errors_doc, clippy::missing_panics_doc)]

pub mod cli;
pub mod dyna_exp;
pub mod figures;
pub mod ko_exp;
pub mod nxt_agents;
pub mod nxt_exp;
pub mod nxt_open;
pub mod plot;
pub mod soft_exp;
pub mod stats;
pub mod vsam_exp;
pub mod walk_exp;
