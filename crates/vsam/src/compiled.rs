//! A transition model flattened into arrays, for the planners' inner loops.

use crate::model::TransitionModel;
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
    pub fn new<M: TransitionModel + ?Sized>(m: &M) -> Self {
        let (ns, na) = (m.n_states(), m.n_actions());
        let mut c = Compiled {
            n_states: ns,
            n_actions: na,
            start: Vec::with_capacity(ns * na + 1),
            next: Vec::new(),
            prob: Vec::new(),
            reward: Vec::new(),
            cont: Vec::new(),
            known: Vec::with_capacity(ns * na),
        };
        for s in 0..ns {
            for a in 0..na {
                c.start.push(c.next.len());
                let outs = m.outcomes(StateId::new(s), ActionId::new(a));
                c.known.push(!outs.is_empty());
                for o in outs {
                    c.next.push(o.next.index() as u32);
                    c.prob.push(o.probability);
                    c.reward.push(o.reward);
                    c.cont.push(if o.terminal { 0.0 } else { 1.0 });
                }
            }
        }
        c.start.push(c.next.len());
        c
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

    /// The number of known pairs.
    pub fn n_known(&self) -> usize {
        self.known.iter().filter(|k| **k).count()
    }
}
