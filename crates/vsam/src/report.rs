//! What a planner did.

/// The account of an offline learning run: how much work it did and how close it got.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Report {
    /// Full sweeps over the pairs (value iteration); 0 for the others.
    pub sweeps: u64,
    /// Single-pair updates of Q (backups or sample updates).
    pub updates: u64,
    /// The largest change of a Q-value in the last sweep (value iteration), the last update
    /// window (replay), or the largest remaining priority (prioritized sweeping).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub last_max_change: f64,
    /// Whether the stopping tolerance was reached (rather than the work limit).
    pub converged: bool,
}
