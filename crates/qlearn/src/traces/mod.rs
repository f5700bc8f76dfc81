//! Eligibility traces (Sutton and Barto, 2nd ed., chapter 12): credit for a TD error spread over
//! every state-action pair visited recently, not only the last.
//!
//! | learner | TD error delta after a non-terminal step | traces | |
//! |---|---|---|---|
//! | [`SarsaLambda`] | r + gamma Q(s', a') - Q(s, a) | accumulating, replacing, dutch | on-policy; an [`UpdateRule`](crate::UpdateRule) |
//! | [`WatkinsQLambda`] | r + gamma max_b Q(s', b) - Q(s, a) | accumulating, replacing, dutch | cut after an exploratory action; an [`UpdateRule`](crate::UpdateRule) |
//! | [`TrueOnlineSarsaLambda`] | r + gamma Q(s', a') - Q(s, a) | dutch | van Seijen and Sutton 2014; an [`UpdateRule`](crate::UpdateRule) |
//! | [`TdLambda`] | r + gamma V(s') - V(s) | accumulating, replacing, dutch | prediction of state values |
//! | [`TrueOnlineTdLambda`] | r + gamma V(s') - V(s) | dutch | prediction; equals the online lambda-return algorithm |
//!
//! After a terminal step the bootstrapped term is 0. Each step every pair with a trace moves by
//! alpha delta z(s, a) (true online adds its correction term), then every trace decays by
//! gamma lambda. With lambda = 0 [`SarsaLambda`] is [`Sarsa`](crate::Sarsa) and
//! [`WatkinsQLambda`] is [`QLearning`](crate::QLearning), bit for bit.
//!
//! # How they plug into the agent
//!
//! The three control learners are [`UpdateRule`](crate::UpdateRule)s: give one to
//! [`AgentBuilder::update_rule`](crate::AgentBuilder::update_rule) and the [`Agent`](crate::Agent)
//! and [`Trainer`](crate::Trainer) loop runs it as any other rule. The traces are the rule's
//! per-episode state: [`Agent::start`](crate::Agent::start) calls
//! [`UpdateRule::begin_episode`](crate::UpdateRule::begin_episode), which empties them, and a
//! terminal step empties them too. The rule updates every pair with a trace through the table it
//! is given, with the step's alpha (the agent's step size for the pair just visited; with a
//! visit-count step size that alpha serves every pair of the step).
//!
//! # Sparse traces and what a step costs
//!
//! Only the pairs whose trace is above the cut-off c ([`TracesBuilder::cutoff`], default
//! [`DEFAULT_CUTOFF`] = 1e-4) are kept, in a list; a trace that decays to c or below is dropped
//! (taken as 0). A step touches the pairs of the list and nothing else: it costs O(active pairs),
//! not O(table). The list is bounded: a trace is at most z_max (1 for replacing traces, and
//! 1 / (1 - gamma lambda) for accumulating and dutch ones), so a pair last visited k steps ago
//! has a trace at most z_max (gamma lambda)^k, and for gamma lambda < 1 and c > 0 at most
//! 1 + ln(c / z_max) / ln(gamma lambda) pairs are active (88 for replacing traces with
//! gamma lambda = 0.9 and c = 1e-4, 110 for accumulating ones), and never more than the pairs
//! visited in the episode. With gamma lambda = 1 (or c = 0) the bound is the pairs visited in the
//! episode. The cut-off is the one approximation: c = 0 drops only traces that are exactly 0 and
//! runs the book's algorithms exactly.
//!
//! # Watkins's cut
//!
//! The book chooses a' before the update and cuts the traces after it when a' is not greedy.
//! The agent runs Q-learning rules the other way, updating before it chooses (so that
//! lambda = 0 is Q-learning exactly), so [`WatkinsQLambda`] cuts at the start of the next step:
//! the traces are emptied when the action a of the transition has Q(s, a) < max_b Q(s, b), with
//! the values the policy chose it from. Ties count as greedy, as in the book.
//!
//! # Saved form
//!
//! With the `serde` feature a learner is saved as its parameters (lambda, traces, cut-off),
//! checked on load as at construction; the traces belong to an episode and are not saved (a
//! loaded learner starts the next episode with none, as it would after
//! [`begin_episode`](crate::UpdateRule::begin_episode)).

