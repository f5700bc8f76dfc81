//! The error type of this crate.

/// Everything that can go wrong in qlearn. Every variant says what was wrong and what was
/// expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A table, policy or environment with zero actions.
    #[error("zero actions: expected at least one action per state")]
    NoActions,
    /// A state index beyond the table.
    #[error("state {state} is out of range: the table has {n_states} states")]
    StateOutOfRange {
        /// The index given.
        state: usize,
        /// States in the table.
        n_states: usize,
    },
    /// An action index beyond the table.
    #[error("action {action} is out of range: there are {n_actions} actions")]
    ActionOutOfRange {
        /// The index given.
        action: usize,
        /// Actions available.
        n_actions: usize,
    },
    /// A parameter out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// A schedule gave a value out of range at some step.
    #[error("`{name}` at step {step} is {value}: expected {expected}")]
    ScheduleOutOfRange {
        /// Which schedule ("step size", "epsilon", "temperature").
        name: &'static str,
        /// The learning step.
        step: u64,
        /// The value it gave.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A NaN or infinite input value: a reward, an observation, an action value, a Q-value.
    #[error(transparent)]
    NonFinite(#[from] somrl_traits::NonFinite),
    /// An update whose target, TD error or new value is not finite although its inputs are: the
    /// rewards and Q-values are too large for `f64`. The table is left as it was.
    #[error(
        "the update's {what} is {value}: rewards and Q-values this large overflow f64 \
         (expected |value| <= 1.8e308); the table is unchanged"
    )]
    Overflow {
        /// What overflowed: "target", "TD error", "new Q-value".
        what: &'static str,
        /// The value it came to (infinite or NaN).
        value: f64,
    },
    /// Bin edges that are not finite and strictly increasing.
    #[error("bin edges must be finite and strictly increasing: edge {index} is {value}")]
    BadEdges {
        /// The first offending edge.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// An observation with the wrong number of components for a product of discretizers.
    #[error("observation has {found} components: expected {expected}")]
    DimensionMismatch {
        /// Components expected.
        expected: usize,
        /// Components given.
        found: usize,
    },
    /// Too many states to index or to hold in memory.
    #[error("too many states: more than 2^32, or a table larger than the memory available")]
    TooManyStates,
    /// A tables of a different shape where one shape is needed.
    #[error("shape mismatch: {0}")]
    ShapeMismatch(&'static str),
    /// `step` was called before `start` began an episode.
    #[error(
        "the agent has no current state: call `start` with the first observation of an episode"
    )]
    NotStarted,
    /// A required part of a builder was not given (`part` names the builder's method).
    #[error("the builder has no `{part}`: call `.{part}(..)` before `build()`")]
    MissingPart {
        /// The missing part, as the name of the builder method that sets it.
        part: &'static str,
    },
    /// An error from the state encoder (a SOM, a discretizer).
    #[error("state encoder: {0}")]
    Encoder(Box<dyn std::error::Error + Send + Sync>),
    /// An error from the environment.
    #[error("environment: {0}")]
    Environment(Box<dyn std::error::Error + Send + Sync>),
    /// An error from a chooser of actions of the user's own ([`rollout`](crate::rollout)).
    #[error("policy: {0}")]
    Policy(Box<dyn std::error::Error + Send + Sync>),
    /// An explicit model ([`FiniteMdp`](crate::FiniteMdp)) that is not a Markov decision
    /// process: probabilities that do not sum to 1, a state with outcomes for some actions only,
    /// a non-terminal outcome into an absorbing state, a start distribution on one.
    #[error("invalid model at state {state}{}: {problem}, found {value}", .action.map_or(String::new(), |a| format!(", action {a}")))]
    InvalidModel {
        /// The state where the model is wrong.
        state: usize,
        /// The action, when the problem is one action's.
        action: Option<usize>,
        /// What is wrong, and what was expected.
        problem: &'static str,
        /// The offending value (a sum of probabilities, a probability, a state index).
        value: f64,
    },
    /// `step` was called on an environment with no current state: before `reset`, or after an
    /// episode ended in an absorbing state (one with no outcomes).
    #[error(
        "the environment has no current state: call `reset` before `step`, and after an episode \
         ended in an absorbing state"
    )]
    NotReset,
    /// An error of a [`Planner`](crate::Planner)'s own (its model's), other than a table's.
    #[error("planner: {0}")]
    Planner(Box<dyn std::error::Error + Send + Sync>),
    /// Any other error from somrl-traits. Its parameter and non-finite errors arrive as
    /// [`Error::InvalidParameter`] and [`Error::NonFinite`] instead, so that one pattern matches them whichever crate found them.
    #[error(transparent)]
    Traits(somrl_traits::Error),
}

impl From<somrl_traits::Error> for Error {
    fn from(e: somrl_traits::Error) -> Self {
        e.lift(Self::Traits)
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
