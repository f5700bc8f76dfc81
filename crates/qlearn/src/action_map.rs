//! Smith's SOM-based Q-learning with continuous actions: an action map over motor commands.

use crate::error::{Error, Result};
use crate::{Encoder, QTable};
use rand::{Rng, RngExt};
use somrl_traits::{
    ActionId, AnySchedule, InverseTime, Policy, PrototypeMap, Schedule, StateId, param,
};

/// Smith's Q-learning over two maps (Smith 2002, "Applications of the self-organising map to
/// reinforcement learning", Neural Networks 15): an input map turns the observation into a
/// state (the encoder: a SOM, as the NXT study's QSOM), an action map's units hold continuous
/// actions (motor commands), and Q is a table over (state, action unit).
///
/// Each step, from state `s`:
///
/// 1. the policy picks an action unit `u` from Q(s, .);
/// 2. the action taken is the unit's prototype perturbed for exploration: every component plus
///    a draw uniform in [-sigma(t), sigma(t)], clamped to the action bounds;
/// 3. after the reward `r` and the next state `s'`, with the target
///    `r + gamma max Q(s', .)` (`r` alone at a terminal step), if the target is above Q(s, u) —
///    the perturbed action did better than expected — the action map pulls unit `u` (and its
///    neighbours, by the map's own rule) toward the perturbed action;
/// 4. Q(s, u) moves toward the target at rate alpha(t): `(1 - alpha) Q + alpha target`.
///
/// Chosen here, where the paper leaves room: the perturbation is uniform and its width a
/// schedule (default 0.5 / (1 + t/100), decaying as the NXT study's learning rate); Q is
/// updated for the chosen (state, unit) only, without Smith's neighbourhood spreading of the
/// Q-update; the comparison with the expected value is made before Q is updated.
///
/// ```
/// use qlearn::{ActionMapAgent, EpsilonGreedy, Fixed, QTable, Tabular};
/// use somrl_traits::{Constant, PrototypeMap, StateId};
///
/// // An action map of two units on [-1, 1], each pulled halfway toward what did well.
/// struct Units(Vec<[f64; 1]>);
/// impl PrototypeMap for Units {
///     type Error = std::convert::Infallible;
///     fn n_units(&self) -> usize { self.0.len() }
///     fn dim(&self) -> usize { 1 }
///     fn prototype(&self, u: usize) -> Option<&[f64]> { self.0.get(u).map(|p| &p[..]) }
///     fn pull(&mut self, x: &[f64], u: usize, _: u64) -> Result<(), Self::Error> {
///         if let Some(p) = self.0.get_mut(u) { p[0] += 0.5 * (x[0] - p[0]); }
///         Ok(())
///     }
/// }
///
/// let mut agent = ActionMapAgent::builder()
///     .encoder(Fixed(Tabular::new(1)))
///     .action_map(Units(vec![[-0.5], [0.5]]))
///     .policy(EpsilonGreedy::new(Constant::new(0.1)?)?)
///     .table(QTable::new(1, 2, 0.0)?)
///     .gamma(0.0)
///     .build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(2);
/// # use rand::SeedableRng;
/// // One state; the reward is highest at the action 0.8.
/// let mut a = agent.start(&StateId::new(0), &mut rng)?[0];
/// for _ in 0..3000 {
///     let r = 1.0 - (a - 0.8).abs();
///     a = agent.step(r, &StateId::new(0), false, &mut rng)?.expect("not terminal")[0];
/// }
/// let best = agent.table().greedy_policy()[0].index();
/// let learned = agent.action_map().prototype(best).unwrap()[0];
/// assert!((learned - 0.8).abs() < 0.1, "{learned}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct ActionMapAgent<E, A, P> {
    encoder: E,
    actions: A,
    policy: P,
    table: QTable,
    alpha: AnySchedule,
    gamma: f64,
    sigma: AnySchedule,
    bounds: (f64, f64),
    step: u64,
    current: Option<(StateId, ActionId)>,
    action: Vec<f64>,
}

