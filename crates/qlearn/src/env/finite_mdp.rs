use crate::error::{Error, Result};
use crate::table::check_n_actions;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, Outcome, StateId, Step, param};

/// A Markov decision process given by its model: for each (state, action) the list of
/// [`Outcome`]s (next state, probability, reward, terminal), and a start distribution, as
/// mushroom-rl's `FiniteMDP` (P, R, mu) and Gymnasium's toy-text worlds (`env.P`,
/// `initial_state_distrib`) hold them.
///
/// Built with [`FiniteMdp::builder`], outcome by outcome or from mushroom-rl's dense arrays
/// ([`FiniteMdpBuilder::dense`]); the model is checked once, at `build()`:
///
/// - every probability finite and in [0, 1], every reward finite, every index in range;
/// - the probabilities of each (state, action) sum to 1 within [`FiniteMdp::TOLERANCE`];
/// - each state has outcomes for every action or for none: a state with none is *absorbing*
///   (mushroom-rl's convention: its rows of P are all zero), and only a terminal outcome may
///   lead into it;
/// - the start distribution sums to 1 within the same tolerance and puts no mass on an
///   absorbing state (unless given, it is uniform over the states that are not absorbing:
///   mushroom-rl draws uniformly over all states, which would start an episode where no
///   action can be taken).
///
/// An outcome list may name the same next state twice (Gymnasium's slippery FrozenLake does at
/// its edges): the outcomes are kept as given, in the order given, so that [`outcomes`] is
/// Gymnasium's `P[s][a]` entry for entry.
///
/// Sampling follows Gymnasium's `categorical_sample`: one `rng.random::<f64>()` draw `u` per
/// reset and per step, and the first outcome whose running sum of probabilities exceeds `u`
/// (the last outcome of positive probability if rounding leaves none). The same seed gives the
/// same episode, bit for bit; the draws are not numpy's, so the episodes are not Gymnasium's.
/// A step costs O(outcomes of the pair), a reset O(n_states).
///
/// With the feature `serde` the model is saved (not its current state: a loaded model needs a
/// reset) and a loaded one passes the builder's checks.
///
/// [`outcomes`]: FiniteMdp::outcomes
///
/// # Example
///
/// Two states; in state 0, action 1 reaches the terminal state 1 with probability 0.8.
///
/// ```
/// use qlearn::FiniteMdp;
/// use somrl_traits::{ActionId, Environment, Outcome, StateId};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// let (s0, s1) = (StateId::new(0), StateId::new(1));
/// let mut mdp = FiniteMdp::builder()
///     .n_states(2)
///     .n_actions(2)
///     .outcome(s0, ActionId::new(0), Outcome::new(s0, 1.0, 0.0, false))
///     .outcome(s0, ActionId::new(1), Outcome::new(s1, 0.8, 1.0, true))
///     .outcome(s0, ActionId::new(1), Outcome::new(s0, 0.2, 0.0, false))
///     .build()?; // state 1 has no outcomes: absorbing
/// assert_eq!(mdp.start_distribution(), [1.0, 0.0]);
/// assert!(mdp.is_absorbing(s1));
///
/// let mut rng = StdRng::seed_from_u64(3);
/// assert_eq!(mdp.reset(&mut rng)?, s0);
/// let mut steps = 1;
/// while !mdp.step(ActionId::new(1), &mut rng)?.terminated {
///     steps += 1;
/// }
/// assert!(steps >= 1);
///
/// // Probabilities that do not sum to 1 are refused.
/// let bad = FiniteMdp::builder().n_states(1).n_actions(1)
///     .outcome(s0, ActionId::new(0), Outcome::new(s0, 0.9, 0.0, false))
///     .build();
/// assert!(matches!(bad, Err(qlearn::Error::InvalidModel { .. })));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "FiniteMdpParams", into = "FiniteMdpParams")
)]
pub struct FiniteMdp {
    n_states: usize,
    n_actions: usize,
    /// The outcomes of pair `i = s * n_actions + a` are `outcomes[bounds[i]..bounds[i + 1]]`.
    bounds: Vec<usize>,
    outcomes: Vec<Outcome>,
    start: Vec<f64>,
    /// The current state; `None` before `reset` and after entering an absorbing state.
    state: Option<usize>,
}

