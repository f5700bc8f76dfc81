//! Model selection: k-fold cross-validation and the choice of C and the kernel width.

use crate::builder::check_folds;
use crate::error::{Error, Result};
use crate::{Generalizer, GeneralizerParams, Kernel, SvmParams, TrainingSet};
use rand::Rng;
use rand::seq::SliceRandom;
use somrl_traits::{ActionValues, InvalidParameter, param};

/// What cross-validation measures on the held-out states, and so what
/// [`GeneralizerParams::choose`] maximizes.
///
/// `LabelAgreement` rewards a model for any +1 action, so under a label rule that marks many
/// actions good the smoothest model scores best even where its policy fails;
/// `GreedyAgreement` asks for one of the table's own greedy actions, optionally trusting most
/// the states visited most; `Regret` counts each mistake by what the table says it costs.
///
/// None of them measures the policy itself. In the Ko world (exploring starts, 10 seeds, C in
/// {1, 10, 100, 1000} x gamma in {0.5, 2, 5, 20, 50}; `cargo run --release --example ko_svm --
/// --protocol exploring-starts --selection`) the models they chose reached the goal from
/// random starts 79.8% (label agreement; greedy agreement is the same under
/// [`LabelRule::Greedy`](crate::LabelRule::Greedy)), 76.1% (greedy agreement, visit-weighted)
/// and 84.4% (regret) of the time on average, against 97.5% for the hand-picked C = 100,
/// gamma = 20 and 97.6% for the choice by a rollout score ([`GeneralizerParams::choose_by`]
/// with the success from 30 other random starts). When the policy can be run, choose by
/// running it.
///
/// ```
/// use qlearn_svm::Selection;
/// assert_eq!(Selection::default(), Selection::LabelAgreement);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Selection {
    /// The fraction of held-out states whose best action by the SVMs has the +1 label (by the
    /// label rule): the only criterion before this option, and the default.
    #[default]
    LabelAgreement,
    /// The fraction of held-out states, each weighted by its visit count
    /// ([`TrainingSet::with_visits`]; 1 each without counts), where the SVMs' best action is a
    /// greedy action of the table (one of highest Q-value; for a set made from labels, a +1
    /// label).
    GreedyAgreement,
    /// Minus the mean held-out regret, each state weighted as in `GreedyAgreement`: how much
    /// less the table values the SVMs' best action than its own best, max_a Q(s, a) - Q(s,
    /// a_svm) (0 at best), so that a wrong action costs what the table says it costs; for a set
    /// made from labels, 1 for a -1 action and 0 for a +1 action.
    Regret,
}

/// The result of a search over C and gamma.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct CvChoice {
    /// The best parameters (the searched ones with the best C and gamma).
    pub params: GeneralizerParams,
    /// Their score: the held-out criterion of [`Selection`], or the user's score of
    /// [`GeneralizerParams::choose_by`].
    pub score: f64,
}

impl GeneralizerParams {
    /// The held-out score of these parameters by the [`Selection`] criterion, by k-fold
    /// cross-validation (`folds`, at most the number of states): the states are shuffled with
    /// `rng`, split into k folds, each fold predicted by a generalizer trained on the others.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyTrainingSet`] for fewer than 2 states, [`Error::InvalidParameter`] for more
    /// folds than states; the errors of training a generalizer on a fold.
    pub fn cross_validate<R: Rng + ?Sized>(&self, data: &TrainingSet, rng: &mut R) -> Result<f64> {
        let n = data.len();
        if n < 2 {
            return Err(Error::EmptyTrainingSet { needed: 2 });
        }
        let k = check_folds(self.folds(), n)?;
        let labels = data.labels(self.rule())?;
        // Whether a held-out prediction is right, and the state's weight.
        let truth = match self.selection() {
            Selection::LabelAgreement => labels.clone(),
            Selection::GreedyAgreement | Selection::Regret => data.greedy_actions()?,
        };
        let weight = |i: usize| match self.selection() {
            Selection::LabelAgreement => 1,
            Selection::GreedyAgreement | Selection::Regret => u128::from(data.weight(i)),
        };
        let features = data.features();
        let mut order: Vec<usize> = (0..n).collect();
        order.shuffle(rng);
        let (mut good, mut total, mut regret) = (0u128, 0u128, 0.0f64);
        for fold in 0..k {
            let held: Vec<usize> = order.iter().copied().skip(fold).step_by(k).collect();
            let train: Vec<usize> = order
                .iter()
                .copied()
                .filter(|i| !held.contains(i))
                .collect();
            let g = Generalizer::from_training(
                train.iter().map(|i| features[*i].clone()).collect(),
                train.iter().map(|i| labels[*i].clone()).collect(),
                self.rule(),
                self.svm(),
            )?;
            for i in held {
                let a = g.greedy(features[i].as_slice())?.index();
                if truth[i][a] {
                    good += weight(i);
                }
                total += weight(i);
                regret += weight(i) as f64 * data.regret(i, a);
            }
        }
        // `with_visits` refuses all-zero counts, and every state is held out once.
        Ok(match self.selection() {
            Selection::Regret => -regret.min(f64::MAX) / total as f64,
            _ => good as f64 / total as f64,
        })
    }

