//! One SVM per action: a tabular policy made continuous.

#[cfg(doc)]
use crate::GeneralizerParams;
use crate::TrainingSet;
use crate::error::{Error, Result, check_features, check_labels};
use crate::svm::finite_query;
use crate::{BinarySvm, GeneralizerBuilder, LabelRule, SvmParams};
use somrl_traits::{ActionId, ActionValues};

/// What decides an action's preference: an SVM, or, when every training state gave the action
/// the same label, that label everywhere (an SVM needs both classes).
#[derive(Debug, Clone)]
enum ActionModel {
    Svm(Box<BinarySvm>),
    Constant(bool),
}

/// Ko et al.'s generalization: from a Q-table and a feature vector per state (a cell centre, a
/// pose, sensor readings), one soft-margin kernel SVM per action, trained to tell the states
/// where the action is good (+1 by a [`LabelRule`]) from the rest. Its decision values are action
/// preferences at any point of the continuous feature space; the best action is the one of
/// highest decision value (ties: the lowest index).
///
/// An action labelled the same in every training state gets a constant preference (+1 or -1)
/// instead of an SVM; [`constant_actions`](Generalizer::constant_actions) lists them.
///
/// Implements [`ActionValues`] over `[f64]` feature vectors, so policies and evaluations work on it
/// as on a table.
///
/// Made by [`GeneralizerParams::fit`] from a [`TrainingSet`] ([`Generalizer::builder`] for the
/// parameters).
///
/// ```
/// use qlearn::QTable;
/// use qlearn_svm::{Generalizer, TrainingSet};
/// use somrl_traits::{ActionId, ActionValues, StateId};
/// // A line of 6 states: action 1 (right) is best left of the middle, action 0 right of it.
/// let mut q = QTable::new(6, 2, 0.0)?;
/// for s in 0..6 {
///     q.set(StateId::new(s), ActionId::new(if s < 3 { 1 } else { 0 }), 1.0)?;
/// }
/// let features: Vec<Vec<f64>> = (0..6).map(|s| vec![s as f64]).collect();
/// let states: Vec<StateId> = (0..6).map(StateId::new).collect();
/// let data = TrainingSet::from_table(&q, &states, &features)?;
/// let g = Generalizer::builder().build()?.fit(&data)?;
/// assert_eq!(g.greedy(&[0.7][..])?, ActionId::new(1)); // between states 0 and 1
/// assert_eq!(g.greedy(&[4.4][..])?, ActionId::new(0));
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Generalizer {
    dim: usize,
    params: SvmParams,
    rule: LabelRule,
    models: Vec<ActionModel>,
    training: (Vec<Vec<f64>>, Vec<Vec<bool>>),
}

impl Generalizer {
    /// The parameters, to be set one by one and checked at
    /// [`build`](GeneralizerBuilder::build); the checked [`GeneralizerParams`] then fit a
    /// generalizer, cross-validate and choose C and gamma from a [`TrainingSet`].
    ///
    /// ```
    /// use qlearn_svm::{Generalizer, Kernel};
    /// let params = Generalizer::builder().c(100.0).kernel(Kernel::Linear).build()?;
    /// assert_eq!(params.svm().kernel(), Kernel::Linear);
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    pub fn builder() -> GeneralizerBuilder {
        GeneralizerBuilder::default()
    }

    /// Trains on features with per-state, per-action labels (as [`LabelRule::labels`] gives);
    /// `rule` is kept to be reported and saved.
    fn fit_labels(
        features: Vec<Vec<f64>>,
        labels: Vec<Vec<bool>>,
        rule: LabelRule,
        params: SvmParams,
    ) -> Result<Self> {
        rule.check()?;
        let dim = check_features(&features, 1)?;
        let n_actions = check_labels(&labels, features.len())?;
        let models = (0..n_actions)
            .map(|a| {
                let y: Vec<bool> = labels.iter().map(|l| l[a]).collect();
                if y.iter().all(|v| *v == y[0]) {
                    Ok(ActionModel::Constant(y[0]))
                } else {
                    BinarySvm::fit(&features, &y, params).map(|m| ActionModel::Svm(Box::new(m)))
                }
            })
            .collect::<Result<_>>()?;
        Ok(Self {
            dim,
            params,
            rule,
            models,
            training: (features, labels),
        })
    }

    /// The feature dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The label rule it was trained with.
    pub fn rule(&self) -> LabelRule {
        self.rule
    }

    /// The SVM parameters.
    pub fn params(&self) -> SvmParams {
        self.params
    }

    /// The actions with a constant preference (labelled the same everywhere).
    pub fn constant_actions(&self) -> Vec<ActionId> {
        self.models
            .iter()
            .enumerate()
            .filter(|(_, m)| matches!(m, ActionModel::Constant(_)))
            .map(|(a, _)| ActionId::new(a))
            .collect()
    }

