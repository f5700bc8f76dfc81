//! Building an [`Agent`] by named parts, every part checked at [`build`](AgentBuilder::build).

use crate::agent::{Adaptive, Agent, Fixed};
use crate::error::{Error, Result};
use crate::update::check_discount;
use crate::{QLearning, QTable, StepSize, UpdateRule};
use somrl_traits::{AnySchedule, Schedule};

/// The parts of an [`Agent`], named: the state encoder ([`fixed`](Self::fixed) for a
/// [`Quantizer`](somrl_traits::Quantizer) used as it is, [`adaptive`](Self::adaptive) for an
/// online SOM that learns while it encodes, or [`encoder`](Self::encoder)), the behaviour
/// [`policy`](Self::policy), the [`update_rule`](Self::update_rule) (Q-learning unless given),
/// the [`step_size`](Self::step_size), the discount [`gamma`](Self::gamma) and the
/// [`table`](Self::table) (its number of actions and initial value; see
/// [`QTable::builder`]). Made by [`Agent::builder`].
///
/// [`build`](Self::build) checks every part: a missing one, a gamma outside [0, 1], a step size
/// whose schedule can leave (0, 1] (by [`Schedule::bounds`]), a rule's tables of another shape.
/// The policies of this crate check their schedules when they are made
/// ([`EpsilonGreedy::new`](crate::EpsilonGreedy::new) refuses an epsilon of 1.5).
///
/// ```
/// use qlearn::{Agent, EpsilonGreedy, QTable, StepSize, Tabular};
/// use somrl_traits::Constant;
///
/// let agent = Agent::builder()
///     .fixed(Tabular::new(25))
///     .policy(EpsilonGreedy::new(Constant::new(0.2)?)?)
///     .step_size(StepSize::global(Constant::new(0.5)?)?)
///     .gamma(0.9)
///     .table(QTable::builder().n_states(25).n_actions(4).build()?)
///     .build()?;
/// assert_eq!((agent.gamma(), agent.steps()), (0.9, 0));
///
/// // A step size of 2.0 fails at build(), not at the first step.
/// let e = Agent::builder()
///     .fixed(Tabular::new(25))
///     .policy(qlearn::Greedy)
///     .step_size(StepSize::Global(Constant::new(2.0)?))
///     .gamma(0.9)
///     .table(QTable::builder().n_actions(4).build()?)
///     .build()
///     .unwrap_err();
/// assert!(matches!(e, qlearn::Error::InvalidParameter(p) if p.name == "step_size"));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build()`"]
pub struct AgentBuilder<E = (), P = (), U = QLearning, S = AnySchedule> {
    encoder: Option<E>,
    policy: Option<P>,
    rule: U,
    step_size: Option<StepSize<S>>,
    gamma: Option<f64>,
    table: Option<QTable>,
}

impl Default for AgentBuilder {
    fn default() -> Self {
        Self {
            encoder: None,
            policy: None,
            rule: QLearning::default(),
            step_size: None,
            gamma: None,
            table: None,
        }
    }
}

impl<E, P, U, S> AgentBuilder<E, P, U, S> {
    /// The state encoder: any [`Encoder`](crate::Encoder). Required (or
    /// [`fixed`](Self::fixed), [`adaptive`](Self::adaptive)).
    pub fn encoder<E2>(self, encoder: E2) -> AgentBuilder<E2, P, U, S> {
        AgentBuilder {
            encoder: Some(encoder),
            policy: self.policy,
            rule: self.rule,
            step_size: self.step_size,
            gamma: self.gamma,
            table: self.table,
        }
    }

    /// A quantizer used as it is (bins, a trained SOM): the encoder [`Fixed`]`(quantizer)`.
    pub fn fixed<Q>(self, quantizer: Q) -> AgentBuilder<Fixed<Q>, P, U, S> {
        self.encoder(Fixed(quantizer))
    }

    /// A quantizer that adapts to every observation it encodes (an online SOM, as in the NXT
    /// study's QSOM and QT): the encoder [`Adaptive`]`(quantizer)`.
    pub fn adaptive<Q>(self, quantizer: Q) -> AgentBuilder<Adaptive<Q>, P, U, S> {
        self.encoder(Adaptive(quantizer))
    }

    /// The behaviour policy. Required.
    pub fn policy<P2>(self, policy: P2) -> AgentBuilder<E, P2, U, S> {
        AgentBuilder {
            encoder: self.encoder,
            policy: Some(policy),
            rule: self.rule,
            step_size: self.step_size,
            gamma: self.gamma,
            table: self.table,
        }
    }

    /// The update rule; [`QLearning`] unless given.
    pub fn update_rule<U2>(self, rule: U2) -> AgentBuilder<E, P, U2, S> {
        AgentBuilder {
            encoder: self.encoder,
            policy: self.policy,
            rule,
            step_size: self.step_size,
            gamma: self.gamma,
            table: self.table,
        }
    }

    /// The step size alpha, from a schedule or from visit counts. Required.
    pub fn step_size<S2>(self, step_size: StepSize<S2>) -> AgentBuilder<E, P, U, S2> {
        AgentBuilder {
            encoder: self.encoder,
            policy: self.policy,
            rule: self.rule,
            step_size: Some(step_size),
            gamma: self.gamma,
            table: self.table,
        }
    }

    /// The discount gamma, in [0, 1]. Required.
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.gamma = Some(gamma);
        self
    }

    /// The table to learn into: its number of actions and initial value, and as many states
    /// as are known (0 for a state space discovered on the way; the table grows to the
    /// encoder's states). Required.
    pub fn table(mut self, table: QTable) -> Self {
        self.table = Some(table);
        self
    }
}

impl<E, P, U, S> AgentBuilder<E, P, U, S> {
    /// The parts given so far, unchecked (the update rule aside): for
    /// [`SoftAgentBuilder`](crate::SoftAgentBuilder), which collects its parts in this builder
    /// and checks them its own way.
    #[allow(clippy::type_complexity)]
    pub(crate) fn into_parts(
        self,
    ) -> (
        Option<E>,
        Option<P>,
        Option<StepSize<S>>,
        Option<f64>,
        Option<QTable>,
    ) {
        (
            self.encoder,
            self.policy,
            self.step_size,
            self.gamma,
            self.table,
        )
    }
}

impl<E, P, U: UpdateRule, S: Schedule> AgentBuilder<E, P, U, S> {
    /// The agent, once every part is checked.
    ///
    /// # Errors
    ///
    /// [`Error::MissingPart`] naming the first part not given (`encoder`, `policy`,
    /// `step_size`, `gamma`, `table`); [`Error::InvalidParameter`] for gamma outside [0, 1] or
    /// a step size that can leave (0, 1] ([`StepSize::check`]); [`Error::TooManyStates`] when
    /// the rule's own tables or the visit counts cannot be allocated;
    /// [`Error::ShapeMismatch`] when the rule's own tables have another number of actions than
    /// the table, or more states (a loaded double Q-learning rule).
    pub fn build(self) -> Result<Agent<E, P, U, S>> {
        let missing = |part| Error::MissingPart { part };
        let encoder = self.encoder.ok_or(missing("encoder"))?;
        let policy = self.policy.ok_or(missing("policy"))?;
        let step_size = self.step_size.ok_or(missing("step_size"))?;
        let gamma = self.gamma.ok_or(missing("gamma"))?;
        let table = self.table.ok_or(missing("table"))?;
        step_size.check()?;
        check_discount(gamma)?;
        Agent::from_checked_parts(encoder, policy, self.rule, step_size, gamma, table)
    }
}
