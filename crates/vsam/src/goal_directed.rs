//! Touzet's goal-directed learning: actions chosen to move the predicted input toward a goal,
//! without a reward.

use crate::MoveMap;
use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::param;
use somrl_traits::{
    ActionId, AdaptiveQuantizer, AnySchedule, InverseTime, Quantizer, Schedule, StateId,
};

/// Touzet's goal-directed agent (Touzet 2006; the NXT study's closing proposal): no reward, a
/// goal input instead. A first map (any [`AdaptiveQuantizer`] of input vectors: a SOM) turns
/// the input into a situation; a second map, the [`MoveMap`], learns from every step the input
/// that follows each action from each situation; the agent then takes the action whose
/// predicted input is nearest the goal.
///
/// Each [`step`](GoalDirected::step) on input `x`:
///
/// 1. adapts the first map to `x` (or only quantizes, with
///    [`adapt_situations(false)`](GoalDirectedBuilder::adapt_situations)): situation `s`;
/// 2. teaches the move map that the previous (situation, action) led to `x`;
/// 3. with probability epsilon(t) takes an action drawn uniformly (exploration); otherwise the
///    first action not yet tried from `s`, if any; otherwise the action `a` minimising the squared
///    Euclidean distance between the predicted input of (`s`, `a`) and the goal, ties going to
///    the lowest action index.
///
/// Chosen here, where the text is silent: the greedy choice looks one step ahead (the next
/// input, not a path through the situations); untried actions are tried first (Touzet's
/// robot explores before it exploits); the default epsilon(t) is the NXT study's
/// 0.25 / (1 + t/100) (its lr / 4), so that the agent explores as the study's Q-learners do.
///
/// ```
/// use somrl_traits::{ActionId, AdaptiveQuantizer, Constant, Quantizer, StateId};
/// use vsam::GoalDirected;
///
/// // Situations: ten cells of a corridor, read from a position in [0, 100).
/// struct Cells;
/// impl Quantizer<[f64]> for Cells {
///     type Error = std::convert::Infallible;
///     fn n_states(&self) -> usize { 10 }
///     fn quantize(&self, x: &[f64]) -> Result<StateId, Self::Error> {
///         Ok(StateId::new((x[0] / 10.0).clamp(0.0, 9.0) as usize))
///     }
/// }
/// impl AdaptiveQuantizer<[f64]> for Cells {
///     fn adapt(&mut self, x: &[f64], _: u64) -> Result<StateId, Self::Error> { self.quantize(x) }
/// }
///
/// // Goal: the corridor's far end. Action 0 steps left, 1 steps right.
/// let mut agent = GoalDirected::builder(vec![95.0], 2)
///     .adapt_situations(false)
///     .epsilon(Constant::new(0.0)?.into())
///     .build(Cells)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// # use rand::SeedableRng;
/// let mut pos = 45.0_f64;
/// for _ in 0..40 {
///     let a = agent.step(&[pos], &mut rng)?;
///     pos = (pos + if a == ActionId::new(1) { 10.0 } else { -10.0 }).clamp(5.0, 95.0);
/// }
/// assert!(pos >= 85.0); // it learned which way the goal lies
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct GoalDirected<Q> {
    situations: Q,
    moves: MoveMap,
    goal: Vec<f64>,
    epsilon: AnySchedule,
    adapt: bool,
    steps: u64,
    last: Option<(StateId, ActionId)>,
}

/// The parameters of [`GoalDirected`], checked by [`build`](GoalDirectedBuilder::build).
///
/// Defaults: epsilon(t) = 0.25 / (1 + t/100), the move map's rate floor 0.1, the first map
/// adapted at every step.
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct GoalDirectedBuilder {
    goal: Vec<f64>,
    n_actions: usize,
    epsilon: AnySchedule,
    min_rate: f64,
    adapt: bool,
}

