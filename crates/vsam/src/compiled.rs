//! A transition model flattened into arrays, for the planners' inner loops.

use crate::error::{Error, Result};
use crate::model::{TransitionModel, n_pairs, probability};
use somrl_traits::InvalidParameter;
use somrl_traits::param::finite_value;
use somrl_traits::{ActionId, StateId};

/// Every known pair's outcomes in contiguous arrays: pair p = s * n_actions + a has outcomes
/// `start[p]..start[p + 1]`, each with its next state, probability, reward and a continuation
/// factor (0 after a terminal outcome, else 1).
#[derive(Debug, Clone)]
pub(crate) struct Compiled {
    pub n_states: usize,
    pub n_actions: usize,
    pub start: Vec<usize>,
    pub next: Vec<u32>,
    pub prob: Vec<f64>,
    pub reward: Vec<f64>,
    pub cont: Vec<f64>,
    pub known: Vec<bool>,
}

impl Compiled {
    /// Flattens `m`, checking what a user's [`TransitionModel`] could get wrong: sizes whose
    /// product overflows, next states out of range (they would index past the values),
    /// probabilities outside [0, 1] or rewards that are not finite, more than 2^32 states (next
    /// states are stored as `u32`), and memory that cannot be reserved.
    pub fn new<M: TransitionModel + ?Sized>(m: &M) -> Result<Self> {
        let (ns, na) = (m.n_states(), m.n_actions());
        let n = n_pairs(m)?;
        let too_big = || Error::EmptyModel {
            n_states: ns,
            n_actions: na,
        };
        if u32::try_from(ns - 1).is_err() {
            return Err(InvalidParameter::new(
                "n_states",
                ns as f64,
                "at most 2^32 states for the planners",
            )
            .into());
        }
        let mut start = Vec::new();
        start
            .try_reserve_exact(n.checked_add(1).ok_or_else(too_big)?)
            .map_err(|_| too_big())?;
        let mut known = Vec::new();
        known.try_reserve_exact(n).map_err(|_| too_big())?;
        let mut c = Compiled {
            n_states: ns,
            n_actions: na,
            start,
            next: Vec::new(),
            prob: Vec::new(),
            reward: Vec::new(),
            cont: Vec::new(),
            known,
        };
        for s in 0..ns {
            for a in 0..na {
                c.start.push(c.next.len());
                let outs = m.outcomes(StateId::new(s), ActionId::new(a));
                c.known.push(!outs.is_empty());
                for o in outs {
                    let next = u32::try_from(o.next.index())
                        .ok()
                        .filter(|j| (*j as usize) < ns)
                        .ok_or(Error::StateOutOfRange {
                            state: o.next.index(),
                            n_states: ns,
                        })?;
                    c.next.push(next);
                    c.prob.push(probability(o.probability)?);
                    c.reward.push(finite_value("reward", o.reward)?);
                    c.cont.push(if o.terminal { 0.0 } else { 1.0 });
                }
            }
        }
        c.start.push(c.next.len());
        Ok(c)
    }

    /// sum_j p_j (r_j + gamma cont_j v[next_j]) for pair `p`.
    #[inline]
    pub fn backup(&self, p: usize, gamma: f64, v: &[f64]) -> f64 {
        let mut q = 0.0;
        for k in self.start[p]..self.start[p + 1] {
            q += self.prob[k] * (self.reward[k] + gamma * self.cont[k] * v[self.next[k] as usize]);
        }
        q
    }

    /// The least reward of any outcome (+inf for a model without outcomes).
    pub fn lowest_reward(&self) -> f64 {
        self.reward.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// The number of known pairs.
    pub fn n_known(&self) -> usize {
        self.known.iter().filter(|k| **k).count()
    }
}