impl FiniteMdp {
    /// How far from 1 the probabilities of a pair, and of the start distribution, may sum:
    /// 1e-9, absolute: a list of rounded probabilities (thirds, tenths) passes, a list missing
    /// an outcome does not.
    pub const TOLERANCE: f64 = 1e-9;

    /// A builder: the number of states and of actions are required, then outcomes or dense
    /// arrays, and optionally the start distribution.
    ///
    /// ```
    /// use qlearn::FiniteMdp;
    /// use somrl_traits::{ActionId, Outcome, StateId};
    /// let s = StateId::new(0);
    /// let mdp = FiniteMdp::builder().n_states(1).n_actions(1)
    ///     .outcome(s, ActionId::new(0), Outcome::new(s, 1.0, -1.0, false))
    ///     .build()?;
    /// assert_eq!(mdp.outcomes(s, ActionId::new(0))?[0].reward, -1.0);
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    pub fn builder() -> FiniteMdpBuilder {
        FiniteMdpBuilder::default()
    }

    /// A model from per-pair outcome lists (pair `s * n_actions + a`) and a start distribution
    /// that the caller has already made valid (this crate's own worlds, whose validity the
    /// tests check through [`FiniteMdp::check`]).
    pub(crate) fn from_valid_parts(
        n_states: usize,
        n_actions: usize,
        pairs: Vec<Vec<Outcome>>,
        start: Vec<f64>,
    ) -> Self {
        let mut bounds = Vec::with_capacity(pairs.len() + 1);
        bounds.push(0);
        let mut outcomes = Vec::with_capacity(pairs.iter().map(Vec::len).sum());
        for list in pairs {
            outcomes.extend(list);
            bounds.push(outcomes.len());
        }
        Self {
            n_states,
            n_actions,
            bounds,
            outcomes,
            start,
            state: None,
        }
    }

    /// Checks everything [`FiniteMdp`]'s documentation lists (the outcomes' own values were
    /// checked as they were gathered).
    fn check(&self) -> Result<()> {
        let model = |state: usize, action: Option<usize>, problem, value: f64| {
            Err(Error::InvalidModel {
                state,
                action,
                problem,
                value,
            })
        };
        for s in 0..self.n_states {
            let with = (0..self.n_actions)
                .filter(|a| !self.pair(s, *a).is_empty())
                .count();
            if with != 0 && with != self.n_actions {
                let a = (0..self.n_actions).find(|a| self.pair(s, *a).is_empty());
                return model(
                    s,
                    a,
                    "an action without outcomes in a state whose other actions have some \
                     (expected outcomes for every action or for none)",
                    0.0,
                );
            }
            for a in 0..self.n_actions {
                let list = self.pair(s, a);
                if list.is_empty() {
                    continue;
                }
                let sum: f64 = list.iter().map(|o| o.probability).sum();
                if (sum - 1.0).abs() > Self::TOLERANCE {
                    return model(
                        s,
                        Some(a),
                        "the outcomes' probabilities sum to a value other than 1 \
                         (expected 1 within 1e-9)",
                        sum,
                    );
                }
                if let Some(o) = list
                    .iter()
                    .find(|o| !o.terminal && self.is_absorbing(o.next))
                {
                    return model(
                        s,
                        Some(a),
                        "a non-terminal outcome leads into an absorbing state \
                         (expected terminal = true)",
                        o.next.index() as f64,
                    );
                }
            }
        }
        let sum: f64 = self.start.iter().sum();
        if (sum - 1.0).abs() > Self::TOLERANCE {
            return model(
                0,
                None,
                "the start distribution sums to a value other than 1 (expected 1 within 1e-9)",
                sum,
            );
        }
        if let Some(s) =
            (0..self.n_states).find(|s| self.start[*s] > 0.0 && self.is_absorbing(StateId::new(*s)))
        {
            return model(
                s,
                None,
                "the start distribution gives an absorbing state a probability (expected 0)",
                self.start[s],
            );
        }
        Ok(())
    }