/// The parts and parameters of an [`ActionMapAgent`], checked by
/// [`build`](ActionMapAgentBuilder::build).
///
/// Required: the encoder, the action map, the policy and the table (states x action units).
/// Defaults (the NXT study's): alpha(t) = 1/(1 + t/100), gamma 0.5, sigma(t) = 0.5/(1 + t/100),
/// action bounds [-1, 1] (motor commands).
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ActionMapAgentBuilder<E, A, P> {
    encoder: Option<E>,
    actions: Option<A>,
    policy: Option<P>,
    table: Option<QTable>,
    alpha: Option<AnySchedule>,
    gamma: f64,
    sigma: Option<AnySchedule>,
    bounds: (f64, f64),
}

impl ActionMapAgent<(), (), ()> {
    /// A builder with nothing set and the defaults of [`ActionMapAgentBuilder`].
    pub fn builder() -> ActionMapAgentBuilder<(), (), ()> {
        ActionMapAgentBuilder {
            encoder: None,
            actions: None,
            policy: None,
            table: None,
            alpha: None,
            gamma: 0.5,
            sigma: None,
            bounds: (-1.0, 1.0),
        }
    }
}

impl<E, A, P> ActionMapAgentBuilder<E, A, P> {
    /// The state encoder ([`Fixed`](crate::Fixed) or [`Adaptive`](crate::Adaptive)).
    pub fn encoder<E2>(self, encoder: E2) -> ActionMapAgentBuilder<E2, A, P> {
        ActionMapAgentBuilder {
            encoder: Some(encoder),
            actions: self.actions,
            policy: self.policy,
            table: self.table,
            alpha: self.alpha,
            gamma: self.gamma,
            sigma: self.sigma,
            bounds: self.bounds,
        }
    }

    /// The action map (a SOM over actions: `som_core::Som<f64, _>`).
    pub fn action_map<A2>(self, actions: A2) -> ActionMapAgentBuilder<E, A2, P> {
        ActionMapAgentBuilder {
            encoder: self.encoder,
            actions: Some(actions),
            policy: self.policy,
            table: self.table,
            alpha: self.alpha,
            gamma: self.gamma,
            sigma: self.sigma,
            bounds: self.bounds,
        }
    }

    /// The policy choosing an action unit from Q(s, .).
    pub fn policy<P2>(self, policy: P2) -> ActionMapAgentBuilder<E, A, P2> {
        ActionMapAgentBuilder {
            encoder: self.encoder,
            actions: self.actions,
            policy: Some(policy),
            table: self.table,
            alpha: self.alpha,
            gamma: self.gamma,
            sigma: self.sigma,
            bounds: self.bounds,
        }
    }

    /// The Q-table: at least the encoder's states (it grows with a growing encoder), one
    /// column per action unit.
    pub fn table(mut self, table: QTable) -> Self {
        self.table = Some(table);
        self
    }

    /// The Q step size alpha(t) (every value in [0, 1]).
    pub fn step_size(mut self, alpha: impl Into<AnySchedule>) -> Self {
        self.alpha = Some(alpha.into());
        self
    }

    /// The discount, in [0, 1].
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = gamma;
        self
    }

    /// The perturbation's half-width sigma(t) (every value finite and >= 0; a value beyond half
    /// the bounds' width draws as that half-width).
    pub fn perturbation(mut self, sigma: impl Into<AnySchedule>) -> Self {
        self.sigma = Some(sigma.into());
        self
    }

    /// The bounds every action component is clamped to (finite, `low < high`).
    pub fn bounds(mut self, low: f64, high: f64) -> Self {
        self.bounds = (low, high);
        self
    }

    /// The agent.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] naming `encoder`, `action_map`, `policy` or `table`;
    /// [`Error::InvalidParameter`] naming `gamma`, `step_size` or `perturbation` (its value at
    /// step 0 out of range), `bounds`, `action_map` (no unit, or a prototype of no component or
    /// a non-finite one), or `table` (columns other than the action units).
    pub fn build(self) -> Result<ActionMapAgent<E, A, P>>
    where
        A: PrototypeMap,
    {
        let missing = |part| Error::MissingPart { part };
        let encoder = self.encoder.ok_or(missing("encoder"))?;
        let actions = self.actions.ok_or(missing("action_map"))?;
        let policy = self.policy.ok_or(missing("policy"))?;
        let table = self.table.ok_or(missing("table"))?;
        let gamma = param::discount("gamma", self.gamma)?;
        let default = |a0| {
            InverseTime::new(a0, 100.0)
                .map(AnySchedule::from)
                .unwrap_or_else(|_| unreachable!("a0 and 100 are valid"))
        };
        let alpha = self.alpha.unwrap_or_else(|| default(1.0));
        param::probability("step_size", alpha.value(0))?;
        let sigma = self.sigma.unwrap_or_else(|| default(0.5));
        param::non_negative("perturbation", sigma.value(0))?;
        let (low, high) = self.bounds;
        param::check(
            "bounds",
            high - low,
            (high - low).is_finite() && low < high,
            "finite bounds with low < high and high - low finite",
        )?;
        let n = actions.n_units();
        param::nonzero("action_map", n)?;
        param::nonzero("action_map", actions.dim())?;
        for u in 0..n {
            let ok = actions
                .prototype(u)
                .is_some_and(|p| p.len() == actions.dim() && p.iter().all(|v| v.is_finite()));
            param::check(
                "action_map",
                u as f64,
                ok,
                "finite prototypes of dim() values",
            )?;
        }
        param::check(
            "table",
            table.n_actions() as f64,
            table.n_actions() == n,
            "one column per action unit",
        )?;
        Ok(ActionMapAgent {
            encoder,
            action: vec![0.0; actions.dim()],
            actions,
            policy,
            table,
            alpha,
            gamma,
            sigma,
            bounds: (low, high),
            step: 0,
            current: None,
        })
    }
}

