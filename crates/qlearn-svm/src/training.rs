//! What a generalizer learns from: feature vectors with a Q-table's rows or with labels.

use crate::LabelRule;
use crate::error::{Error, Result, check_features, check_labels};
use qlearn::QTable;
use somrl_traits::{InvalidParameter, StateId, param};

/// What each training state carries besides its features.
#[derive(Debug, Clone, PartialEq)]
enum Targets {
    /// The state's Q-values, one per action: labels come from a [`LabelRule`], the greedy
    /// actions are those of highest value.
    Values(Vec<Vec<f64>>),
    /// Labels given as they are, one per action; they are also the greedy actions.
    Labels(Vec<Vec<bool>>),
}

/// The training states of a generalizer: a feature vector per state (a cell centre, a pose,
/// sensor readings) with either the state's row of a Q-table ([`from_table`]) or its good/bad
/// label per action ([`from_labels`]), and optionally how often each state was visited
/// ([`with_visits`]). Fitting, cross-validation and the choice of parameters all take one
/// ([`GeneralizerParams`](crate::GeneralizerParams)), whichever way it was made.
///
/// Features are any slice of rows: `&[Vec<f64>]`, `&[[f64; N]]`, `&[&[f64]]`.
///
/// ```
/// use qlearn::QTable;
/// use qlearn_svm::TrainingSet;
/// use somrl_traits::{ActionId, StateId};
/// let mut q = QTable::new(3, 2, 0.0)?;
/// q.set(StateId::new(2), ActionId::new(1), 1.0)?;
/// let states: Vec<StateId> = (0..3).map(StateId::new).collect();
/// let from_q = TrainingSet::from_table(&q, &states, &[[0.0], [0.5], [1.0]])?.with_visits(&[4, 1, 9])?;
/// assert_eq!((from_q.len(), from_q.dim(), from_q.n_actions()), (3, 1, 2));
/// let from_labels = TrainingSet::from_labels(&[[0.0], [1.0]], &[[true, false], [false, true]])?;
/// assert_eq!(from_labels.len(), 2);
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
///
/// [`from_table`]: TrainingSet::from_table
/// [`from_labels`]: TrainingSet::from_labels
/// [`with_visits`]: TrainingSet::with_visits
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSet {
    features: Vec<Vec<f64>>,
    targets: Targets,
    visits: Option<Vec<u64>>,
}

impl TrainingSet {
    /// The `states` of `q`, state `states[i]` at `features[i]`.
    ///
    /// # Errors
    ///
    /// [`Error::CountMismatch`] when `states` and `features` differ in number; for the features
    /// [`Error::EmptyTrainingSet`], [`Error::TooManySamples`] (more than
    /// [`BinarySvm::MAX_SAMPLES`](crate::BinarySvm::MAX_SAMPLES)), [`Error::FeatureLength`] and
    /// [`Error::NonFinite`]; [`Error::NonFinite`] for a NaN or infinite Q-value; a state beyond
    /// `q` ([`Error::Qlearn`]).
    pub fn from_table<F: AsRef<[f64]>>(
        q: &QTable,
        states: &[StateId],
        features: &[F],
    ) -> Result<Self> {
        let features = features_for(states.len(), features)?;
        let values = states
            .iter()
            .map(|s| {
                let row = q.row(*s)?;
                param::all_finite("Q-value", row)?;
                Ok(row.to_vec())
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            features,
            targets: Targets::Values(values),
            visits: None,
        })
    }

    /// States given by their features and labels: `labels[i][a]` says whether action `a` is
    /// good at `features[i]` (as [`LabelRule::labels`] gives). A generalizer fitted on them uses
    /// these labels whatever its label rule.
    ///
    /// # Errors
    ///
    /// For the features as [`from_table`](TrainingSet::from_table); [`Error::CountMismatch`] for
    /// another number of label rows than of features, [`Error::LabelLength`] for a row of
    /// another length than the first or an empty one.
    pub fn from_labels<F: AsRef<[f64]>, L: AsRef<[bool]>>(
        features: &[F],
        labels: &[L],
    ) -> Result<Self> {
        check_features(features, 1)?;
        check_labels(labels, features.len())?;
        Ok(Self {
            features: rows(features),
            targets: Targets::Labels(labels.iter().map(|l| l.as_ref().to_vec()).collect()),
            visits: None,
        })
    }