mod prediction;
mod sarsa_lambda;
mod sparse;
mod true_online;
mod watkins;

pub use prediction::{TdLambda, TrueOnlineTdLambda};
pub use sarsa_lambda::SarsaLambda;
pub use true_online::TrueOnlineSarsaLambda;
pub use watkins::WatkinsQLambda;

use crate::error::{Error, Result};
use somrl_traits::param;
use sparse::SparseTraces;
use std::marker::PhantomData;

/// The cut-off c below which (inclusive) a trace is dropped unless another is given: 1e-4, so
/// that a dropped pair would have moved by at most alpha |delta| 1e-4 per step.
pub const DEFAULT_CUTOFF: f64 = 1e-4;

/// How the trace of the pair just visited grows (its old trace z already decayed by
/// gamma lambda).
///
/// ```
/// use qlearn::traces::Trace;
/// assert_eq!(Trace::default(), Trace::Accumulating);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Trace {
    /// z + 1 (the book's eq. 12.5 for tabular features).
    #[default]
    Accumulating,
    /// 1 (Singh and Sutton 1996); the other actions' traces of the state are kept.
    Replacing,
    /// z + (1 - alpha z) (the book's eq. 12.11), the trace of true online TD(lambda).
    Dutch,
}

impl Trace {
    /// The new trace of a pair whose decayed trace is `z`, at step size `alpha`.
    #[inline(always)]
    fn bumped(self, z: f64, alpha: f64) -> f64 {
        match self {
            Self::Accumulating => z + 1.0,
            Self::Replacing => 1.0,
            Self::Dutch => z + (1.0 - alpha * z),
        }
    }
}

/// The checked parameters of a learner with traces: lambda in [0, 1], the kind of trace, the
/// cut-off in [0, 1). Made by [`TracesBuilder::build`], read by each learner's `params()`.
///
/// ```
/// use qlearn::traces::{SarsaLambda, Trace};
/// let rule = SarsaLambda::builder().lambda(0.9).trace(Trace::Replacing).build()?;
/// let p = rule.params();
/// assert_eq!((p.lambda(), p.trace(), p.cutoff()), (0.9, Trace::Replacing, 1e-4));
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ParamsRaw"))]
pub struct TraceParams {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    lambda: f64,
    trace: Trace,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    cutoff: f64,
}

impl TraceParams {
    /// The trace-decay parameter lambda.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// How a visited pair's trace grows.
    pub fn trace(&self) -> Trace {
        self.trace
    }