    /// The best of every combination of `cs` and `gammas` (an RBF kernel; the other parameters
    /// as they are) by [`cross_validate`](Self::cross_validate), drawing the folds anew for each
    /// combination; ties go to the first in the order given.
    ///
    /// ```
    /// use qlearn_svm::{Generalizer, Selection, TrainingSet};
    /// use rand::SeedableRng;
    /// let features: Vec<[f64; 1]> = (0..10).map(|i| [i as f64]).collect();
    /// let labels: Vec<[bool; 2]> = (0..10).map(|i| [i < 5, i >= 5]).collect();
    /// let data = TrainingSet::from_labels(&features, &labels)?;
    /// let params = Generalizer::builder().selection(Selection::LabelAgreement).build()?;
    /// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    /// let best = params.choose(&data, &[1.0, 100.0], &[0.1, 1.0], &mut rng)?;
    /// assert!(best.score >= 0.8, "{}", best.score);
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for an invalid C or gamma or none of either, and the errors of
    /// [`cross_validate`](Self::cross_validate).
    pub fn choose<R: Rng + ?Sized>(
        &self,
        data: &TrainingSet,
        cs: &[f64],
        gammas: &[f64],
        rng: &mut R,
    ) -> Result<CvChoice> {
        self.search(cs, gammas, |p| p.cross_validate(data, rng))
    }

    /// The best of every combination of `cs` and `gammas` by a score of the user's, e.g. the
    /// success rate of the generalized policy in rollouts: each combination is fitted on all
    /// of `data` and given to `score`; the highest score wins, ties go to the first.
    ///
    /// ```
    /// use qlearn_svm::{Generalizer, TrainingSet};
    /// use somrl_traits::ActionValues;
    /// let features: Vec<[f64; 1]> = (0..10).map(|i| [i as f64]).collect();
    /// let labels: Vec<[bool; 2]> = (0..10).map(|i| [i < 5, i >= 5]).collect();
    /// let data = TrainingSet::from_labels(&features, &labels)?;
    /// // Score: right answers at points between the training states.
    /// let best = Generalizer::builder().build()?.choose_by(&data, &[1.0, 10.0], &[0.5, 5.0], |g| {
    ///     let right = (0..9).filter(|i| g.greedy(&[*i as f64 + 0.5][..]).is_ok_and(|a| a.index() == usize::from(*i >= 5))).count();
    ///     Ok(right as f64)
    /// })?;
    /// assert_eq!(best.score, 9.0);
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`choose`](Self::choose), the errors of fitting and of `score`, and
    /// [`Error::NonFinite`] for a score that is NaN or infinite.
    pub fn choose_by(
        &self,
        data: &TrainingSet,
        cs: &[f64],
        gammas: &[f64],
        mut score: impl FnMut(&Generalizer) -> Result<f64>,
    ) -> Result<CvChoice> {
        self.search(cs, gammas, |p| {
            let s = score(&p.fit(data)?)?;
            Ok(param::finite_value("score", s)?)
        })
    }

    /// The grid search behind `choose` and `choose_by`.
    fn search(
        &self,
        cs: &[f64],
        gammas: &[f64],
        mut score: impl FnMut(&GeneralizerParams) -> Result<f64>,
    ) -> Result<CvChoice> {
        let mut best: Option<CvChoice> = None;
        for &c in cs {
            for &gamma in gammas {
                let svm =
                    SvmParams::new(c, Kernel::Rbf { gamma })?.with_scaling(self.svm().scaling());
                let params = self.with_svm(svm);
                let s = score(&params)?;
                if best.is_none_or(|b| s > b.score) {
                    best = Some(CvChoice { params, score: s });
                }
            }
        }
        best.ok_or_else(|| {
            InvalidParameter::new(
                "cs x gammas",
                0.0,
                "at least one value of C and one of gamma",
            )
            .into()
        })
    }
}
