use super::{UpdateRule, check_update};
use crate::QTable;
use crate::error::{Error, Result};
use crate::table::{max_of, pairs, reserve_to};
use rand::Rng;
use somrl_traits::{ActionId, Transition};

/// Where speedy Q-learning's step size comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum SpeedyStepSize {
    /// The paper's alpha_k = 1 / (k + 1), with k the updates of (s, a) so far (counted by the
    /// rule): 1 at the first update. The agent's step size is not used.
    #[default]
    Visits,
    /// The agent's step size, as mushroom-rl's `SpeedyQLearning` takes a learning rate.
    Agent,
}

/// Which table is speedy Q-learning's previous iterate Q_{k-1}.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum SpeedyPrevious {
    /// Every entry at its value before its own latest update (for an entry not yet updated,
    /// its value in the agent's table, whichever table the rule was built from): when every pair is updated once a sweep, as in the paper's
    /// synchronous algorithm, this is the previous sweep's table. One more table of memory.
    #[default]
    PerEntry,
    /// The whole table as it was before the previous update of any pair, as mushroom-rl's
    /// `SpeedyQLearning` keeps it (it copies the table at every step). Q_{k-1} then differs from
    /// Q_k only in the entry that update changed, so the second term is mostly 0 and the rule
    /// is close to Q-learning with steps 1/(k + 1), which converges slowly for gamma near 1.
    LastStep,
}

/// Speedy Q-learning (Azar, Munos, Ghavamzadeh and Kappen, 2011), online: with T_k Q =
/// r + gamma max_b Q(s', b) (r alone after a terminal step),
///
/// Q_{k+1}(s, a) = Q_k(s, a) + alpha_k (T_k Q_{k-1} - Q_k(s, a)) + (1 - alpha_k) (T_k Q_k - T_k Q_{k-1})
///
/// where Q_{k-1} is the previous iterate ([`SpeedyPrevious`]). The second term takes a step of
/// nearly 1 along the latest change of the target, so that the slowly decaying alpha_k = 1/(k+1)
/// (which gives Q-learning its slow convergence) no longer slows the tracking of the target:
/// the paper's bound is O(1 / sqrt(k)) in the number of iterations where Q-learning with the
/// same steps has a much slower rate.
///
/// The paper states the synchronous algorithm (every pair each iteration, with one sampled
/// next state used for both targets). Online, one transition at a time, k counts the updates of
/// (s, a), and the previous iterate is by default each entry's value before its own latest
/// update ([`SpeedyPrevious::PerEntry`], the paper's previous sweep when pairs are updated in
/// sweeps); mushroom-rl's choice, the table before the previous update of any pair, is
/// [`SpeedyPrevious::LastStep`] (kept as one entry and its old value: O(1) memory where
/// mushroom-rl copies the table every step). Either costs O(actions) a step.
///
/// ```
/// use qlearn::{QTable, SpeedyQLearning, SpeedyStepSize};
/// let q = QTable::new(3, 2, 0.0)?;
/// let rule = SpeedyQLearning::builder()
///     .step_size(SpeedyStepSize::Visits)
///     .previous(qlearn::SpeedyPrevious::PerEntry)
///     .build(&q)?;
/// assert_eq!(rule.updates(1, 0), Some(0));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "SpeedyRaw"))]
pub struct SpeedyQLearning {
    step_size: SpeedyStepSize,
    previous_kind: SpeedyPrevious,
    n_actions: usize,
    /// The agent table's initial value, which its new states take, and so their previous values.
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    initial: f64,
    /// [`SpeedyPrevious::PerEntry`]: each entry's value before its latest update (else empty).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    before: Vec<f64>,
    /// k(s, a): the updates of each pair, state by state.
    updates: Vec<u64>,
    /// [`SpeedyPrevious::LastStep`]: the entry the previous update changed and its value before
    /// it; Q_{k-1} is the table with this entry put back.
    #[cfg_attr(feature = "serde", serde(with = "previous_serde"))]
    previous: Option<(usize, f64)>,
}

/// The builder of a [`SpeedyQLearning`] rule.
///
/// ```
/// use qlearn::{QTable, SpeedyQLearning, SpeedyStepSize};
/// let rule = SpeedyQLearning::builder().build(&QTable::new(3, 2, 0.0)?)?;
/// assert_eq!(rule.step_size(), SpeedyStepSize::Visits);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SpeedyQLearningBuilder {
    step_size: SpeedyStepSize,
    previous: SpeedyPrevious,
}