    /// The same states, with their Q-rows or labels (and visit counts), at other feature
    /// vectors, `features[i]` for state `i`: points near the training ones (off the cells'
    /// centres, a pose with noise), to measure how a generalizer does between them
    /// ([`Generalizer::agreement`](crate::Generalizer::agreement)).
    ///
    /// ```
    /// use qlearn::QTable;
    /// use qlearn_svm::TrainingSet;
    /// use somrl_traits::StateId;
    /// let q = QTable::new(2, 2, 0.0)?;
    /// let states = [StateId::new(0), StateId::new(1)];
    /// let data = TrainingSet::from_table(&q, &states, &[[0.0], [1.0]])?;
    /// let moved = data.with_features(&[[0.2], [0.8]])?;
    /// assert_eq!(moved.features(), &[vec![0.2], vec![0.8]]);
    /// assert!(data.with_features(&[[0.2]]).is_err()); // one per state
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::CountMismatch`] for another number of feature vectors than states; for the
    /// features as [`from_table`](TrainingSet::from_table).
    pub fn with_features<F: AsRef<[f64]>>(&self, features: &[F]) -> Result<Self> {
        let features = features_for(self.len(), features)?;
        Ok(Self {
            features,
            ..self.clone()
        })
    }

    /// The same states, each weighted by how often it was visited (`visits[i]` for state `i`)
    /// in [`Selection::GreedyAgreement`](crate::Selection::GreedyAgreement) and
    /// [`Selection::Regret`](crate::Selection::Regret): a state seen once
    /// has a Q-row that says little, one seen a thousand times a row to trust.
    ///
    /// # Errors
    ///
    /// [`Error::CountMismatch`] for another number of counts than states,
    /// [`Error::InvalidParameter`] when every count is 0.
    pub fn with_visits(self, visits: &[u64]) -> Result<Self> {
        if visits.len() != self.len() {
            return Err(Error::CountMismatch {
                what: "visit counts",
                expected: self.len(),
                found: visits.len(),
            });
        }
        if visits.iter().all(|v| *v == 0) {
            return Err(InvalidParameter::new("visits", 0.0, "at least one visited state").into());
        }
        Ok(Self {
            visits: Some(visits.to_vec()),
            ..self
        })
    }

    /// The number of states.
    pub fn len(&self) -> usize {
        self.features.len()
    }

    /// Never true: a training set holds at least one state (the constructors check it).
    pub fn is_empty(&self) -> bool {
        self.features.is_empty()
    }

    /// The feature dimension.
    pub fn dim(&self) -> usize {
        self.features[0].len()
    }

    /// The number of actions.
    pub fn n_actions(&self) -> usize {
        match &self.targets {
            Targets::Values(v) => v[0].len(),
            Targets::Labels(l) => l[0].len(),
        }
    }

    /// The feature vectors.
    pub fn features(&self) -> &[Vec<f64>] {
        &self.features
    }

    /// The visit counts, if given.
    pub fn visits(&self) -> Option<&[u64]> {
        self.visits.as_deref()
    }

    /// Each state's labels: by `rule` from Q-values, or as given.
    pub(crate) fn labels(&self, rule: LabelRule) -> Result<Vec<Vec<bool>>> {
        match &self.targets {
            Targets::Values(v) => v.iter().map(|row| rule.labels(row)).collect(),
            Targets::Labels(l) => Ok(l.clone()),
        }
    }

    /// Each state's greedy actions: those of highest Q-value (all of a tie), or the +1 labels.
    pub(crate) fn greedy_actions(&self) -> Result<Vec<Vec<bool>>> {
        self.labels(LabelRule::Greedy)
    }

    /// How much less state `i`'s table values action `a` than its best action (0 for a greedy
    /// action); for a set made from labels, 0 for a +1 label and 1 for a -1 label.
    pub(crate) fn regret(&self, i: usize, a: usize) -> f64 {
        match &self.targets {
            Targets::Values(v) => {
                let best = v[i].iter().copied().fold(f64::NEG_INFINITY, f64::max);
                // Finite values of both signs near f64::MAX: the difference may overflow.
                (best - v[i][a]).min(f64::MAX)
            }
            Targets::Labels(l) => f64::from(u8::from(!l[i][a])),
        }
    }

    /// The weight of state `i` in the greedy agreement: its visits, or 1 without counts.
    pub(crate) fn weight(&self, i: usize) -> u64 {
        self.visits.as_ref().map_or(1, |v| v[i])
    }
}

fn rows<F: AsRef<[f64]>>(features: &[F]) -> Vec<Vec<f64>> {
    features.iter().map(|f| f.as_ref().to_vec()).collect()
}

/// One feature vector per state, `n` states: checked ([`check_features`]) and copied.
fn features_for<F: AsRef<[f64]>>(n: usize, features: &[F]) -> Result<Vec<Vec<f64>>> {
    if features.len() != n {
        return Err(Error::CountMismatch {
            what: "feature vectors",
            expected: n,
            found: features.len(),
        });
    }
    check_features(features, 1)?;
    Ok(rows(features))
}