    fn pair(&self, s: usize, a: usize) -> &[Outcome] {
        let i = s * self.n_actions + a;
        &self.outcomes[self.bounds[i]..self.bounds[i + 1]]
    }

    /// The number of states.
    ///
    /// ```
    /// assert_eq!(qlearn::FrozenLake::eight_by_eight(true).model().n_states(), 64);
    /// ```
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// The outcomes of action `a` in state `s`, in the order given (empty for an absorbing
    /// state).
    ///
    /// ```
    /// use somrl_traits::{ActionId, StateId};
    /// let lake = qlearn::FrozenLake::four_by_four(false);
    /// let o = lake.model().outcomes(StateId::new(14), ActionId::new(2))?; // right, into G
    /// assert_eq!((o[0].next, o[0].reward, o[0].terminal), (StateId::new(15), 1.0, true));
    /// # Ok::<(), qlearn::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for a state or an action beyond
    /// the model.
    pub fn outcomes(&self, s: StateId, a: ActionId) -> Result<&[Outcome]> {
        self.check_state(s.index())?;
        self.check_action(a.index())?;
        Ok(self.pair(s.index(), a.index()))
    }

    /// The start distribution, one probability per state.
    ///
    /// ```
    /// let taxi = qlearn::Taxi::new();
    /// let starts = taxi.model().start_distribution().iter().filter(|p| **p > 0.0).count();
    /// assert_eq!(starts, 300);
    /// ```
    pub fn start_distribution(&self) -> &[f64] {
        &self.start
    }

    /// Whether state `s` has no outcomes (false for a state beyond the model).
    ///
    /// ```
    /// use somrl_traits::StateId;
    /// // Gymnasium's holes are not absorbing: every action loops there, terminated.
    /// assert!(!qlearn::FrozenLake::four_by_four(true).model().is_absorbing(StateId::new(5)));
    /// ```
    pub fn is_absorbing(&self, s: StateId) -> bool {
        s.index() < self.n_states
            && self.bounds[s.index() * self.n_actions]
                == self.bounds[(s.index() + 1) * self.n_actions]
    }

    /// The current state: `None` before [`reset`](Environment::reset) and after an episode
    /// ended in an absorbing state.
    ///
    /// ```
    /// let lake = qlearn::FrozenLake::four_by_four(true);
    /// assert_eq!(lake.model().state(), None);
    /// ```
    pub fn state(&self) -> Option<StateId> {
        self.state.map(StateId::new)
    }

    fn check_state(&self, s: usize) -> Result<()> {
        if s < self.n_states {
            Ok(())
        } else {
            Err(Error::StateOutOfRange {
                state: s,
                n_states: self.n_states,
            })
        }
    }

    fn check_action(&self, a: usize) -> Result<()> {
        if a < self.n_actions {
            Ok(())
        } else {
            Err(Error::ActionOutOfRange {
                action: a,
                n_actions: self.n_actions,
            })
        }
    }
}

/// Gymnasium's `categorical_sample`: the first index whose running sum exceeds `u`, or the last
/// index of positive weight when rounding leaves the sum at or below `u` (numpy would answer 0).
fn categorical(weights: impl Iterator<Item = f64>, u: f64) -> Option<usize> {
    let mut sum = 0.0;
    let mut last = None;
    for (i, w) in weights.enumerate() {
        sum += w;
        if w > 0.0 {
            last = Some(i);
        }
        if sum > u {
            return Some(i);
        }
    }
    last
}

