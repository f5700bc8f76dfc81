//! The state-action map: what each action led to, from each state.

use crate::error::{Error, Result};
use crate::model::{Outcome, TransitionModel, check_pair, checked_pairs, pair_index};
use somrl_traits::param::finite_value;
use somrl_traits::{ActionId, StateId, Transition};

/// One observed successor of a (state, action): how often, with what rewards.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub struct Successor {
    /// The next state.
    pub next: StateId,
    /// Whether the transition ended the episode.
    pub terminal: bool,
    /// How many times it was seen.
    pub count: u64,
    /// The sum of its rewards (finite: a reward that would overflow it is refused).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    pub reward_sum: f64,
}

/// The VSAM paper's Visual State-Action Map over any quantizer's states: each state has a
/// sub-node per action linking to the states the action led to (with counts, so that
/// p_ij(a) = n(i, a, j) / n(i, a) is the maximum-likelihood estimate), the rewards observed, and the
/// per-state reward slot (the mean reward received on arriving in the state: the paper's -1 of a
/// state where the tactile sensor touches the wall).
///
/// States are "mapped" when they were visited (as a state or a next state), or when declared
/// with [`declare_mapped`](StateActionMap::declare_mapped) (the VSAM paper counts the SOM units
/// that win at least one image, 70 of them, as its states). Coverage is the number of
/// (mapped state, action) pairs seen over mapped states x actions: the paper's 317 of 420.
///
/// ```
/// use vsam::{StateActionMap, TransitionModel};
/// use somrl_traits::{ActionId, StateId, Transition};
/// let mut map = StateActionMap::new(4, 2)?;
/// let t = |s, a, r, s2| Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(s2), false);
/// map.record(&t(0, 1, 0.0, 2))?;
/// map.record(&t(0, 1, 0.0, 2))?;
/// map.record(&t(0, 1, -1.0, 3))?;
/// let p: Vec<f64> = map.outcomes(StateId::new(0), ActionId::new(1)).iter().map(|o| o.probability).collect();
/// assert_eq!(p, vec![2.0 / 3.0, 1.0 / 3.0]);
/// assert_eq!(map.mapped_states().len(), 3);           // 0, 2, 3
/// assert_eq!((map.pairs_seen(), map.pairs_possible()), (1, 6));
/// assert_eq!(map.reward_slot(StateId::new(3)), Some(-1.0));
/// assert!(map.record(&t(9, 0, 0.0, 0)).is_err());
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "MapParams"))]
pub struct StateActionMap {
    n_states: usize,
    n_actions: usize,
    successors: Vec<Vec<Successor>>,
    #[cfg_attr(feature = "serde", serde(skip))]
    outcomes: Vec<Vec<Outcome>>,
    visited: Vec<bool>,
    declared: Vec<bool>,
    #[cfg_attr(feature = "serde", serde(serialize_with = "serialize_arrivals"))]
    arrivals: Vec<(u64, f64)>,
    records: u64,
}

/// The arrivals as `[count, "sum"]` pairs, the sum an exact float string
/// (`somrl_traits::serde_float`).
#[cfg(feature = "serde")]
fn serialize_arrivals<S: serde::Serializer>(
    a: &[(u64, f64)],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use somrl_traits::serde_float::Exact;
    s.collect_seq(a.iter().map(|&(n, sum)| (n, Exact(sum))))
}

impl StateActionMap {
    /// An empty map of `n_states x n_actions` (both >= 1); it takes 48 bytes per pair and 18
    /// per state.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] when a size is 0, their product overflows `usize`, or the memory
    /// cannot be reserved.
    pub fn new(n_states: usize, n_actions: usize) -> Result<Self> {
        let n = checked_pairs(n_states, n_actions)?;
        let empty = || Error::EmptyModel {
            n_states,
            n_actions,
        };
        use somrl_traits::__private::try_filled;
        Ok(Self {
            n_states,
            n_actions,
            successors: try_filled(n, Vec::new()).ok_or_else(empty)?,
            outcomes: try_filled(n, Vec::new()).ok_or_else(empty)?,
            visited: try_filled(n_states, false).ok_or_else(empty)?,
            declared: try_filled(n_states, false).ok_or_else(empty)?,
            arrivals: try_filled(n_states, (0, 0.0)).ok_or_else(empty)?,
            records: 0,
        })
    }