    /// The cut-off c: traces at or below it are dropped.
    pub fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// Checks every parameter; `dutch_only` for the true online learners.
    fn new(lambda: f64, trace: Trace, cutoff: f64, dutch_only: bool) -> Result<Self> {
        param::probability("lambda", lambda)?;
        let ok = (0.0..1.0).contains(&cutoff);
        param::check("cutoff", cutoff, ok, "a trace cut-off in [0, 1)")?;
        if dutch_only && trace != Trace::Dutch {
            // The trace given, as its number: accumulating 0, replacing 1.
            let given = if trace == Trace::Replacing { 1.0 } else { 0.0 };
            return Err(Error::InvalidParameter(param::InvalidParameter::new(
                "trace",
                given,
                "dutch traces (2; accumulating is 0, replacing 1): true online TD(lambda) is \
                 defined with them",
            )));
        }
        Ok(Self {
            lambda,
            trace,
            cutoff,
        })
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ParamsRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    lambda: f64,
    trace: Trace,
    #[serde(with = "somrl_traits::serde_float::value")]
    cutoff: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<ParamsRaw> for TraceParams {
    type Error = Error;
    fn try_from(raw: ParamsRaw) -> Result<Self> {
        Self::new(raw.lambda, raw.trace, raw.cutoff, false)
    }
}

/// The parameters of a learner `L` with traces, named: [`lambda`](Self::lambda) (required), the
/// [`trace`](Self::trace) (accumulating unless given; dutch, the only one allowed, for the true
/// online learners) and the [`cutoff`](Self::cutoff) ([`DEFAULT_CUTOFF`] unless given). Made by
/// each learner's `builder()`; every part is checked at `build()`.
///
/// ```
/// use qlearn::traces::{SarsaLambda, Trace, TrueOnlineSarsaLambda};
/// let rule = SarsaLambda::builder().lambda(0.9).cutoff(1e-6).build()?;
/// assert_eq!(rule.params().trace(), Trace::Accumulating);
/// assert!(SarsaLambda::builder().lambda(1.5).build().is_err());
/// assert!(SarsaLambda::builder().build().is_err()); // no lambda
/// assert!(TrueOnlineSarsaLambda::builder().lambda(0.9).trace(Trace::Replacing).build().is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy)]
#[must_use = "a builder does nothing until `build()`"]
pub struct TracesBuilder<L> {
    lambda: Option<f64>,
    trace: Option<Trace>,
    cutoff: f64,
    learner: PhantomData<fn() -> L>,
}

impl<L> Default for TracesBuilder<L> {
    fn default() -> Self {
        Self {
            lambda: None,
            trace: None,
            cutoff: DEFAULT_CUTOFF,
            learner: PhantomData,
        }
    }
}

impl<L> TracesBuilder<L> {
    /// The trace-decay parameter lambda, in [0, 1]. Required.
    pub fn lambda(mut self, lambda: f64) -> Self {
        self.lambda = Some(lambda);
        self
    }

    /// How a visited pair's trace grows; [`Trace::Accumulating`] unless given
    /// ([`Trace::Dutch`] for the true online learners, which refuse the others).
    pub fn trace(mut self, trace: Trace) -> Self {
        self.trace = Some(trace);
        self
    }

    /// The cut-off c in [0, 1): traces at or below it are dropped. [`DEFAULT_CUTOFF`] unless
    /// given; 0 drops only traces that are exactly 0 (the exact algorithms, with an active set
    /// bounded only by the pairs visited in the episode).
    pub fn cutoff(mut self, cutoff: f64) -> Self {
        self.cutoff = cutoff;
        self
    }

    /// The checked parameters; `dutch_only` for the true online learners.
    fn params(self, dutch_only: bool) -> Result<TraceParams> {
        let lambda = self.lambda.ok_or(Error::MissingPart { part: "lambda" })?;
        let default = if dutch_only {
            Trace::Dutch
        } else {
            Trace::Accumulating
        };
        TraceParams::new(
            lambda,
            self.trace.unwrap_or(default),
            self.cutoff,
            dutch_only,
        )
    }
}

/// Gives each learner its `builder()`, `build()`, `params()`, `active()` and its serde form
/// (its parameters, checked on load), the same for all five.
macro_rules! trace_learner {
    ($ty:ident, dutch_only = $dutch:expr) => {
        impl $ty {
            /// The builder of this learner (see
            /// [`TracesBuilder`](crate::traces::TracesBuilder)).
            ///
            /// ```
            #[doc = concat!("let l = qlearn::traces::", stringify!($ty), "::builder().lambda(0.5).build()?;")]
            /// assert_eq!(l.params().lambda(), 0.5);
            /// # Ok::<(), qlearn::Error>(())
            /// ```
            pub fn builder() -> $crate::traces::TracesBuilder<Self> {
                $crate::traces::TracesBuilder::default()
            }

            /// Its parameters.
            ///
            /// ```
            #[doc = concat!("let l = qlearn::traces::", stringify!($ty), "::builder().lambda(0.9).cutoff(0.0).build()?;")]
            /// assert_eq!((l.params().lambda(), l.params().cutoff()), (0.9, 0.0));
            /// # Ok::<(), qlearn::Error>(())
            /// ```
            pub fn params(&self) -> &$crate::traces::TraceParams {
                &self.params
            }

            /// The number of pairs (states, for prediction) whose trace is above the cut-off
            /// now: what the next step touches (see the [module](crate::traces) for its bound).
            ///
            /// ```
            #[doc = concat!("let l = qlearn::traces::", stringify!($ty), "::builder().lambda(0.9).build()?;")]
            /// assert_eq!(l.active(), 0); // none before the first step
            /// # Ok::<(), qlearn::Error>(())
            /// ```
            pub fn active(&self) -> usize {
                self.traces.len()
            }
        }

        impl $crate::traces::TracesBuilder<$ty> {
            /// The learner.
            ///
            /// ```
            #[doc = concat!("use qlearn::traces::", stringify!($ty), ";")]
            #[doc = concat!("assert!(", stringify!($ty), "::builder().lambda(1.0).build().is_ok());")]
            #[doc = concat!("assert!(", stringify!($ty), "::builder().lambda(1.01).build().is_err());")]
            /// ```
            ///
            /// # Errors
            ///
            /// [`Error::MissingPart`](crate::Error::MissingPart) without a lambda;
            /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for lambda outside
            /// [0, 1], a cut-off outside [0, 1), or (true online learners) traces other than
            /// dutch.
            pub fn build(self) -> $crate::Result<$ty> {
                Ok($ty::from_params(self.params($dutch)?))
            }
        }

        #[cfg(feature = "serde")]
        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(
                &self,
                s: S,
            ) -> std::result::Result<S::Ok, S::Error> {
                self.params.serialize(s)
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(
                d: D,
            ) -> std::result::Result<Self, D::Error> {
                let p = $crate::traces::TraceParams::deserialize(d)?;
                $crate::traces::TraceParams::new(p.lambda, p.trace, p.cutoff, $dutch)
                    .map(Self::from_params)
                    .map_err(serde::de::Error::custom)
            }
        }
    };
}
use trace_learner;

/// The traces of a control learner and the number of actions of the table they index (a flat
/// index s n_actions + a means another pair in a table of another width).
#[derive(Debug, Clone, Default, PartialEq)]
struct PairTraces {
    traces: SparseTraces,
    n_actions: usize,
}

impl PairTraces {
    fn len(&self) -> usize {
        self.traces.len()
    }

    fn clear(&mut self) {
        self.traces.clear();
    }

    /// Runs `step` (its index that of `t`'s pair) on `q`, and forgets the traces after a
    /// terminal step.
    ///
    /// # Errors
    ///
    /// [`Error::ShapeMismatch`] when the traces index a table of another number of actions,
    /// [`Error::Overflow`] when a new value is not finite; `q` and the traces are then unchanged.
    fn apply(
        &mut self,
        q: &mut crate::QTable,
        t: &somrl_traits::Transition,
        step: &sparse::TraceStep,
    ) -> Result<()> {
        if self.traces.len() > 0 && self.n_actions != q.n_actions() {
            return Err(Error::ShapeMismatch(
                "the traces are of a table with another number of actions",
            ));
        }
        self.traces.apply(q.values_mut(), step)?;
        self.n_actions = q.n_actions();
        if t.terminated {
            self.traces.clear();
        }
        Ok(())
    }
}

/// The flat index of `t`'s pair in `q`.
fn pair_index(q: &crate::QTable, t: &somrl_traits::Transition) -> usize {
    t.state.index() * q.n_actions() + t.action.index()
}

/// target - value, refused when not finite (rewards and values near f64::MAX).
fn td_error(target: f64, value: f64) -> Result<f64> {
    let td = target - value;
    // A finite TD error is all that is checked here; the new values are checked by the step.
    crate::update::check_update(target, td, td)?;
    Ok(td)
}

/// The TraceStep of a (non true online) learner: every value moves by alpha delta z.
fn plain_step(
    params: &TraceParams,
    index: usize,
    alpha: f64,
    gamma: f64,
    td: f64,
) -> sparse::TraceStep {
    sparse::TraceStep {
        index,
        trace: params.trace,
        alpha,
        coef: alpha * td,
        extra: None,
        decay: gamma * params.lambda,
        cutoff: params.cutoff,
    }
}

/// The TraceStep of a true online learner (the boxed algorithms of the book's sections 12.5 and 12.7): every value moves
/// by alpha (delta + v - v_old) z, the visited one also by -alpha (v - v_old).
fn true_online_step(
    params: &TraceParams,
    index: usize,
    alpha: f64,
    gamma: f64,
    td: f64,
    v: f64,
    v_old: f64,
) -> sparse::TraceStep {
    sparse::TraceStep {
        index,
        trace: Trace::Dutch,
        alpha,
        coef: alpha * (td + v - v_old),
        extra: Some(-alpha * (v - v_old)),
        decay: gamma * params.lambda,
        cutoff: params.cutoff,
    }
}