impl GoalDirected<()> {
    /// The parameters for goal input `goal` and `n_actions` actions, the others at their
    /// defaults (see [`GoalDirectedBuilder`]).
    pub fn builder(goal: Vec<f64>, n_actions: usize) -> GoalDirectedBuilder {
        GoalDirectedBuilder {
            goal,
            n_actions,
            epsilon: InverseTime::new(0.25, 100.0)
                .map(AnySchedule::from)
                .unwrap_or_else(|_| unreachable!("0.25 and 100 are valid")),
            min_rate: 0.1,
            adapt: true,
        }
    }
}

impl GoalDirectedBuilder {
    /// The probability of a random action at step t (every value in [0, 1]).
    pub fn epsilon(mut self, epsilon: AnySchedule) -> Self {
        self.epsilon = epsilon;
        self
    }

    /// The move map's learning-rate floor (see [`MoveMap`]), in (0, 1].
    pub fn min_rate(mut self, min_rate: f64) -> Self {
        self.min_rate = min_rate;
        self
    }

    /// Whether each step adapts the first map (`true`, Touzet's online SOM) or only quantizes
    /// with it (`false`: a map trained beforehand, kept as it is).
    pub fn adapt_situations(mut self, adapt: bool) -> Self {
        self.adapt = adapt;
        self
    }

    /// The agent over the first map `situations`.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] for a goal with a NaN or infinite value, [`Error::InvalidParameter`]
    /// naming `goal` (empty), `epsilon` (a schedule whose value at step 0 is outside [0, 1]) or
    /// `min_rate`, and the errors of [`MoveMap::new`] (no states or actions).
    pub fn build<Q: Quantizer<[f64]>>(self, situations: Q) -> Result<GoalDirected<Q>> {
        param::nonzero("goal", self.goal.len())?;
        param::all_finite("goal", &self.goal)?;
        param::probability("epsilon", self.epsilon.value(0))?;
        Ok(GoalDirected {
            moves: MoveMap::new(
                situations.n_states(),
                self.n_actions,
                self.goal.len(),
                self.min_rate,
            )?,
            situations,
            goal: self.goal,
            epsilon: self.epsilon,
            adapt: self.adapt,
            steps: 0,
            last: None,
        })
    }
}

impl<Q> GoalDirected<Q> {
    /// The first map.
    pub fn situations(&self) -> &Q {
        &self.situations
    }

    /// The first map, to hand back or save.
    pub fn into_situations(self) -> Q {
        self.situations
    }

    /// The second map.
    pub fn moves(&self) -> &MoveMap {
        &self.moves
    }

    /// The goal input.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Forgets the previous (situation, action), so that the next step teaches the move map
    /// nothing: call it between episodes (a reset is no transition).
    pub fn end_episode(&mut self) {
        self.last = None;
    }

    /// The squared distance between the input predicted after `action` from `state` and the
    /// goal (`None` for a pair never seen; `inf` when the sum overflows).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] / [`Error::ActionOutOfRange`].
    pub fn predicted_distance(&self, state: StateId, action: ActionId) -> Result<Option<f64>> {
        Ok(self.moves.predict(state, action)?.map(|p| {
            p.iter()
                .zip(&self.goal)
                .map(|(a, b)| (a - b) * (a - b))
                .sum()
        }))
    }