    /// Records one transition (states and action in range, reward finite).
    ///
    /// Counts are exact `u64`s and rewards are summed per successor and per arrival slot; a
    /// transition that would overflow either is refused, so every probability and mean reward
    /// stays exact and finite.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for an index beyond the map,
    /// [`Error::NonFinite`] for a NaN or infinite reward, [`Error::CountOverflow`] after
    /// `u64::MAX` records, [`Error::RewardSumOverflow`] when the reward would make a sum
    /// infinite (rewards near `f64::MAX`). The map is then unchanged.
    pub fn record(&mut self, t: &Transition) -> Result<()> {
        check_pair(self, t.state, t.action)?;
        let next = t.next_state.index();
        if next >= self.n_states {
            return Err(Error::StateOutOfRange {
                state: next,
                n_states: self.n_states,
            });
        }
        let reward = finite_value("reward", t.reward)?;
        // Every pair's total and every arrival count is at most `records` (the loader checks
        // that they add up to it), so this one check keeps all the counts exact.
        let records = self.records.checked_add(1).ok_or(Error::CountOverflow {
            what: "number of records",
        })?;
        let pair = t.state.index() * self.n_actions + t.action.index();
        let overflow = |sum: f64| Error::RewardSumOverflow {
            state: t.state.index(),
            action: t.action.index(),
            next,
            sum,
            reward,
        };
        let found = self.successors[pair]
            .iter()
            .position(|s| s.next == t.next_state && s.terminal == t.terminated);
        // Check both sums before changing anything.
        if let Some(i) = found {
            let sum = self.successors[pair][i].reward_sum;
            if !(sum + reward).is_finite() {
                return Err(overflow(sum));
            }
        }
        let slot_sum = self.arrivals[next].1;
        if !(slot_sum + reward).is_finite() {
            return Err(overflow(slot_sum));
        }
        let succ = &mut self.successors[pair];
        match found {
            Some(i) => {
                succ[i].count += 1;
                succ[i].reward_sum += reward;
            }
            None => succ.push(Successor {
                next: t.next_state,
                terminal: t.terminated,
                count: 1,
                reward_sum: reward,
            }),
        }
        self.refresh(pair);
        self.visited[t.state.index()] = true;
        self.visited[next] = true;
        let slot = &mut self.arrivals[next];
        slot.0 += 1;
        slot.1 += reward;
        self.records = records;
        Ok(())
    }

    fn refresh(&mut self, pair: usize) {
        let succ = &self.successors[pair];
        let total: u64 = succ.iter().map(|s| s.count).sum();
        self.outcomes[pair] = succ
            .iter()
            .map(|s| {
                Outcome::new(
                    s.next,
                    s.count as f64 / total as f64,
                    s.reward_sum / s.count as f64,
                    s.terminal,
                )
            })
            .collect();
    }

    /// Declares `states` mapped (in range), whether or not they were visited.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a state beyond the map; no state is then declared.
    pub fn declare_mapped(&mut self, states: &[StateId]) -> Result<()> {
        for s in states {
            if s.index() >= self.n_states {
                return Err(Error::StateOutOfRange {
                    state: s.index(),
                    n_states: self.n_states,
                });
            }
        }
        for s in states {
            self.declared[s.index()] = true;
        }
        Ok(())
    }

    /// The number of transitions recorded.
    pub fn n_records(&self) -> u64 {
        self.records
    }

    /// The observed successors of (state, action) (empty beyond the map).
    pub fn successors(&self, state: StateId, action: ActionId) -> &[Successor] {
        pair_index(self.n_states, self.n_actions, state, action)
            .map_or(&[], |p| self.successors[p].as_slice())
    }

    /// How many times (state, action) was recorded (0 beyond the map).
    pub fn count(&self, state: StateId, action: ActionId) -> u64 {
        self.successors(state, action).iter().map(|s| s.count).sum()
    }