impl Environment for FiniteMdp {
    type Observation = StateId;
    type Error = Error;

    fn n_actions(&self) -> usize {
        self.n_actions
    }

    /// Draws the first state from the start distribution (one `f64` draw).
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<StateId> {
        let u: f64 = rng.random();
        // The distribution was checked to sum to 1, so it has a state of positive weight.
        let s = categorical(self.start.iter().copied(), u).unwrap_or(0);
        self.state = Some(s);
        Ok(StateId::new(s))
    }

    /// Draws the outcome of `a` (one `f64` draw).
    fn step<R: Rng + ?Sized>(&mut self, a: ActionId, rng: &mut R) -> Result<Step<StateId>> {
        let s = self.state.ok_or(Error::NotReset)?;
        self.check_action(a.index())?;
        let list = self.pair(s, a.index());
        let u: f64 = rng.random();
        let o = categorical(list.iter().map(|o| o.probability), u)
            .and_then(|i| list.get(i))
            .copied()
            .ok_or(Error::NotReset)?;
        let next = o.next.index();
        self.state = (!self.is_absorbing(o.next)).then_some(next);
        Ok(Step::new(o.next, o.reward, o.terminal, false))
    }
}

/// `impl Environment for $world` through its field `mdp: FiniteMdp`: a world that is its model
/// (FrozenLake, Taxi) and nothing more.
macro_rules! environment_through_model {
    ($world:ty) => {
        impl somrl_traits::Environment for $world {
            type Observation = somrl_traits::StateId;
            type Error = crate::Error;

            fn n_actions(&self) -> usize {
                somrl_traits::Environment::n_actions(&self.mdp)
            }

            fn reset<R: rand::Rng + ?Sized>(
                &mut self,
                rng: &mut R,
            ) -> crate::Result<somrl_traits::StateId> {
                self.mdp.reset(rng)
            }

            fn step<R: rand::Rng + ?Sized>(
                &mut self,
                a: somrl_traits::ActionId,
                rng: &mut R,
            ) -> crate::Result<somrl_traits::Step<somrl_traits::StateId>> {
                self.mdp.step(a, rng)
            }
        }
    };
}
pub(crate) use environment_through_model;

/// The parts of a [`FiniteMdp`], checked at [`build`](FiniteMdpBuilder::build). Made by
/// [`FiniteMdp::builder`].
///
/// ```
/// use qlearn::FiniteMdp;
/// use somrl_traits::{ActionId, StateId};
/// // mushroom-rl's form: P and R of shape (states, actions, states), row-major. State 1's rows
/// // are zero: it is absorbing, and the outcomes into it are terminal.
/// let p = vec![0.5, 0.5, /* s0 a1 */ 1.0, 0.0, /* s1 */ 0.0, 0.0, 0.0, 0.0];
/// let r = vec![0.0, 1.0, /* s0 a1 */ 0.0, 0.0, /* s1 */ 0.0, 0.0, 0.0, 0.0];
/// let mdp = FiniteMdp::builder().n_states(2).n_actions(2).dense(p, r).build()?;
/// let o = mdp.outcomes(StateId::new(0), ActionId::new(0))?;
/// assert_eq!(o.len(), 2);
/// assert!(o[1].terminal && o[1].reward == 1.0);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
#[must_use = "a builder does nothing until `build()`"]
pub struct FiniteMdpBuilder {
    n_states: Option<usize>,
    n_actions: Option<usize>,
    outcomes: Vec<(StateId, ActionId, Outcome)>,
    dense: Option<(Vec<f64>, Vec<f64>)>,
    start: Option<Vec<f64>>,
}

impl FiniteMdpBuilder {
    /// The number of states, at least 1. Required.
    pub fn n_states(mut self, n_states: usize) -> Self {
        self.n_states = Some(n_states);
        self
    }

    /// The number of actions, at least 1 and at most [`QTable::MAX_ACTIONS`](crate::QTable::MAX_ACTIONS).
    /// Required.
    pub fn n_actions(mut self, n_actions: usize) -> Self {
        self.n_actions = Some(n_actions);
        self
    }