impl SpeedyQLearningBuilder {
    /// Where the step size comes from (default: [`SpeedyStepSize::Visits`], the paper's).
    pub fn step_size(mut self, step_size: SpeedyStepSize) -> Self {
        self.step_size = step_size;
        self
    }

    /// Which table is the previous iterate (default: [`SpeedyPrevious::PerEntry`]).
    pub fn previous(mut self, previous: SpeedyPrevious) -> Self {
        self.previous = previous;
        self
    }

    /// The rule for an agent learning into `table` (its shape sets the counts', its values the
    /// first previous iterate).
    ///
    /// # Errors
    ///
    /// [`Error::TooManyStates`] when the counts or the previous values do not fit in memory.
    pub fn build(self, table: &QTable) -> Result<SpeedyQLearning> {
        let before = match self.previous {
            SpeedyPrevious::PerEntry => {
                let mut v = Vec::new();
                v.try_reserve_exact(table.values().len())
                    .map_err(|_| Error::TooManyStates)?;
                v.extend_from_slice(table.values());
                v
            }
            SpeedyPrevious::LastStep => Vec::new(),
        };
        Ok(SpeedyQLearning {
            step_size: self.step_size,
            previous_kind: self.previous,
            n_actions: table.n_actions(),
            initial: table.initial(),
            before,
            updates: somrl_traits::__private::try_filled(table.values().len(), 0)
                .ok_or(Error::TooManyStates)?,
            previous: None,
        })
    }
}

impl SpeedyQLearning {
    /// The builder.
    pub fn builder() -> SpeedyQLearningBuilder {
        SpeedyQLearningBuilder::default()
    }

    /// Where the step size comes from.
    pub fn step_size(&self) -> SpeedyStepSize {
        self.step_size
    }

    /// Which table is the previous iterate.
    pub fn previous(&self) -> SpeedyPrevious {
        self.previous_kind
    }

    /// The largest value of row `s2` of the previous iterate, given the row of the table now.
    fn previous_max(&self, s2: usize, row: &[f64], now: f64) -> f64 {
        let n = self.n_actions;
        match self.previous_kind {
            // An entry not yet updated has had no other value than the table's own: its
            // previous iterate is that value, whatever table the rule was built from.
            SpeedyPrevious::PerEntry => {
                let range = s2 * n..(s2 + 1) * n;
                self.before[range.clone()]
                    .iter()
                    .zip(&self.updates[range])
                    .zip(row)
                    .map(|((b, k), now)| if *k == 0 { *now } else { *b })
                    .fold(f64::NEG_INFINITY, |m, x| if x > m { x } else { m })
            }
            // The previous update changed an entry of this row: the max of the row with that
            // entry's old value put back.
            SpeedyPrevious::LastStep => match self.previous {
                Some((j, old)) if j / n == s2 => max_of_with(row, j % n, old),
                _ => now,
            },
        }
    }

    /// k(s, a), the updates of (s, a) so far, or `None` beyond the rule's states and actions.
    pub fn updates(&self, s: usize, a: usize) -> Option<u64> {
        if a >= self.n_actions {
            return None;
        }
        self.updates
            .get(s.checked_mul(self.n_actions)?.checked_add(a)?)
            .copied()
    }
}

impl UpdateRule for SpeedyQLearning {
    fn check_shape(&self, q: &QTable) -> Result<()> {
        let before_ok = match self.previous_kind {
            SpeedyPrevious::PerEntry => self.before.len() == q.values().len(),
            SpeedyPrevious::LastStep => true,
        };
        if self.n_actions != q.n_actions() || self.updates.len() != q.values().len() || !before_ok {
            return Err(Error::ShapeMismatch(
                "speedy Q-learning's counts have a different shape from the agent's table",
            ));
        }
        Ok(())
    }

    fn ensure_states(&mut self, n_states: usize) -> Result<()> {
        let len = pairs(n_states, self.n_actions)?;
        if len > self.updates.len() {
            let per_entry = self.previous_kind == SpeedyPrevious::PerEntry;
            // Both reserved before either grows: a failure leaves them as they were.
            reserve_to(&mut self.updates, len)?;
            if per_entry {
                reserve_to(&mut self.before, len)?;
                self.before.resize(len, self.initial);
            }
            self.updates.resize(len, 0);
        }
        Ok(())
    }