    /// The mean reward of (state, action), if it was recorded (`None` beyond the map).
    ///
    /// When the successors' sums are each finite but their total overflows (rewards near
    /// `f64::MAX`), the mean is taken as the count-weighted mean of the successors' means,
    /// kept within their range (where it lies exactly; rounding could step past it), so it
    /// stays finite.
    pub fn mean_reward(&self, state: StateId, action: ActionId) -> Option<f64> {
        let s = self.successors(state, action);
        if s.is_empty() {
            return None;
        }
        let n = self.count(state, action) as f64;
        let mean = s.iter().map(|x| x.reward_sum).sum::<f64>() / n;
        if mean.is_finite() {
            return Some(mean);
        }
        let means = s.iter().map(|x| x.reward_sum / x.count as f64);
        let lo = means.clone().fold(f64::INFINITY, f64::min);
        let hi = means.fold(f64::NEG_INFINITY, f64::max);
        let weighted: f64 = s
            .iter()
            .map(|x| (x.count as f64 / n) * (x.reward_sum / x.count as f64))
            .sum();
        Some(weighted.clamp(lo, hi))
    }

    /// The most frequent next state of (state, action) (ties: the lowest index; `None` when
    /// never recorded or beyond the map).
    pub fn most_frequent_next(&self, state: StateId, action: ActionId) -> Option<StateId> {
        let mut best: Option<(u64, StateId)> = None;
        for s in self.successors(state, action) {
            // Counts of one next state reached with and without termination add up.
            let n: u64 = self
                .successors(state, action)
                .iter()
                .filter(|x| x.next == s.next)
                .map(|x| x.count)
                .sum();
            if best.is_none_or(|(bn, bs)| n > bn || (n == bn && s.next < bs)) {
                best = Some((n, s.next));
            }
        }
        best.map(|b| b.1)
    }

    /// The state's reward slot: the mean reward received on arriving in it, if it was reached.
    pub fn reward_slot(&self, state: StateId) -> Option<f64> {
        let (n, sum) = *self.arrivals.get(state.index())?;
        (n > 0).then(|| sum / n as f64)
    }

    /// Whether `state` is mapped (visited or declared).
    pub fn is_mapped(&self, state: StateId) -> bool {
        state.index() < self.n_states
            && (self.visited[state.index()] || self.declared[state.index()])
    }

    /// The mapped states, in increasing order.
    pub fn mapped_states(&self) -> Vec<StateId> {
        (0..self.n_states)
            .map(StateId::new)
            .filter(|s| self.is_mapped(*s))
            .collect()
    }

    /// The number of (mapped state, action) pairs recorded at least once.
    pub fn pairs_seen(&self) -> usize {
        (0..self.n_states)
            .filter(|s| self.is_mapped(StateId::new(*s)))
            .map(|s| {
                (0..self.n_actions)
                    .filter(|a| !self.successors[s * self.n_actions + a].is_empty())
                    .count()
            })
            .sum()
    }

    /// Mapped states x actions.
    pub fn pairs_possible(&self) -> usize {
        self.mapped_states().len() * self.n_actions
    }

    /// pairs seen / pairs possible (0 for a map with nothing mapped).
    pub fn coverage(&self) -> f64 {
        let possible = self.pairs_possible();
        if possible == 0 {
            0.0
        } else {
            self.pairs_seen() as f64 / possible as f64
        }
    }
}

