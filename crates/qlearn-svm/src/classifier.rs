//! Good and bad sensor readings (Ko et al.'s Fig. 7).

use crate::error::{Error, Result, check_features};
use crate::{BinarySvm, SvmParams};
use somrl_traits::param;

/// A classifier of sensor readings into good and bad, trained from the rewards that followed
/// them: a reading is good when its reward is at least `threshold`. Ko et al. use the collected
/// sensor data as "a standard of deciding good or bad".
///
/// ```
/// use qlearn_svm::{SensorClassifier, SvmParams};
/// // One IR reading: high (near a wall) came with bad rewards.
/// let readings: Vec<Vec<f64>> = (0..20).map(|i| vec![i as f64 * 50.0]).collect();
/// let rewards: Vec<f64> = (0..20).map(|i| if i >= 12 { -5.0 } else { -1.0 }).collect();
/// let c = SensorClassifier::fit(&readings, &rewards, -1.0, SvmParams::default())?;
/// assert!(c.is_good(&[100.0])?);
/// assert!(!c.is_good(&[900.0])?);
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct SensorClassifier {
    svm: BinarySvm,
    threshold: f64,
}

impl SensorClassifier {
    /// Trains on `readings` (equal lengths, finite; `Vec<f64>`, `[f64; N]` or `&[f64]`) and the `rewards` that followed each
    /// (finite); `threshold` (finite) splits good from bad. Both kinds must occur.
    ///
    /// # Errors
    ///
    /// The errors of [`BinarySvm::fit`] for the readings and labels; [`Error::CountMismatch`]
    /// for another number of rewards than readings, [`Error::NonFinite`] for a NaN or infinite
    /// reward, [`Error::InvalidParameter`] for a threshold that is not finite.
    pub fn fit<F: AsRef<[f64]>>(
        readings: &[F],
        rewards: &[f64],
        threshold: f64,
        params: SvmParams,
    ) -> Result<Self> {
        check_features(readings, 2)?;
        if rewards.len() != readings.len() {
            return Err(Error::CountMismatch {
                what: "rewards",
                expected: readings.len(),
                found: rewards.len(),
            });
        }
        param::all_finite("reward", rewards)?;
        param::check(
            "threshold",
            threshold,
            threshold.is_finite(),
            "a finite reward threshold",
        )?;
        let labels: Vec<bool> = rewards.iter().map(|r| *r >= threshold).collect();
        Ok(Self {
            svm: BinarySvm::fit(readings, &labels, params)?,
            threshold,
        })
    }

    /// The reward threshold.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// The decision value: positive for good readings.
    ///
    /// # Errors
    ///
    /// As [`BinarySvm::decision`].
    pub fn decision(&self, reading: &[f64]) -> Result<f64> {
        self.svm.decision(reading)
    }

    /// Whether `reading` is good.
    ///
    /// # Errors
    ///
    /// As [`BinarySvm::decision`].
    pub fn is_good(&self, reading: &[f64]) -> Result<bool> {
        self.svm.predict(reading)
    }
}
