use super::{UpdateRule, bootstrap, move_toward};
use crate::QTable;
use crate::error::{Error, Result};
use crate::table::argmax;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Transition};

/// Double Q-learning (van Hasselt, 2010): two tables A (the agent's table) and B (held here).
/// Each update flips a fair coin from the rng: heads updates A toward
/// r + gamma B(s', argmax_b A(s', b)), tails updates B toward r + gamma A(s', argmax_b B(s', b));
/// the agent acts on A + B. Decoupling the choice of the maximizing action from its evaluation
/// removes Q-learning's maximization bias.
///
/// ```
/// use qlearn::{DoubleQLearning, QTable};
/// let q = QTable::new(10, 4, 0.0)?;
/// let rule = DoubleQLearning::for_table(&q);
/// assert_eq!(rule.second().n_states(), 10);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DoubleQLearning {
    b: QTable,
}

impl DoubleQLearning {
    /// A second table shaped and initialized like `a`.
    pub fn for_table(a: &QTable) -> Self {
        Self { b: a.clone() }
    }

    /// Table B.
    pub fn second(&self) -> &QTable {
        &self.b
    }
}

impl UpdateRule for DoubleQLearning {
    /// A + B; when a sum overflows (both tables near f64::MAX), (A + B) / 2 for the whole row,
    /// which ranks the actions the same and keeps the row finite for the policy.
    fn action_values<'a>(&'a self, q: &'a QTable, s: usize, scratch: &'a mut [f64]) -> &'a [f64] {
        let mut finite = true;
        for ((o, a), b) in scratch
            .iter_mut()
            .zip(q.row_unchecked(s))
            .zip(self.b.row_unchecked(s))
        {
            *o = a + b;
            finite &= o.is_finite();
        }
        if !finite {
            for ((o, a), b) in scratch
                .iter_mut()
                .zip(q.row_unchecked(s))
                .zip(self.b.row_unchecked(s))
            {
                *o = a / 2.0 + b / 2.0;
            }
        }
        scratch
    }

    fn check_shape(&self, q: &QTable) -> Result<()> {
        if self.b.n_states() != q.n_states() || self.b.n_actions() != q.n_actions() {
            return Err(Error::ShapeMismatch(
                "double Q-learning's second table has a different shape from the agent's",
            ));
        }
        Ok(())
    }

    fn ensure_states(&mut self, n_states: usize) -> Result<()> {
        self.b.ensure_states(n_states)
    }

    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        _step: u64,
        rng: &mut R,
    ) -> Result<f64> {
        self.check_shape(q)?;
        let (update, evaluate) = if rng.random::<bool>() {
            (q, &self.b)
        } else {
            (&mut self.b, &*q)
        };
        let target = bootstrap(t, gamma, |s2| {
            evaluate.row_unchecked(s2)[argmax(update.row_unchecked(s2))]
        });
        move_toward(update, t, target, alpha)
    }
}