    /// # Errors
    ///
    /// Besides [`UpdateRule::update_checked`]'s: [`Error::ShapeMismatch`] when the counts'
    /// shape is not the agent table's. With [`SpeedyStepSize::Visits`] the `alpha` given is not
    /// used. Costs O(actions).
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        _step: u64,
        _rng: &mut R,
    ) -> Result<f64> {
        self.check_shape(q)?;
        let i = t.state.index() * self.n_actions + t.action.index();
        let (target_now, target_before) = if t.terminated {
            (t.reward, t.reward)
        } else {
            let s2 = t.next_state.index();
            let row = q.row_unchecked(s2);
            let now = max_of(row);
            let before = self.previous_max(s2, row, now);
            (t.reward + gamma * now, t.reward + gamma * before)
        };
        let alpha = match self.step_size {
            // k + 1 >= 1 in f64: rounding above 2^53 only shortens a step already below 1e-16.
            SpeedyStepSize::Visits => 1.0 / (self.updates[i] as f64 + 1.0),
            SpeedyStepSize::Agent => alpha,
        };
        let e = q.row_unchecked(t.state.index())[t.action.index()];
        let td = target_now - e;
        let new = e + alpha * (target_before - e) + (1.0 - alpha) * (target_now - target_before);
        // The difference of the two targets can overflow where each is finite.
        check_update(target_now, td, new)?;
        check_update(target_before, target_before - e, new)?;
        *q.entry_mut(t.state.index(), t.action.index()) = new;
        match self.previous_kind {
            SpeedyPrevious::PerEntry => self.before[i] = e,
            SpeedyPrevious::LastStep => self.previous = Some((i, e)),
        }
        self.updates[i] = self.updates[i].saturating_add(1);
        Ok(td)
    }
}

/// The largest value of `row` with entry `j` taken as `v`.
pub(crate) fn max_of_with(row: &[f64], j: usize, v: f64) -> f64 {
    row.iter()
        .enumerate()
        .map(|(b, x)| if b == j { v } else { *x })
        .fold(f64::NEG_INFINITY, |m, x| if x > m { x } else { m })
}

#[cfg(feature = "serde")]
mod previous_serde {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Previous {
        index: usize,
        #[serde(with = "somrl_traits::serde_float::value")]
        value: f64,
    }

    pub(super) fn serialize<S: Serializer>(
        v: &Option<(usize, f64)>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        v.map(|(index, value)| Previous { index, value })
            .serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<(usize, f64)>, D::Error> {
        Ok(Option::<Previous>::deserialize(d)?.map(|p| (p.index, p.value)))
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedyRaw {
    step_size: SpeedyStepSize,
    previous_kind: SpeedyPrevious,
    n_actions: usize,
    #[serde(with = "somrl_traits::serde_float::value")]
    initial: f64,
    #[serde(with = "somrl_traits::serde_float::vec")]
    before: Vec<f64>,
    updates: Vec<u64>,
    #[serde(with = "previous_serde")]
    previous: Option<(usize, f64)>,
}

#[cfg(feature = "serde")]
impl TryFrom<SpeedyRaw> for SpeedyQLearning {
    type Error = Error;
    /// The counts must form whole rows, the previous entry lie among them with a finite value.
    fn try_from(raw: SpeedyRaw) -> Result<Self> {
        crate::table::check_n_actions(raw.n_actions)?;
        if !raw.updates.len().is_multiple_of(raw.n_actions) {
            return Err(Error::ShapeMismatch(
                "speedy Q-learning's counts are not a whole number of rows",
            ));
        }
        somrl_traits::param::finite_value("initial", raw.initial)?;
        somrl_traits::param::all_finite("previous values", &raw.before)?;
        let before_ok = match raw.previous_kind {
            SpeedyPrevious::PerEntry => raw.before.len() == raw.updates.len(),
            SpeedyPrevious::LastStep => raw.before.is_empty(),
        };
        if !before_ok {
            return Err(Error::ShapeMismatch(
                "speedy Q-learning's previous values do not match its counts",
            ));
        }
        if let Some((index, value)) = raw.previous {
            somrl_traits::param::finite_value("previous value", value)?;
            if index >= raw.updates.len() {
                return Err(Error::ShapeMismatch(
                    "speedy Q-learning's previous entry lies beyond its counts",
                ));
            }
        }
        Ok(Self {
            step_size: raw.step_size,
            previous_kind: raw.previous_kind,
            n_actions: raw.n_actions,
            initial: raw.initial,
            before: raw.before,
            updates: raw.updates,
            previous: raw.previous,
        })
    }
}
