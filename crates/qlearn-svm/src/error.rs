//! The error type of this crate.

use somrl_traits::NonFinite;

/// Everything that can go wrong in qlearn-svm. Every variant says what was wrong and what was
/// expected.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// No training samples.
    #[error("empty training set: expected at least {needed} samples")]
    EmptyTrainingSet {
        /// How many the operation needs.
        needed: usize,
    },
    /// Every label of a binary problem the same.
    #[error("all {n} training labels are {label}: an SVM needs samples of both classes")]
    SingleClass {
        /// The samples.
        n: usize,
        /// Their one label.
        label: bool,
    },
    /// Feature vectors of different lengths.
    #[error("feature vector {index} has length {found}: expected {expected}")]
    FeatureLength {
        /// The offending vector.
        index: usize,
        /// The expected length.
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// A row of labels with another number of labels than the first row.
    #[error("label row {index} has {found} labels: expected {expected}, one per action")]
    LabelLength {
        /// The offending row.
        index: usize,
        /// The first row's length (at least 1).
        expected: usize,
        /// Its length.
        found: usize,
    },
    /// More training samples than the solver takes.
    #[error(
        "{n} training samples: expected at most BinarySvm::MAX_SAMPLES = {max} (the solver keeps \
         an n x n kernel matrix)"
    )]
    TooManySamples {
        /// The samples given.
        n: usize,
        /// The limit.
        max: usize,
    },
    /// A NaN or infinite feature, Q-value or reward.
    #[error(transparent)]
    NonFinite(#[from] somrl_traits::NonFinite),
    /// A parameter out of its range.
    #[error(transparent)]
    InvalidParameter(#[from] somrl_traits::InvalidParameter),
    /// Labels or features that do not match in number.
    #[error("{what}: {found} given for {expected} samples")]
    CountMismatch {
        /// What does not match.
        what: &'static str,
        /// How many there should be.
        expected: usize,
        /// How many there are.
        found: usize,
    },
    /// An action index beyond the generalizer.
    #[error("action {action} is out of range: there are {n_actions} actions")]
    ActionOutOfRange {
        /// The index given.
        action: usize,
        /// Actions.
        n_actions: usize,
    },
    /// A state the encoder has never seen.
    #[error("cell {cell} was never visited: it has no state yet")]
    UnknownState {
        /// The cell.
        cell: usize,
    },
    /// The SVM solver failed.
    #[error("SVM solver: {0}")]
    Solver(String),
    /// An error from qlearn.
    #[error(transparent)]
    Qlearn(#[from] qlearn::Error),
    /// An error from robot-model.
    #[error(transparent)]
    Robot(#[from] robot_model::Error),
}

/// `Result` with this crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks a set of feature vectors: at least `needed`, at most
/// [`BinarySvm::MAX_SAMPLES`](crate::BinarySvm::MAX_SAMPLES), equal lengths (at least 1), finite.
pub(crate) fn check_features<F: AsRef<[f64]>>(features: &[F], needed: usize) -> Result<usize> {
    if features.len() < needed.max(1) {
        return Err(Error::EmptyTrainingSet {
            needed: needed.max(1),
        });
    }
    let max = crate::BinarySvm::MAX_SAMPLES;
    if features.len() > max {
        return Err(Error::TooManySamples {
            n: features.len(),
            max,
        });
    }
    let dim = features[0].as_ref().len();
    for (i, f) in features.iter().enumerate() {
        let f = f.as_ref();
        if f.len() != dim || dim == 0 {
            return Err(Error::FeatureLength {
                index: i,
                expected: dim.max(1),
                found: f.len(),
            });
        }
        if let Some(v) = f.iter().find(|v| !v.is_finite()) {
            return Err(NonFinite::at("feature vector", i, *v).into());
        }
    }
    Ok(dim)
}

/// Checks labels against `n_samples` samples: one row per sample, every row as long as the first
/// (at least 1 label: one per action). Returns the number of actions.
pub(crate) fn check_labels<L: AsRef<[bool]>>(labels: &[L], n_samples: usize) -> Result<usize> {
    if labels.len() != n_samples {
        return Err(Error::CountMismatch {
            what: "label rows",
            expected: n_samples,
            found: labels.len(),
        });
    }
    let n_actions = labels.first().map_or(0, |l| l.as_ref().len());
    for (index, row) in labels.iter().enumerate() {
        let row = row.as_ref();
        if row.len() != n_actions || row.is_empty() {
            return Err(Error::LabelLength {
                index,
                expected: n_actions.max(1),
                found: row.len(),
            });
        }
    }
    Ok(n_actions)
}
