//! One binary soft-margin SVM, over linfa-svm.

use crate::error::{Error, Result, check_features};
use crate::params::{Kernel, SvmParams};
use crate::scaling::{Scaling, Standardizer};
use linfa::prelude::*;

/// A trained binary classifier: the soft-margin kernel SVM of Ko et al.'s eq. 6-7, solved by
/// linfa-svm's SMO, on standardized features (or as given: [`Scaling`]).
///
/// The decision value f(x) = sum_i alpha_i d_i k(x_i, x) - rho is positive on the +1 side.
///
/// ```
/// use qlearn_svm::{BinarySvm, Kernel, SvmParams};
/// let x = vec![vec![0.0, 0.0], vec![0.0, 1.0], vec![3.0, 3.0], vec![3.0, 4.0]];
/// let y = vec![false, false, true, true];
/// let svm = BinarySvm::fit(&x, &y, SvmParams::new(10.0, Kernel::Linear)?)?;
/// assert!(svm.predict(&[3.5, 3.5])?);
/// assert!(!svm.predict(&[-1.0, 0.0])?);
/// assert!(svm.decision(&[10.0, 10.0])? > 0.0);
/// assert!(svm.predict(&[1.0]).is_err()); // wrong length
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct BinarySvm {
    dim: usize,
    params: SvmParams,
    /// `None` for [`Scaling::None`].
    scaler: Option<Standardizer>,
    model: linfa_svm::Svm<f64, bool>,
}

impl BinarySvm {
    /// The largest training set: 8192 samples. linfa-svm's solver keeps the n x n kernel matrix
    /// (512 MiB at this size) and its time grows faster than n^2, so a larger set (or a saved
    /// generalizer claiming one) is refused before anything is computed.
    pub const MAX_SAMPLES: usize = 8192;

    /// Trains on `features` (equal lengths, finite: any slice of `Vec<f64>`, `[f64; N]` or
    /// `&[f64]`) with `labels` (both classes present). It
    /// costs n^2 x 8 bytes for the kernel matrix of n samples, at most
    /// [`MAX_SAMPLES`](BinarySvm::MAX_SAMPLES).
    ///
    /// # Errors
    ///
    /// [`Error::EmptyTrainingSet`] for fewer than 2 samples, [`Error::TooManySamples`] for more
    /// than [`MAX_SAMPLES`](BinarySvm::MAX_SAMPLES), [`Error::FeatureLength`] for vectors of
    /// another length than the first (or empty), [`Error::NonFinite`] for a NaN or infinite
    /// feature or features whose mean overflows `f64`, [`Error::CountMismatch`] for another
    /// number of labels than samples, [`Error::SingleClass`] when every label is the same, and
    /// [`Error::Solver`] when the solver fails.
    pub fn fit<F: AsRef<[f64]>>(
        features: &[F],
        labels: &[bool],
        params: SvmParams,
    ) -> Result<Self> {
        let dim = check_features(features, 2)?;
        if labels.len() != features.len() {
            return Err(Error::CountMismatch {
                what: "labels",
                expected: features.len(),
                found: labels.len(),
            });
        }
        if labels.iter().all(|l| *l == labels[0]) {
            return Err(Error::SingleClass {
                n: labels.len(),
                label: labels[0],
            });
        }
        let scaler = match params.scaling() {
            Scaling::Standardize => Some(Standardizer::fit(features)?),
            Scaling::None => None,
        };
        let flat: Vec<f64> = features
            .iter()
            .flat_map(|f| scaled(scaler.as_ref(), f.as_ref()))
            .collect();
        let records = ndarray::Array2::from_shape_vec((features.len(), dim), flat)
            .map_err(|e| Error::Solver(e.to_string()))?;
        let targets = ndarray::Array1::from_vec(labels.to_vec());
        let data = linfa::Dataset::new(records, targets);
        let base = linfa_svm::Svm::<f64, bool>::params().pos_neg_weights(params.c(), params.c());
        let configured = match params.kernel() {
            Kernel::Rbf { gamma } => base.gaussian_kernel(1.0 / gamma),
            Kernel::Linear => base.linear_kernel(),
        };
        let model = configured
            .fit(&data)
            .map_err(|e| Error::Solver(e.to_string()))?;
        Ok(Self {
            dim,
            params,
            scaler,
            model,
        })
    }

    /// The feature dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The parameters it was trained with.
    pub fn params(&self) -> SvmParams {
        self.params
    }

    /// The number of support vectors.
    pub fn n_support(&self) -> usize {
        self.model.nsupport()
    }

    fn check(&self, x: &[f64]) -> Result<()> {
        if x.len() != self.dim {
            return Err(Error::FeatureLength {
                index: 0,
                expected: self.dim,
                found: x.len(),
            });
        }
        finite_query(x)
    }

    /// The decision value f(x): positive for the +1 class, its size the confidence.
    ///
    /// # Errors
    ///
    /// [`Error::FeatureLength`] for a vector of another length than the training features,
    /// [`Error::NonFinite`] for a NaN or infinite feature, or when x lies so far from the
    /// training data (near f64::MAX in standardized units) that f(x) is not finite.
    pub fn decision(&self, x: &[f64]) -> Result<f64> {
        self.check(x)?;
        let z = ndarray::Array1::from_vec(scaled(self.scaler.as_ref(), x));
        let f = self.model.weighted_sum(&z) - self.model.rho;
        Ok(somrl_traits::param::finite_value(
            "decision value at the feature vector",
            f,
        )?)
    }

    /// Whether x falls on the +1 side (f(x) >= 0).
    ///
    /// # Errors
    ///
    /// As [`decision`](BinarySvm::decision).
    pub fn predict(&self, x: &[f64]) -> Result<bool> {
        Ok(self.decision(x)? >= 0.0)
    }
}

/// `x` scaled by `scaler`, or as it is without one.
fn scaled(scaler: Option<&Standardizer>, x: &[f64]) -> Vec<f64> {
    scaler.map_or_else(|| x.to_vec(), |s| s.apply(x))
}

/// A query vector's components are finite (the error names the component).
pub(crate) fn finite_query(x: &[f64]) -> Result<()> {
    Ok(somrl_traits::param::all_finite("feature vector", x)?)
}
