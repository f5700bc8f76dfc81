//! The traces of one episode, kept sparse: the (index, trace) pairs above the cut-off, in the
//! order they were first visited. Every learner of [`traces`](crate::traces) runs its step here.

use super::Trace;
use crate::error::{Error, Result};

/// One step of a learner with traces on a table of values (Q(s, a) flattened state by state, or
/// V(s)): the trace of `index` grows by `trace` at step size `alpha`, every value with a trace
/// moves by `coef` z, the value at `index` also by `extra` (true online's correction), and every
/// trace then decays by `decay` = gamma lambda and is dropped at or below `cutoff`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TraceStep {
    pub(crate) index: usize,
    pub(crate) trace: Trace,
    pub(crate) alpha: f64,
    pub(crate) coef: f64,
    pub(crate) extra: Option<f64>,
    pub(crate) decay: f64,
    pub(crate) cutoff: f64,
}

impl TraceStep {
    /// The new value of an entry at `value` with trace `z`; `at_index` for the visited one.
    /// `coef * z` first and `extra` after, as the book writes true online's update, so that a
    /// trace of 1 and no extra give the one-step rules' `value + alpha delta` exactly.
    #[inline(always)]
    fn moved(&self, value: f64, z: f64, at_index: bool) -> f64 {
        let v = value + self.coef * z;
        match self.extra {
            Some(extra) if at_index => v + extra,
            _ => v,
        }
    }
}

/// The traces above the cut-off, as (index, z) with z already decayed for the next step.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct SparseTraces {
    active: Vec<(usize, f64)>,
}

impl SparseTraces {
    /// The number of traces kept.
    pub(crate) fn len(&self) -> usize {
        self.active.len()
    }

    /// Forgets every trace (an episode's end, Watkins's cut).
    pub(crate) fn clear(&mut self) {
        self.active.clear();
    }

    /// Runs `step` on `values`, in O(traces kept). Every new value is computed and checked
    /// before anything is written, so that an error leaves the values and the traces as they
    /// were.
    ///
    /// # Errors
    ///
    /// [`Error::ShapeMismatch`] when an index is beyond `values` (traces of another table),
    /// [`Error::Overflow`] when a new value is not finite.
    pub(crate) fn apply(&mut self, values: &mut [f64], step: &TraceStep) -> Result<()> {
        let beyond = || Error::ShapeMismatch("a trace's index is beyond the table of values");
        let finite = |new: f64| -> Result<()> {
            if new.is_finite() {
                Ok(())
            } else {
                Err(Error::Overflow {
                    what: "new value",
                    value: new,
                })
            }
        };
        // Pass 1 (reads only): the visited entry's place, every other entry's new value checked.
        let mut found = None;
        for (p, &(i, z)) in self.active.iter().enumerate() {
            if i == step.index {
                found = Some(p);
            } else {
                finite(step.moved(*values.get(i).ok_or_else(beyond)?, z, false))?;
            }
        }
        let z_index = step
            .trace
            .bumped(found.map_or(0.0, |p| self.active[p].1), step.alpha);
        let value = *values.get(step.index).ok_or_else(beyond)?;
        finite(step.moved(value, z_index, true))?;
        // Checked: pass 2 writes every value, decays every trace and drops those at or below
        // the cut-off (written as "keep while above", so that c = 0 drops the exact zeros of
        // gamma lambda = 0).
        match found {
            Some(p) => self.active[p].1 = z_index,
            None => self.active.push((step.index, z_index)),
        }
        self.active.retain_mut(|(i, z)| {
            values[*i] = step.moved(values[*i], *z, *i == step.index);
            *z *= step.decay;
            *z > step.cutoff
        });
        Ok(())
    }
}
