//! How pairs the model knows nothing of are valued by the planners.

/// How a planner values (state, action) pairs that were never recorded.
///
/// - [`Unvisited::Ignore`] (the default): they keep Q = 0 in the result, are never backed up,
///   and take no part in the max over a state's actions; a state with no known action is worth
///   0, like a terminal state.
/// - [`Unvisited::Fixed`]: their Q is fixed at the value given and they do take part in the
///   max: a low value is pessimistic (avoid the unknown), a high one optimistic (seek it out,
///   the basis of R-max-style exploration).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Unvisited {
    /// Left out of the max; Q = 0 in the table.
    #[default]
    Ignore,
    /// Q fixed at this (finite) value.
    Fixed(#[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))] f64),
}

impl Unvisited {
    /// Checks the value of `Fixed`.
    pub(crate) fn check(self) -> crate::Result<Self> {
        if let Unvisited::Fixed(v) = self {
            crate::error::finite("value of unvisited pairs", v)?;
        }
        Ok(self)
    }

    /// The initial Q of a pair.
    pub(crate) fn initial(self, known: bool) -> f64 {
        match (self, known) {
            (Unvisited::Fixed(v), false) => v,
            _ => 0.0,
        }
    }

    /// The state value: the max over the actions that count.
    #[inline]
    pub(crate) fn state_value(self, q: &[f64], known: &[bool]) -> f64 {
        let mut best = f64::NEG_INFINITY;
        for (v, k) in q.iter().zip(known) {
            if *k || matches!(self, Unvisited::Fixed(_)) {
                best = best.max(*v);
            }
        }
        if best == f64::NEG_INFINITY { 0.0 } else { best }
    }
}