    /// The decision value of every action at `x` (one per action).
    ///
    /// # Errors
    ///
    /// As [`value`](ActionValues::value): a feature vector of another length, non-finite
    /// features or decision values.
    pub fn decisions(&self, x: &[f64]) -> Result<Vec<f64>> {
        (0..self.models.len())
            .map(|a| self.value(x, ActionId::new(a)))
            .collect()
    }

    /// The fraction of the training states whose best action by the SVMs has the +1 label.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] when a decision value at a training state is not finite.
    pub fn training_agreement(&self) -> Result<f64> {
        let (features, labels) = &self.training;
        self.agreement_of(features, labels)
    }

    /// The fraction of the states of `data` whose best action by the SVMs, at the state's
    /// features, is good there by `rule` (or by `data`'s labels, if it has labels rather than
    /// Q-rows): [`training_agreement`](Self::training_agreement) on other states or points,
    /// e.g. held out, or off the training points ([`TrainingSet::with_features`]). A looser
    /// `rule` than the training one (a margin) accepts any of several nearly best actions.
    ///
    /// ```
    /// use qlearn::QTable;
    /// use qlearn_svm::{Generalizer, LabelRule, TrainingSet};
    /// use somrl_traits::{ActionId, StateId};
    /// // A line of 6 states: action 1 is best left of the middle, action 0 right of it.
    /// let mut q = QTable::new(6, 2, 0.0)?;
    /// for s in 0..6 {
    ///     q.set(StateId::new(s), ActionId::new(usize::from(s < 3)), 1.0)?;
    /// }
    /// let states: Vec<StateId> = (0..6).map(StateId::new).collect();
    /// let centres: Vec<[f64; 1]> = (0..6).map(|s| [s as f64]).collect();
    /// let data = TrainingSet::from_table(&q, &states, &centres)?;
    /// let g = Generalizer::builder().fit(&data)?;
    /// let off: Vec<[f64; 1]> = (0..6).map(|s| [s as f64 + 0.2]).collect();
    /// assert_eq!(g.agreement(&data.with_features(&off)?, LabelRule::Greedy)?, 1.0);
    /// // Every state's best action is also within 1.0 of the best.
    /// assert_eq!(g.agreement(&data, LabelRule::Margin(1.0))?, 1.0);
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a rule's margin or fraction out of range;
    /// [`Error::FeatureLength`] when `data`'s features are not of the generalizer's dimension;
    /// [`Error::NonFinite`] when a decision value there is not finite.
    pub fn agreement(&self, data: &TrainingSet, rule: LabelRule) -> Result<f64> {
        rule.check()?;
        self.agreement_of(data.features(), &data.labels(rule)?)
    }

    /// The fraction of `features` whose best action has the +1 label in `labels`.
    fn agreement_of(&self, features: &[Vec<f64>], labels: &[Vec<bool>]) -> Result<f64> {
        let mut good = 0;
        for (f, l) in features.iter().zip(labels) {
            let a = self.greedy(f.as_slice())?.index();
            if l.get(a).copied().unwrap_or(false) {
                good += 1;
            }
        }
        Ok(good as f64 / features.len().max(1) as f64)
    }

    /// The features and labels it was trained on.
    #[cfg(feature = "serde")]
    pub(crate) fn training(&self) -> &(Vec<Vec<f64>>, Vec<Vec<bool>>) {
        &self.training
    }

    pub(crate) fn from_training(
        features: Vec<Vec<f64>>,
        labels: Vec<Vec<bool>>,
        rule: LabelRule,
        params: SvmParams,
    ) -> Result<Self> {
        Self::fit_labels(features, labels, rule, params)
    }
}

impl ActionValues<[f64]> for Generalizer {
    type Error = Error;

    fn n_actions(&self) -> usize {
        self.models.len()
    }

    /// The decision value of `action` at `state` (constant actions: +1 or -1).
    fn value(&self, state: &[f64], action: ActionId) -> Result<f64> {
        if state.len() != self.dim {
            return Err(Error::FeatureLength {
                index: 0,
                expected: self.dim,
                found: state.len(),
            });
        }
        // The SVMs check this too; a constant action must not answer for a NaN either.
        finite_query(state)?;
        match self.models.get(action.index()) {
            Some(ActionModel::Svm(m)) => m.decision(state),
            Some(ActionModel::Constant(l)) => Ok(if *l { 1.0 } else { -1.0 }),
            None => Err(Error::ActionOutOfRange {
                action: action.index(),
                n_actions: self.models.len(),
            }),
        }
    }
}
