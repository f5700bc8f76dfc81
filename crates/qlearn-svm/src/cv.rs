//! Choosing C and the kernel width by k-fold cross-validation.

use crate::error::{Error, Result, check_features, check_labels};
use crate::{Generalizer, LabelRule, SvmParams};
use rand::Rng;
use rand::seq::SliceRandom;

/// The result of a cross-validated search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CvChoice {
    /// The best parameters.
    pub params: SvmParams,
    /// Their mean held-out agreement: the fraction of held-out states whose best action by the
    /// SVMs has the +1 label.
    pub agreement: f64,
}

/// The held-out agreement of `params` by `k`-fold cross-validation (2 <= k <= number of states):
/// the states are shuffled with `rng`, split into k folds, each fold predicted by a generalizer
/// trained on the others.
///
/// # Errors
///
/// For the features [`Error::EmptyTrainingSet`] (fewer than 2), [`Error::TooManySamples`],
/// [`Error::FeatureLength`], [`Error::NonFinite`]; [`Error::CountMismatch`] for another number
/// of label rows than of states, [`Error::LabelLength`] for a row of another length than the
/// first; [`Error::InvalidParameter`] for `k` outside 2..=states; the errors of training a
/// generalizer on a fold.
pub fn cross_validate<R: Rng + ?Sized>(
    features: &[Vec<f64>],
    labels: &[Vec<bool>],
    rule: LabelRule,
    params: SvmParams,
    k: usize,
    rng: &mut R,
) -> Result<f64> {
    check_features(features, 2)?;
    // Every row, held out or not, is indexed by the held-out check below.
    check_labels(labels, features.len())?;
    if k < 2 || k > features.len() {
        return Err(Error::InvalidParameter {
            name: "k",
            value: k as f64,
            expected: "between 2 folds and one fold per state",
        });
    }
    let mut order: Vec<usize> = (0..features.len()).collect();
    order.shuffle(rng);
    let (mut good, mut total) = (0usize, 0usize);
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
            rule,
            params,
        )?;
        for i in held {
            use somrl_traits::ActionValues;
            let a = g.greedy(features[i].as_slice())?.index();
            good += usize::from(labels[i][a]);
            total += 1;
        }
    }
    Ok(good as f64 / total as f64)
}

/// Picks the best of every combination of `cs` and `gammas` (RBF) by `k`-fold cross-validation;
/// ties go to the first in the order given.
///
/// # Errors
///
/// [`Error::InvalidParameter`] for an invalid C or gamma or none of either, and the errors of
/// [`cross_validate`].
pub fn choose_params<R: Rng + ?Sized>(
    features: &[Vec<f64>],
    labels: &[Vec<bool>],
    rule: LabelRule,
    cs: &[f64],
    gammas: &[f64],
    k: usize,
    rng: &mut R,
) -> Result<CvChoice> {
    let mut best: Option<CvChoice> = None;
    for &c in cs {
        for &gamma in gammas {
            let params = SvmParams::new(c, crate::Kernel::Rbf { gamma })?;
            let agreement = cross_validate(features, labels, rule, params, k, rng)?;
            if best.is_none_or(|b| agreement > b.agreement) {
                best = Some(CvChoice { params, agreement });
            }
        }
    }
    best.ok_or(Error::InvalidParameter {
        name: "cs x gammas",
        value: 0.0,
        expected: "at least one value of C and one of gamma",
    })
}
