use super::{UpdateRule, bootstrap, move_toward};
use crate::QTable;
use crate::error::{Error, Result};
use crate::table::reserve_to;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Transition, param};

/// Maxmin Q-learning (Lan, Pan, Fyshe and White, 2020), tabular and without replay, as
/// mushroom-rl's `MaxminQLearning`: N estimates Q_1 (the agent's table) .. Q_N (held here). The
/// agent acts on Q_min(s, b) = min_i Q_i(s, b); each update draws one estimate i uniformly from
/// the rng and moves Q_i(s, a) toward r + gamma max_b Q_min(s', b).
///
/// Q-learning overestimates (the max of noisy estimates), the min of N estimates underestimates;
/// N sets the bias between the two (the paper's Theorem 1), so noisy rewards do not inflate the
/// values. N = 1 is Q-learning, bit for bit: with a single estimate nothing is drawn, so the
/// rng stream is Q-learning's too.
///
/// The paper updates a random subset of the estimates from a replay buffer; this is its
/// one-estimate, one-transition form (mushroom-rl's choice). The step size is the agent's, and
/// a visit-count step size counts the visits of (s, a) over all estimates; mushroom-rl gives
/// each estimate a learning rate of its own, which counts only that estimate's updates (the
/// same for a constant step size).
///
/// ```
/// use qlearn::{MaxminQLearning, QTable};
/// let q = QTable::new(10, 4, 0.0)?;
/// let rule = MaxminQLearning::builder().estimates(4).build(&q)?;
/// assert_eq!(rule.estimates(), 4);
/// assert_eq!(rule.others().len(), 3); // the agent's table is the first
/// assert!(MaxminQLearning::builder().estimates(0).build(&q).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "MaxminRaw"))]
pub struct MaxminQLearning {
    others: Vec<QTable>,
}

/// The builder of a [`MaxminQLearning`] rule: the number of estimates, then the agent's table,
/// whose shape and initial values the other estimates copy.
///
/// ```
/// use qlearn::{MaxminQLearning, QTable};
/// let rule = MaxminQLearning::builder().estimates(2).build(&QTable::new(3, 2, 0.5)?)?;
/// assert_eq!(rule.others()[0].values(), &[0.5; 6]);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MaxminQLearningBuilder {
    estimates: usize,
}

impl Default for MaxminQLearningBuilder {
    /// Two estimates.
    fn default() -> Self {
        Self { estimates: 2 }
    }
}

impl MaxminQLearningBuilder {
    /// N, the number of estimates, in 1..=[`MaxminQLearning::MAX_ESTIMATES`] (default 2).
    pub fn estimates(mut self, n: usize) -> Self {
        self.estimates = n;
        self
    }

    /// The rule for an agent learning into `table`: N - 1 copies of it.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for N = 0 or above [`MaxminQLearning::MAX_ESTIMATES`];
    /// [`Error::TooManyStates`] when the copies do not fit in memory.
    pub fn build(self, table: &QTable) -> Result<MaxminQLearning> {
        check_estimates(self.estimates)?;
        let mut others = Vec::new();
        reserve_to(&mut others, self.estimates - 1)?;
        for _ in 1..self.estimates {
            others.push(table.try_clone()?);
        }
        Ok(MaxminQLearning { others })
    }
}

fn check_estimates(n: usize) -> Result<usize> {
    param::nonzero("estimates", n)?;
    Ok(param::at_most(
        "estimates",
        n,
        MaxminQLearning::MAX_ESTIMATES,
        "at most MaxminQLearning::MAX_ESTIMATES = 1024 estimates",
    )?)
}

impl MaxminQLearning {
    /// The largest N: every step of the agent takes a min over N rows, so N bounds its cost.
    pub const MAX_ESTIMATES: usize = 1024;

    /// The builder (N = 2 unless set).
    pub fn builder() -> MaxminQLearningBuilder {
        MaxminQLearningBuilder::default()
    }

    /// N, the agent's table included.
    pub fn estimates(&self) -> usize {
        self.others.len() + 1
    }

    /// Q_2 .. Q_N (Q_1 is the agent's table).
    pub fn others(&self) -> &[QTable] {
        &self.others
    }
}

impl UpdateRule for MaxminQLearning {
    /// min_i Q_i(s, b) for every action b (for N = 1 the agent's row itself). Costs O(N x
    /// actions).
    fn action_values<'a>(&'a self, q: &'a QTable, s: usize, scratch: &'a mut [f64]) -> &'a [f64] {
        if self.others.is_empty() {
            return q.row_unchecked(s);
        }
        let row = q.row_unchecked(s);
        scratch[..row.len()].copy_from_slice(row);
        for other in &self.others {
            for (o, v) in scratch.iter_mut().zip(other.row_unchecked(s)) {
                if *v < *o {
                    *o = *v;
                }
            }
        }
        &scratch[..row.len()]
    }

    fn check_shape(&self, q: &QTable) -> Result<()> {
        if self
            .others
            .iter()
            .any(|o| o.n_states() != q.n_states() || o.n_actions() != q.n_actions())
        {
            return Err(Error::ShapeMismatch(
                "maxmin Q-learning's estimates have a different shape from the agent's table",
            ));
        }
        Ok(())
    }

    /// Reserves every estimate's memory before growing any, so that a failure leaves all of them
    /// as they were.
    fn ensure_states(&mut self, n_states: usize) -> Result<()> {
        for o in &mut self.others {
            o.reserve_states(n_states)?;
        }
        for o in &mut self.others {
            o.ensure_states(n_states)?;
        }
        Ok(())
    }

    /// # Errors
    ///
    /// Besides [`UpdateRule::update_checked`]'s: [`Error::ShapeMismatch`] when the estimates'
    /// shape is not the agent table's. Costs O(N x actions).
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
        let target = bootstrap(t, gamma, |s2| {
            let mut best = f64::NEG_INFINITY;
            for (b, v) in q.row_unchecked(s2).iter().enumerate() {
                let min = self
                    .others
                    .iter()
                    .map(|o| o.row_unchecked(s2)[b])
                    .fold(*v, |m, x| if x < m { x } else { m });
                if min > best {
                    best = min;
                }
            }
            best
        });
        // No draw for a single estimate: N = 1 leaves the rng as Q-learning leaves it.
        let i = if self.others.is_empty() {
            0
        } else {
            rng.random_range(0..self.estimates())
        };
        match i {
            0 => move_toward(q, t, target, alpha),
            i => move_toward(&mut self.others[i - 1], t, target, alpha),
        }
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MaxminRaw {
    others: Vec<QTable>,
}

#[cfg(feature = "serde")]
impl TryFrom<MaxminRaw> for MaxminQLearning {
    type Error = Error;
    /// Each table was checked as it was loaded; here their number and that they share one
    /// shape (the agent checks that shape against its own table).
    fn try_from(raw: MaxminRaw) -> Result<Self> {
        check_estimates(raw.others.len().saturating_add(1))?;
        if let Some(first) = raw.others.first()
            && raw
                .others
                .iter()
                .any(|o| o.n_states() != first.n_states() || o.n_actions() != first.n_actions())
        {
            return Err(Error::ShapeMismatch(
                "maxmin Q-learning's estimates have different shapes",
            ));
        }
        Ok(Self { others: raw.others })
    }
}