    /// One more outcome of action `a` in state `s`, after those given before.
    pub fn outcome(mut self, s: StateId, a: ActionId, outcome: Outcome) -> Self {
        self.outcomes.push((s, a, outcome));
        self
    }

    /// mushroom-rl's `FiniteMDP(p, rew)`: `p[(s * n_actions + a) * n_states + s']` is
    /// P(s' | s, a) and `r[..]` at the same index the reward; a state whose rows are all zero is
    /// absorbing and the outcomes into it are terminal. Only the entries of positive probability
    /// become outcomes. Instead of [`outcome`](Self::outcome), not with it.
    pub fn dense(mut self, p: Vec<f64>, r: Vec<f64>) -> Self {
        self.dense = Some((p, r));
        self
    }

    /// The start distribution, one probability per state (mushroom-rl's `mu`).
    pub fn start_distribution(mut self, start: Vec<f64>) -> Self {
        self.start = Some(start);
        self
    }

    /// The model.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] without [`n_states`](Self::n_states) or
    /// [`n_actions`](Self::n_actions); [`Error::InvalidParameter`] for 0 states, more than
    /// [`QTable::MAX_ACTIONS`](crate::QTable::MAX_ACTIONS) actions, or a probability outside
    /// [0, 1] (NaN included); [`Error::NoActions`] for 0 actions; [`Error::NonFinite`] for a NaN
    /// or infinite reward; [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`] for an
    /// outcome's index out of range; [`Error::ShapeMismatch`] for dense arrays not of length
    /// `n_states x n_actions x n_states`, for both dense arrays and outcomes, or for a start
    /// distribution not of length `n_states`; [`Error::TooManyStates`] when the model's size
    /// overflows `usize` or its `n_states x n_actions` lists cannot be allocated (building costs
    /// O(n_states x n_actions + outcomes)); [`Error::InvalidModel`] for anything else the model's documentation
    /// lists ([`FiniteMdp`]).
    pub fn build(self) -> Result<FiniteMdp> {
        let n_states = self
            .n_states
            .ok_or(Error::MissingPart { part: "n_states" })?;
        param::check(
            "n_states",
            n_states as f64,
            n_states >= 1,
            "at least 1 state",
        )?;
        let n_actions = check_n_actions(
            self.n_actions
                .ok_or(Error::MissingPart { part: "n_actions" })?,
        )?;
        let n_pairs = n_states
            .checked_mul(n_actions)
            .ok_or(Error::TooManyStates)?;
        let mut outcomes = self.outcomes;
        if let Some((p, r)) = self.dense {
            if !outcomes.is_empty() {
                return Err(Error::ShapeMismatch(
                    "give either dense P and R or outcomes, not both",
                ));
            }
            outcomes = dense_outcomes(n_states, n_actions, &p, &r)?;
        }
        let mut pairs: Vec<Vec<Outcome>> =
            somrl_traits::__private::try_filled(n_pairs, Vec::new()).ok_or(Error::TooManyStates)?;
        for (s, a, o) in outcomes {
            for state in [s.index(), o.next.index()] {
                if state >= n_states {
                    return Err(Error::StateOutOfRange { state, n_states });
                }
            }
            if a.index() >= n_actions {
                return Err(Error::ActionOutOfRange {
                    action: a.index(),
                    n_actions,
                });
            }
            param::probability("probability", o.probability)?;
            param::finite_value("reward", o.reward)?;
            pairs[s.index() * n_actions + a.index()].push(o);
        }
        let start = match self.start {
            Some(start) => {
                if start.len() != n_states {
                    return Err(Error::ShapeMismatch(
                        "the start distribution does not have one probability per state",
                    ));
                }
                for p in &start {
                    param::probability("start probability", *p)?;
                }
                start
            }
            None => {
                let live: Vec<bool> = (0..n_states)
                    .map(|s| {
                        pairs[s * n_actions..(s + 1) * n_actions]
                            .iter()
                            .any(|l| !l.is_empty())
                    })
                    .collect();
                let n_live = live.iter().filter(|l| **l).count();
                if n_live == 0 {
                    return Err(Error::InvalidModel {
                        state: 0,
                        action: None,
                        problem: "every state is absorbing (expected one with outcomes to start in)",
                        value: 0.0,
                    });
                }
                live.iter()
                    .map(|l| if *l { 1.0 / n_live as f64 } else { 0.0 })
                    .collect()
            }
        };
        let mdp = FiniteMdp::from_valid_parts(n_states, n_actions, pairs, start);
        mdp.check()?;
        Ok(mdp)
    }
}

