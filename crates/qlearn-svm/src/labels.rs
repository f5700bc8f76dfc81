//! Labels from a Q-table: which actions are good in which state.

use crate::error::Result;
use somrl_traits::param;

/// How a state's Q-values become +1 / -1 labels per action (the paper does not say).
///
/// - [`LabelRule::Greedy`]: +1 for the action(s) of highest value, -1 elsewhere.
/// - [`LabelRule::Margin`]: +1 for every action within `margin` (>= 0) of the best.
/// - [`LabelRule::RelativeMargin`]: +1 for every action within `fraction` (in [0, 1]) of the
///   state's range of values below the best.
///
/// ```
/// use qlearn_svm::LabelRule;
/// let q = [1.0, 0.95, 0.2];
/// assert_eq!(LabelRule::Greedy.labels(&q)?, vec![true, false, false]);
/// assert_eq!(LabelRule::Margin(0.1).labels(&q)?, vec![true, true, false]);
/// assert_eq!(LabelRule::RelativeMargin(0.1).labels(&q)?, vec![true, true, false]);
/// assert!(LabelRule::Margin(-1.0).labels(&q).is_err());
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LabelRule {
    /// The greedy action(s) only (the default).
    #[default]
    Greedy,
    /// Within an absolute margin of the best.
    Margin(#[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))] f64),
    /// Within a fraction of the state's value range of the best.
    RelativeMargin(
        #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))] f64,
    ),
}

impl LabelRule {
    /// The labels of one state's action values (finite).
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`](crate::Error::NonFinite) for a NaN or infinite value,
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a margin
    /// that is negative or not finite or a fraction outside [0, 1].
    pub fn labels(&self, q: &[f64]) -> Result<Vec<bool>> {
        param::all_finite("Q-value", q)?;
        self.check()?;
        let best = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let worst = q.iter().copied().fold(f64::INFINITY, f64::min);
        let margin = match *self {
            LabelRule::Greedy => 0.0,
            // Both parameters are in range: `check` above.
            LabelRule::Margin(m) => m,
            LabelRule::RelativeMargin(f) => {
                let range = best - worst;
                if range.is_finite() {
                    f * range
                } else {
                    // Values of both signs near f64::MAX: their range overflows (and 0 x inf is
                    // NaN, which would label every action bad); the fraction of each does not.
                    f * best - f * worst
                }
            }
        };
        Ok(q.iter().map(|v| *v >= best - margin).collect())
    }

    /// Checks the rule's parameter (also on load, where the rule is kept with a generalizer).
    pub(crate) fn check(&self) -> Result<()> {
        match *self {
            LabelRule::Margin(m) => {
                param::check(
                    "margin",
                    m,
                    m.is_finite() && m >= 0.0,
                    "a finite margin >= 0",
                )?;
            }
            LabelRule::RelativeMargin(f) => {
                param::check(
                    "fraction",
                    f,
                    (0.0..=1.0).contains(&f),
                    "a fraction in [0, 1]",
                )?;
            }
            LabelRule::Greedy => {}
        }
        Ok(())
    }
}
