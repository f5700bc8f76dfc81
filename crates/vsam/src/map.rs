//! The state-action map: what each action led to, from each state.

use crate::error::{Error, Result, finite};
use crate::model::{Outcome, TransitionModel, check_pair};
use somrl_traits::{ActionId, StateId, Transition};

/// One observed successor of a (state, action): how often, with what rewards.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Successor {
    /// The next state.
    pub next: StateId,
    /// Whether the transition ended the episode.
    pub terminal: bool,
    /// How many times it was seen.
    pub count: u64,
    /// The sum of its rewards.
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
    arrivals: Vec<(u64, f64)>,
    records: u64,
}

impl StateActionMap {
    /// An empty map of `n_states x n_actions` (both >= 1).
    pub fn new(n_states: usize, n_actions: usize) -> Result<Self> {
        let n = n_states
            .checked_mul(n_actions)
            .filter(|n| *n > 0)
            .ok_or(Error::EmptyModel {
                n_states,
                n_actions,
            })?;
        let empty = || Error::EmptyModel {
            n_states,
            n_actions,
        };
        use somrl_traits::memory::try_filled;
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
    pub fn record(&mut self, t: &Transition) -> Result<()> {
        check_pair(self, t.state, t.action)?;
        if t.next_state.index() >= self.n_states {
            return Err(Error::StateOutOfRange {
                state: t.next_state.index(),
                n_states: self.n_states,
            });
        }
        let reward = finite("reward", t.reward)?;
        let pair = t.state.index() * self.n_actions + t.action.index();
        let succ = &mut self.successors[pair];
        match succ
            .iter_mut()
            .find(|s| s.next == t.next_state && s.terminal == t.terminated)
        {
            Some(s) => {
                s.count += 1;
                s.reward_sum += reward;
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
        self.visited[t.next_state.index()] = true;
        let slot = &mut self.arrivals[t.next_state.index()];
        slot.0 += 1;
        slot.1 += reward;
        self.records += 1;
        Ok(())
    }

    fn refresh(&mut self, pair: usize) {
        let succ = &self.successors[pair];
        let total: u64 = succ.iter().map(|s| s.count).sum();
        self.outcomes[pair] = succ
            .iter()
            .map(|s| Outcome {
                next: s.next,
                probability: s.count as f64 / total as f64,
                reward: s.reward_sum / s.count as f64,
                terminal: s.terminal,
            })
            .collect();
    }

    /// Declares `states` mapped (in range), whether or not they were visited.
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
        if state.index() >= self.n_states || action.index() >= self.n_actions {
            return &[];
        }
        &self.successors[state.index() * self.n_actions + action.index()]
    }

    /// How many times (state, action) was recorded.
    pub fn count(&self, state: StateId, action: ActionId) -> u64 {
        self.successors(state, action).iter().map(|s| s.count).sum()
    }

    /// The mean reward of (state, action), if it was recorded.
    pub fn mean_reward(&self, state: StateId, action: ActionId) -> Option<f64> {
        let s = self.successors(state, action);
        let n: u64 = s.iter().map(|x| x.count).sum();
        (n > 0).then(|| s.iter().map(|x| x.reward_sum).sum::<f64>() / n as f64)
    }

    /// The most frequent next state of (state, action) (ties: the lowest index).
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
        &self.outcomes[state.index() * self.n_actions + action.index()]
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
    arrivals: Vec<(u64, f64)>,
    records: u64,
}

#[cfg(feature = "serde")]
impl TryFrom<MapParams> for StateActionMap {
    type Error = Error;
    fn try_from(p: MapParams) -> Result<Self> {
        let mut m = StateActionMap::new(p.n_states, p.n_actions)?;
        let bad = |what: &'static str, n: usize| Error::InvalidParameter {
            name: what,
            value: n as f64,
            expected: "one entry per state (or per state and action) of the map",
        };
        if p.successors.len() != m.successors.len() {
            return Err(bad("successors", p.successors.len()));
        }
        if p.visited.len() != p.n_states || p.declared.len() != p.n_states {
            return Err(bad("visited", p.visited.len()));
        }
        if p.arrivals.len() != p.n_states {
            return Err(bad("arrivals", p.arrivals.len()));
        }
        let mut total = 0;
        for (i, succ) in p.successors.iter().enumerate() {
            for s in succ {
                if s.next.index() >= p.n_states {
                    return Err(Error::StateOutOfRange {
                        state: s.next.index(),
                        n_states: p.n_states,
                    });
                }
                if s.count == 0 {
                    return Err(Error::InvalidParameter {
                        name: "count",
                        value: 0.0,
                        expected: "a successor seen at least once",
                    });
                }
                finite("reward", s.reward_sum)?;
                total += s.count;
            }
            m.successors[i] = succ.clone();
            m.refresh(i);
        }
        for (_, sum) in &p.arrivals {
            finite("reward", *sum)?;
        }
        if total != p.records {
            return Err(Error::InvalidParameter {
                name: "records",
                value: p.records as f64,
                expected: "the sum of the successors' counts",
            });
        }
        m.visited = p.visited;
        m.declared = p.declared;
        m.arrivals = p.arrivals;
        m.records = p.records;
        Ok(m)
    }
}