impl TransitionModel for StateActionMap {
    fn n_states(&self) -> usize {
        self.n_states
    }
    fn n_actions(&self) -> usize {
        self.n_actions
    }
    fn outcomes(&self, state: StateId, action: ActionId) -> &[Outcome] {
        pair_index(self.n_states, self.n_actions, state, action)
            .map_or(&[], |p| self.outcomes[p].as_slice())
    }
    fn reward_slot(&self, state: StateId) -> Option<f64> {
        StateActionMap::reward_slot(self, state)
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct MapParams {
    n_states: usize,
    n_actions: usize,
    successors: Vec<Vec<Successor>>,
    visited: Vec<bool>,
    declared: Vec<bool>,
    arrivals: Vec<(u64, somrl_traits::serde_float::Exact<f64>)>,
    records: u64,
}

#[cfg(feature = "serde")]
impl TryFrom<MapParams> for StateActionMap {
    type Error = Error;
    /// Checks the declared sizes against the lengths of the lists the file holds before
    /// allocating anything (so a small file never costs more than a small multiple of its own
    /// size), then that the parts agree: successors in range, seen at least once, unique per
    /// pair, with finite sums; counts adding up to `records` without overflow; arrival counts
    /// equal to the counts of the transitions into each state; `visited` equal to the states
    /// that occur in a transition.
    fn try_from(p: MapParams) -> Result<Self> {
        let (ns, na) = (p.n_states, p.n_actions);
        let n = checked_pairs(ns, na)?;
        let per_pair = || format!("one list per (state, action): {ns} x {na} = {n}");
        check_length("`successors`", p.successors.len(), n, per_pair)?;
        let per_state = || format!("one entry per state: n_states = {ns}");
        check_length("`visited`", p.visited.len(), ns, per_state)?;
        check_length("`declared`", p.declared.len(), ns, per_state)?;
        check_length("`arrivals`", p.arrivals.len(), ns, per_state)?;
        // From here every allocation is at most a few times the lists read.
        let mut into = vec![0u64; ns];
        let mut visited = vec![false; ns];
        let mut total: u64 = 0;
        let mut keys = Vec::new();
        for (i, succ) in p.successors.iter().enumerate() {
            if !succ.is_empty() {
                visited[i / na] = true;
            }
            keys.clear();
            for s in succ {
                let next = s.next.index();
                if next >= ns {
                    return Err(Error::StateOutOfRange {
                        state: next,
                        n_states: ns,
                    });
                }
                if s.count == 0 {
                    return Err(Error::Inconsistent {
                        what: "count of a successor",
                        found: "0".into(),
                        expected: "a successor seen at least once".into(),
                    });
                }
                finite_value("reward sum of a successor", s.reward_sum)?;
                total = total
                    .checked_add(s.count)
                    .ok_or_else(|| Error::Inconsistent {
                        what: "sum of the successors' counts",
                        found: "more than u64::MAX".into(),
                        expected: format!("`records` = {}", p.records),
                    })?;
                // Cannot overflow: each arrival count is at most `total`.
                into[next] += s.count;
                visited[next] = true;
                keys.push((next, s.terminal));
            }
            keys.sort_unstable();
            if keys.windows(2).any(|w| w[0] == w[1]) {
                return Err(Error::Inconsistent {
                    what: "successors of a (state, action)",
                    found: format!("a next state listed twice for pair {i}"),
                    expected: "each (next state, terminal) once per pair".into(),
                });
            }
        }
        if total != p.records {
            return Err(Error::Inconsistent {
                what: "`records`",
                found: p.records.to_string(),
                expected: format!("the sum of the successors' counts, {total}"),
            });
        }
        for (j, ((count, somrl_traits::serde_float::Exact(sum)), expected)) in
            p.arrivals.iter().zip(&into).enumerate()
        {
            finite_value("reward sum of an arrival slot", *sum)?;
            if count != expected || (*count == 0 && *sum != 0.0) {
                return Err(Error::Inconsistent {
                    what: "arrival slot",
                    found: format!("state {j}: ({count}, {sum})"),
                    expected: format!(
                        "the count of transitions into state {j}, {expected}, and a sum of 0 with a count of 0"
                    ),
                });
            }
        }
        if let Some(j) = (0..ns).find(|j| p.visited[*j] != visited[*j]) {
            return Err(Error::Inconsistent {
                what: "`visited`",
                found: format!("state {j}: {}", p.visited[j]),
                expected: format!(
                    "{} (whether the state occurs in a recorded transition)",
                    visited[j]
                ),
            });
        }
        let mut m = StateActionMap {
            n_states: ns,
            n_actions: na,
            outcomes: vec![Vec::new(); n],
            successors: p.successors,
            visited,
            declared: p.declared,
            arrivals: p.arrivals.into_iter().map(|(n, s)| (n, s.0)).collect(),
            records: p.records,
        };
        for i in 0..n {
            if !m.successors[i].is_empty() {
                m.refresh(i);
            }
        }
        Ok(m)
    }
}

/// The length of a list read from a file against the length its declared sizes give.
#[cfg(feature = "serde")]
pub(crate) fn check_length(
    what: &'static str,
    found: usize,
    expected: usize,
    explain: impl FnOnce() -> String,
) -> Result<()> {
    if found == expected {
        Ok(())
    } else {
        Err(Error::Inconsistent {
            what,
            found: format!("{found} entries"),
            expected: explain(),
        })
    }
}
