//! The error type of this crate.

/// Everything that can go wrong in vsam. Every variant says what was wrong and what was expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A state index beyond the model.
    #[error("state {state} is out of range: the model has {n_states} states")]
    StateOutOfRange {
        /// The index given.
        state: usize,
        /// States in the model.
        n_states: usize,
    },
    /// An action index beyond the model.
    #[error("action {action} is out of range: the model has {n_actions} actions")]
    ActionOutOfRange {
        /// The index given.
        action: usize,
        /// Actions in the model.
        n_actions: usize,
    },
    /// A parameter out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// A NaN or infinite input value (a reward, a probability).
    #[error(transparent)]
    NonFinite(#[from] somrl_traits::NonFinite),
    /// Outcome probabilities of a pair that do not sum to one.
    #[error(
        "the probabilities of state {state}, action {action} sum to {sum}: expected 1 (within 1e-9)"
    )]
    ProbabilitiesDoNotSumToOne {
        /// The state.
        state: usize,
        /// The action.
        action: usize,
        /// Their sum.
        sum: f64,
    },
    /// A model with zero states or actions.
    #[error(
        "a model needs at least one state and one action, and to fit in memory: got {n_states} x {n_actions}"
    )]
    EmptyModel {
        /// States asked for.
        n_states: usize,
        /// Actions asked for.
        n_actions: usize,
    },
    /// A count that would pass `u64::MAX`: the map has counted all the transitions it can.
    #[error(
        "recording one more transition would overflow the {what} (at most u64::MAX = 18446744073709551615)"
    )]
    CountOverflow {
        /// The count that is full.
        what: &'static str,
    },
    /// A sum of finite rewards that would overflow to an infinity: the map sums each pair's
    /// rewards (and each state's arrival rewards), and rewards of the size of `f64::MAX` do not
    /// fit a sum.
    #[error(
        "recording reward {reward} for state {state}, action {action} -> state {next} would overflow a reward sum ({sum} + {reward} is not finite): expected sums within +-f64::MAX"
    )]
    RewardSumOverflow {
        /// The state.
        state: usize,
        /// The action.
        action: usize,
        /// The next state.
        next: usize,
        /// The sum before the reward.
        sum: f64,
        /// The reward.
        reward: f64,
    },
    /// Parts of a loaded map or model that disagree with each other (a corrupted or crafted
    /// file): lengths that do not match the declared sizes, counts that do not add up.
    #[error("inconsistent {what}: found {found}, expected {expected}")]
    Inconsistent {
        /// What disagrees.
        what: &'static str,
        /// What the data holds.
        found: String,
        /// What it must be.
        expected: String,
    },
    /// A planner that reached its stated work limit before its tolerance (policy iteration's
    /// iterations or evaluation sweeps).
    #[error(
        "{what} did not converge within {limit} {unit}: the last largest change was {last_max_change}, expected below the tolerance"
    )]
    NotConverged {
        /// The planner.
        what: &'static str,
        /// The limit reached.
        limit: u64,
        /// What the limit counts ("iterations", "evaluation sweeps").
        unit: &'static str,
        /// The largest change of a state value in the last sweep.
        last_max_change: f64,
    },
    /// Nothing recorded or known to learn from.
    #[error("no transitions to learn from: {0}")]
    NothingToLearn(&'static str),
    /// An error from the state encoder.
    #[error("state encoder: {0}")]
    Encoder(Box<dyn std::error::Error + Send + Sync>),
    /// An error from the policy.
    #[error("policy: {0}")]
    Policy(Box<dyn std::error::Error + Send + Sync>),
    /// An error from the environment.
    #[error("environment: {0}")]
    Environment(Box<dyn std::error::Error + Send + Sync>),
    /// An error from qlearn (a table, a policy).
    #[error(transparent)]
    Qlearn(#[from] qlearn::Error),
    /// Any other error of somrl-traits (its parameter and non-finite errors become
    /// [`Error::InvalidParameter`] and [`Error::NonFinite`], see the `From` impl).
    #[error(transparent)]
    Traits(somrl_traits::Error),
}

/// An error of somrl-traits (a schedule's, say): its parameter and non-finite errors become this
/// crate's [`Error::InvalidParameter`] and [`Error::NonFinite`], anything else [`Error::Traits`].
///
/// ```
/// use vsam::Error;
/// let e: Error = somrl_traits::Constant::new(-1.0).unwrap_err().into();
/// assert!(matches!(e, Error::InvalidParameter(p) if p.name == "value"));
/// ```
impl From<somrl_traits::Error> for Error {
    fn from(e: somrl_traits::Error) -> Self {
        e.lift(Self::Traits)
    }
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