    /// The action of step 3 of [`GoalDirected`] from `state`, drawing from `rng` for the
    /// exploration at the current step. Predictions whose squared distances both overflow are
    /// compared on the inputs scaled by 2^-600, so the nearer still wins.
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`]; [`Error::InvalidParameter`] naming `epsilon` if its value at
    /// this step is outside [0, 1].
    pub fn choose<R: Rng + ?Sized>(&self, state: StateId, rng: &mut R) -> Result<ActionId> {
        let n = self.moves.n_actions();
        let eps = param::probability("epsilon", self.epsilon.value(self.steps))?;
        let explore = rng.random::<f64>() < eps;
        if explore {
            return Ok(ActionId::new(rng.random_range(0..n)));
        }
        let mut best: Option<(usize, f64)> = None;
        for a in 0..n {
            match self.predicted_distance(state, ActionId::new(a))? {
                None => return Ok(ActionId::new(a)),
                Some(d) if best.is_none_or(|(b, bd)| d < bd || self.closer(state, a, b, d, bd)) => {
                    best = Some((a, d))
                }
                Some(_) => {}
            }
        }
        Ok(ActionId::new(best.map_or(0, |(a, _)| a)))
    }

    /// Whether action `a`'s prediction is nearer the goal than `b`'s when both squared
    /// distances overflowed (`d`, `bd` infinite): compared on the inputs scaled by 2^-600, exact
    /// (a power of 2) and unable to overflow, so that inputs near f64::MAX still choose the
    /// nearer prediction rather than the lowest action.
    fn closer(&self, state: StateId, a: usize, b: usize, d: f64, bd: f64) -> bool {
        if d != f64::INFINITY || bd != f64::INFINITY {
            return false;
        }
        let scaled = |a: usize| -> f64 {
            const S: f64 = 2.409919865102884e-181; // 2^-600
            let p = self.moves.predict(state, ActionId::new(a));
            p.ok().flatten().map_or(f64::INFINITY, |p| {
                p.iter()
                    .zip(&self.goal)
                    .map(|(x, g)| (x * S - g * S) * (x * S - g * S))
                    .sum()
            })
        };
        scaled(a) < scaled(b)
    }
}

impl<Q> GoalDirected<Q>
where
    Q: AdaptiveQuantizer<[f64]>,
    Q::Error: Send + Sync + 'static,
{
    /// One step on input `x` (see [`GoalDirected`]): learn, then the action to take.
    ///
    /// # Errors
    ///
    /// [`Error::Inconsistent`] for an `x` not of the goal's length, [`Error::NonFinite`] for a
    /// NaN or infinite value in it, [`Error::Encoder`] for the first map's error (or a state
    /// beyond its `n_states`), and the errors of [`choose`](GoalDirected::choose). The move map
    /// is unchanged on error.
    pub fn step<R: Rng + ?Sized>(&mut self, x: &[f64], rng: &mut R) -> Result<ActionId> {
        self.moves.check_input(x)?;
        let state = if self.adapt {
            self.situations.adapt(x, self.steps)
        } else {
            self.situations.quantize(x)
        }
        .map_err(|e| Error::Encoder(Box::new(e)))?;
        if state.index() >= self.moves.n_states() {
            return Err(Error::Encoder(
                format!(
                    "state {} of a quantizer of {} states",
                    state.index(),
                    self.moves.n_states()
                )
                .into(),
            ));
        }
        if let Some((s, a)) = self.last {
            self.moves.learn(s, a, x)?;
        }
        let action = self.choose(state, rng)?;
        self.last = Some((state, action));
        self.steps = self.steps.saturating_add(1);
        Ok(action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use somrl_traits::Constant;

    /// Ten cells of [0, 100).
    struct Cells;
    impl Quantizer<[f64]> for Cells {
        type Error = std::convert::Infallible;
        fn n_states(&self) -> usize {
            10
        }
        fn quantize(&self, x: &[f64]) -> std::result::Result<StateId, Self::Error> {
            Ok(StateId::new((x[0] / 10.0).clamp(0.0, 9.0) as usize))
        }
    }
    impl AdaptiveQuantizer<[f64]> for Cells {
        fn adapt(&mut self, x: &[f64], _: u64) -> std::result::Result<StateId, Self::Error> {
            self.quantize(x)
        }
    }

    /// A noisy corridor: action 0 left, 1 right, 2 stays; the goal at the right end. Returns
    /// the actions and the time spent in the last cell over the second half.
    fn corridor(seed: u64, goal: f64) -> (Vec<ActionId>, usize) {
        let mut agent = GoalDirected::builder(vec![goal], 3).build(Cells).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut pos: f64 = 5.0;
        let (mut actions, mut at_goal) = (Vec::new(), 0);
        for t in 0..600 {
            let a = agent.step(&[pos], &mut rng).unwrap();
            let noise = rng.random_range(-3.0..3.0);
            pos = (pos + [-10.0, 10.0, 0.0][a.index()] + noise).clamp(0.0, 99.0);
            at_goal += usize::from(t >= 300 && pos >= 90.0);
            actions.push(a);
        }
        (actions, at_goal)
    }

    #[test]
    fn it_learns_to_reach_the_goal_and_a_goal_elsewhere_changes_the_behaviour() {
        let (_, right) = corridor(3, 99.0);
        assert!(right > 240, "{right} of 300 steps at the right end");
        let (_, left) = corridor(3, 0.0);
        assert!(
            left < 30,
            "{left} of 300 steps at the right end with the goal at 0"
        );
    }

    #[test]
    fn the_same_seed_gives_the_same_actions() {
        assert_eq!(corridor(7, 99.0), corridor(7, 99.0));
        assert_ne!(corridor(7, 99.0).0, corridor(8, 99.0).0);
    }

    #[test]
    fn bad_parameters_and_inputs_are_refused_and_leave_the_agent_unchanged() {
        let b = || GoalDirected::builder(vec![1.0], 2);
        assert!(GoalDirected::builder(vec![], 2).build(Cells).is_err());
        assert!(
            GoalDirected::builder(vec![f64::NAN], 2)
                .build(Cells)
                .is_err()
        );
        assert!(GoalDirected::builder(vec![1.0], 0).build(Cells).is_err());
        assert!(b().min_rate(0.0).build(Cells).is_err());
        let eps = AnySchedule::from(Constant::new(2.0).unwrap());
        assert!(b().epsilon(eps).build(Cells).is_err());
        let mut agent = b().build(Cells).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(0);
        agent.step(&[5.0], &mut rng).unwrap();
        let before = agent.moves().clone();
        assert!(matches!(
            agent.step(&[f64::INFINITY], &mut rng),
            Err(Error::NonFinite(_))
        ));
        assert!(matches!(
            agent.step(&[1.0, 2.0], &mut rng),
            Err(Error::Inconsistent { .. })
        ));
        assert_eq!(agent.moves(), &before);
        assert_eq!(agent.steps(), 1);
        // Finite inputs at the float limits keep every prediction finite.
        for x in [f64::MAX, -f64::MAX, 1e300, -1e300] {
            agent.step(&[x], &mut rng).unwrap();
        }
        for s in 0..10 {
            for a in 0..2 {
                if let Some(p) = agent
                    .moves()
                    .predict(StateId::new(s), ActionId::new(a))
                    .unwrap()
                {
                    assert!(p.iter().all(|v| v.is_finite()));
                }
            }
        }
    }

    #[test]
    fn the_nearer_prediction_wins_when_the_squared_distances_overflow() {
        // Goal 1e300; action 0 led to -1e300 (distance 2e300), action 1 to 0 (1e300): both
        // squared distances are inf, and the lowest action won before the scaled comparison.
        let mut agent = GoalDirected::builder(vec![1e300], 2)
            .epsilon(Constant::new(0.0).unwrap().into())
            .adapt_situations(false)
            .build(Cells)
            .unwrap();
        let (s, far, near) = (StateId::new(0), ActionId::new(0), ActionId::new(1));
        agent.moves.learn(s, far, &[-1e300]).unwrap();
        agent.moves.learn(s, near, &[0.0]).unwrap();
        assert_eq!(
            agent.predicted_distance(s, far).unwrap(),
            Some(f64::INFINITY)
        );
        assert_eq!(
            agent.predicted_distance(s, near).unwrap(),
            Some(f64::INFINITY)
        );
        let mut rng = rand::rngs::StdRng::seed_from_u64(0);
        assert_eq!(agent.choose(s, &mut rng).unwrap(), near);
        // At f64::MAX too.
        let mut agent = GoalDirected::builder(vec![f64::MAX], 2)
            .epsilon(Constant::new(0.0).unwrap().into())
            .build(Cells)
            .unwrap();
        agent.moves.learn(s, far, &[-f64::MAX]).unwrap();
        agent.moves.learn(s, near, &[-1e300]).unwrap();
        assert_eq!(agent.choose(s, &mut rng).unwrap(), near);
    }
}