/// The outcomes of mushroom-rl's dense P and R.
fn dense_outcomes(
    n_states: usize,
    n_actions: usize,
    p: &[f64],
    r: &[f64],
) -> Result<Vec<(StateId, ActionId, Outcome)>> {
    let len = n_states
        .checked_mul(n_actions)
        .and_then(|n| n.checked_mul(n_states))
        .ok_or(Error::TooManyStates)?;
    if p.len() != len || r.len() != len {
        return Err(Error::ShapeMismatch(
            "dense P and R must each have n_states x n_actions x n_states entries",
        ));
    }
    for v in p {
        param::probability("probability", *v)?;
    }
    // Every reward, also those of probability 0, which would otherwise be carried unread.
    param::all_finite("reward", r)?;
    let row = |s: usize| &p[s * n_actions * n_states..(s + 1) * n_actions * n_states];
    let absorbing: Vec<bool> = (0..n_states)
        .map(|s| row(s).iter().all(|v| *v == 0.0))
        .collect();
    let mut out = Vec::new();
    for (i, (pv, rv)) in p.iter().zip(r).enumerate() {
        if *pv > 0.0 {
            let next = i % n_states;
            let pair = i / n_states;
            out.push((
                StateId::new(pair / n_actions),
                ActionId::new(pair % n_actions),
                Outcome::new(StateId::new(next), *pv, *rv, absorbing[next]),
            ));
        }
    }
    Ok(out)
}

#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FiniteMdpParams {
    n_states: usize,
    n_actions: usize,
    /// One list per (state, action), state-major.
    outcomes: Vec<Vec<Outcome>>,
    #[serde(with = "somrl_traits::serde_float::vec")]
    start: Vec<f64>,
}

#[cfg(feature = "serde")]
impl From<FiniteMdp> for FiniteMdpParams {
    fn from(m: FiniteMdp) -> Self {
        let outcomes = (0..m.n_states * m.n_actions)
            .map(|i| m.outcomes[m.bounds[i]..m.bounds[i + 1]].to_vec())
            .collect();
        Self {
            n_states: m.n_states,
            n_actions: m.n_actions,
            outcomes,
            start: m.start,
        }
    }
}

/// A loaded model goes through the builder's checks; it has no current state (reset it).
#[cfg(feature = "serde")]
impl TryFrom<FiniteMdpParams> for FiniteMdp {
    type Error = Error;
    fn try_from(p: FiniteMdpParams) -> Result<Self> {
        let expected = p.n_states.checked_mul(p.n_actions);
        if expected != Some(p.outcomes.len()) {
            return Err(Error::ShapeMismatch(
                "a saved model needs one outcome list per (state, action)",
            ));
        }
        let mut b = FiniteMdp::builder()
            .n_states(p.n_states)
            .n_actions(p.n_actions)
            .start_distribution(p.start);
        for (i, list) in p.outcomes.into_iter().enumerate() {
            let (s, a) = (
                StateId::new(i / p.n_actions),
                ActionId::new(i % p.n_actions),
            );
            for o in list {
                b = b.outcome(s, a, o);
            }
        }
        b.build()
    }
}