impl<E, A: PrototypeMap, P: Policy> ActionMapAgent<E, A, P>
where
    A::Error: Send + Sync + 'static,
    P::Error: Send + Sync + 'static,
{
    /// The Q-table over (state, action unit).
    pub fn table(&self) -> &QTable {
        &self.table
    }

    /// The action map.
    pub fn action_map(&self) -> &A {
        &self.actions
    }

    /// The encoder.
    pub fn encoder(&self) -> &E {
        &self.encoder
    }

    /// Steps learned from.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The current state and the action unit whose perturbed prototype was last returned
    /// (`None` before [`start`](ActionMapAgent::start) and after a terminal step).
    pub fn current(&self) -> Option<(StateId, ActionId)> {
        self.current
    }

    /// Begins an episode at observation `x`; returns the first action.
    ///
    /// # Errors
    ///
    /// The encoder's error ([`Error::Encoder`]), [`Error::TooManyStates`] when the table cannot
    /// grow to the encoder's states, the policy's ([`Error::Policy`]), and
    /// [`Error::InvalidParameter`] naming `perturbation` for a sigma(t) out of range.
    pub fn start<X: ?Sized, R: Rng + ?Sized>(&mut self, x: &X, rng: &mut R) -> Result<&[f64]>
    where
        E: Encoder<X>,
    {
        let s = self.encode(x)?;
        self.act(s, rng)
    }

    /// Takes the `reward` of the last action and the observation `x` it led to, learns (steps
    /// 3 and 4 of [`ActionMapAgent`]) and returns the next action, or `None` after a
    /// `terminated` step (nothing is bootstrapped from `x`; call `start` again).
    ///
    /// # Errors
    ///
    /// [`Error::NotStarted`] before `start`, [`Error::NonFinite`] for a NaN or infinite reward,
    /// [`Error::ScheduleOutOfRange`] for an alpha(t) outside [0, 1], [`Error::Overflow`] when the
    /// target or the new value is not finite (the table and the action map unchanged),
    /// [`Error::Encoder`] for the action map's error, and the errors of `start`.
    pub fn step<X: ?Sized, R: Rng + ?Sized>(
        &mut self,
        reward: f64,
        x: &X,
        terminated: bool,
        rng: &mut R,
    ) -> Result<Option<&[f64]>>
    where
        E: Encoder<X>,
    {
        let (s, u) = self.current.ok_or(Error::NotStarted)?;
        param::finite_value("reward", reward)?;
        let s2 = self.encode(x)?;
        let alpha = self.alpha.value(self.step);
        if !(0.0..=1.0).contains(&alpha) {
            return Err(Error::ScheduleOutOfRange {
                name: "step size",
                step: self.step,
                value: alpha,
                expected: "a value in [0, 1]",
            });
        }
        let bootstrap = if terminated {
            0.0
        } else {
            self.gamma * self.table.max_value(s2)?
        };
        let target = reward + bootstrap;
        let q = self.table.get(s, u)?;
        let new = (1.0 - alpha) * q + alpha * target;
        for (what, value) in [("target", target), ("new Q-value", new)] {
            if !value.is_finite() {
                return Err(Error::Overflow { what, value });
            }
        }
        if target > q {
            self.actions
                .pull(&self.action, u.index(), self.step)
                .map_err(|e| Error::Encoder(Box::new(e)))?;
        }
        self.table.set(s, u, new)?;
        self.step = self.step.saturating_add(1);
        if terminated {
            self.current = None;
            return Ok(None);
        }
        self.act(s2, rng).map(Some)
    }

    fn encode<X: ?Sized>(&mut self, x: &X) -> Result<StateId>
    where
        E: Encoder<X>,
    {
        let s = self.encoder.encode(x, self.step)?;
        self.table.ensure_states(self.encoder.n_states())?;
        Ok(s)
    }

    /// Steps 1 and 2: the unit from the policy, its prototype perturbed and clamped.
    fn act<R: Rng + ?Sized>(&mut self, s: StateId, rng: &mut R) -> Result<&[f64]> {
        let u = self
            .policy
            .choose(self.table.row(s)?, self.step, rng)
            .map_err(|e| Error::Policy(Box::new(e)))?;
        let (low, high) = self.bounds;
        // Beyond half the bounds' width a wider draw only clamps more often; capping it keeps
        // the draw's range finite (a range of width inf would be refused by `rand`).
        let sigma = param::non_negative("perturbation", self.sigma.value(self.step))?
            .min((high - low) / 2.0);
        let proto = self
            .actions
            .prototype(u.index())
            .ok_or(Error::ActionOutOfRange {
                action: u.index(),
                n_actions: self.actions.n_units(),
            })?;
        for (a, &p) in self.action.iter_mut().zip(proto) {
            let noise = if sigma > 0.0 {
                rng.random_range(-sigma..=sigma)
            } else {
                0.0
            };
            // A prototype is finite (checked at build, kept so by the map's own checks), the
            // noise too: the sum is finite unless both are near f64::MAX, and the clamp bounds it.
            *a = (p + noise).clamp(low, high);
        }
        self.current = Some((s, u));
        Ok(&self.action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{EpsilonGreedy, Fixed, Tabular};
    use rand::SeedableRng;
    use somrl_traits::Constant;

    /// Units on a line, each pulled a fifth of the way; refuses non-finite vectors.
    #[derive(Debug, Clone, PartialEq)]
    struct Units(Vec<[f64; 1]>);
    impl PrototypeMap for Units {
        type Error = somrl_traits::NonFinite;
        fn n_units(&self) -> usize {
            self.0.len()
        }
        fn dim(&self) -> usize {
            1
        }
        fn prototype(&self, u: usize) -> Option<&[f64]> {
            self.0.get(u).map(|p| &p[..])
        }
        fn pull(&mut self, x: &[f64], u: usize, _: u64) -> std::result::Result<(), Self::Error> {
            param::all_finite("action", x)?;
            if let Some(p) = self.0.get_mut(u) {
                p[0] += 0.2 * (x[0] - p[0]);
            }
            Ok(())
        }
    }

    type TestAgent = ActionMapAgent<Fixed<Tabular>, Units, EpsilonGreedy<Constant>>;

    fn agent(units: Vec<[f64; 1]>) -> TestAgent {
        let n = units.len();
        ActionMapAgent::builder()
            .encoder(Fixed(Tabular::new(2)))
            .action_map(Units(units))
            .policy(EpsilonGreedy::new(Constant::new(0.1).unwrap()).unwrap())
            .table(QTable::new(2, n, 0.0).unwrap())
            .gamma(0.0)
            .build()
            .unwrap()
    }

    /// Two states each wanting its own action (state 0: -0.6, state 1: 0.7); the states
    /// alternate. Returns the actions taken.
    fn two_targets(seed: u64, steps: usize) -> (TestAgent, Vec<f64>) {
        let mut agent = agent(vec![[-0.1], [0.1]]);
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut a = agent.start(&StateId::new(0), &mut rng).unwrap()[0];
        let mut taken = vec![a];
        for t in 0..steps {
            let want = if t % 2 == 0 { -0.6 } else { 0.7 };
            let r = 1.0 - (a - want).abs();
            a = agent
                .step(r, &StateId::new((t + 1) % 2), false, &mut rng)
                .unwrap()
                .unwrap()[0];
            taken.push(a);
        }
        (agent, taken)
    }

    #[test]
    fn it_learns_a_continuous_action_per_state() {
        let (agent, _) = two_targets(5, 4000);
        let greedy = agent.table().greedy_policy();
        let proto = |s: usize| agent.action_map().prototype(greedy[s].index()).unwrap()[0];
        assert!((proto(0) + 0.6).abs() < 0.15, "state 0: {}", proto(0));
        assert!((proto(1) - 0.7).abs() < 0.15, "state 1: {}", proto(1));
    }

    #[test]
    fn the_same_seed_gives_the_same_actions_and_actions_stay_in_bounds() {
        let (_, a) = two_targets(9, 300);
        let (_, b) = two_targets(9, 300);
        assert_eq!(a, b);
        assert!(a.iter().all(|x| (-1.0..=1.0).contains(x)));
        assert_ne!(a, two_targets(10, 300).1);
    }

    #[test]
    fn parts_and_parameters_are_checked_and_errors_leave_the_agent_unchanged() {
        let base = || {
            ActionMapAgent::builder()
                .encoder(Fixed(Tabular::new(2)))
                .action_map(Units(vec![[0.0], [0.5]]))
                .policy(EpsilonGreedy::new(Constant::new(0.1).unwrap()).unwrap())
                .table(QTable::new(2, 2, 0.0).unwrap())
        };
        assert!(base().build().is_ok());
        assert!(base().gamma(1.5).build().is_err());
        assert!(base().bounds(1.0, -1.0).build().is_err());
        assert!(base().bounds(f64::NEG_INFINITY, 1.0).build().is_err());
        assert!(
            base()
                .step_size(Constant::new(2.0).unwrap())
                .build()
                .is_err()
        );
        assert!(
            base()
                .table(QTable::new(2, 3, 0.0).unwrap())
                .build()
                .is_err()
        );
        assert!(base().action_map(Units(vec![])).build().is_err());
        assert!(base().action_map(Units(vec![[f64::NAN]])).build().is_err());
        let no_policy = ActionMapAgent::builder()
            .encoder(Fixed(Tabular::new(2)))
            .action_map(Units(vec![[0.0]]))
            .table(QTable::new(2, 1, 0.0).unwrap())
            .build();
        assert!(matches!(
            no_policy,
            Err(Error::MissingPart { part: "policy" })
        ));
        let mut a = base().build().unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(0);
        assert!(matches!(
            a.step(1.0, &StateId::new(0), false, &mut rng),
            Err(Error::NotStarted)
        ));
        a.start(&StateId::new(0), &mut rng).unwrap();
        let (table, map) = (a.table().clone(), a.action_map().clone());
        assert!(a.step(f64::NAN, &StateId::new(1), false, &mut rng).is_err());
        assert!(a.step(f64::MAX, &StateId::new(9), false, &mut rng).is_err()); // state beyond the encoder
        assert_eq!((a.table(), a.action_map()), (&table, &map));
        // Rewards at the float limits: an overflow is refused, the values stay finite.
        for r in [f64::MAX, f64::MAX, -f64::MAX, 1e300] {
            let _ = a.step(r, &StateId::new(1), false, &mut rng);
        }
        assert!(a.table().values().iter().all(|v| v.is_finite()));
        assert_eq!(a.step(0.5, &StateId::new(0), true, &mut rng).unwrap(), None);
        // A huge perturbation over the widest bounds: actions drawn, finite and within them.
        let mut wide = base()
            .bounds(-f64::MAX / 2.0, f64::MAX / 2.0)
            .perturbation(Constant::new(f64::MAX).unwrap())
            .build()
            .unwrap();
        let mut x = wide.start(&StateId::new(0), &mut rng).unwrap()[0];
        for _ in 0..20 {
            assert!(x.is_finite() && x.abs() <= f64::MAX / 2.0);
            x = wide
                .step(0.0, &StateId::new(1), false, &mut rng)
                .unwrap()
                .unwrap()[0];
        }
        assert!(base().bounds(-f64::MAX, f64::MAX).build().is_err());
        assert_eq!(a.current(), None);
    }
}
