//! Summary statistics of repeated runs.

use serde::Serialize;

/// The paper's table layout for one controller (or any set of totals), plus a 95% confidence
/// interval of the mean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Number of runs.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub sd: f64,
    /// Median.
    pub median: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Half-width of the 95% confidence interval of the mean (Student's t).
    pub ci95: f64,
}

impl Summary {
    /// The summary of `values` (at least one).
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        assert!(n > 0, "a summary needs at least one value");
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        let ci95 = if n > 1 {
            t_975(n - 1) * sd / (n as f64).sqrt()
        } else {
            f64::NAN
        };
        Self {
            n,
            mean,
            sd,
            median,
            min: sorted[0],
            max: sorted[n - 1],
            ci95,
        }
    }
}

impl Summary {
    /// "mean [low, high]", the 95% interval of the mean, with `decimals` decimals (the mean
    /// alone for a single value).
    pub fn mean_ci(&self, decimals: usize) -> String {
        if self.ci95.is_finite() {
            format!(
                "{:.d$} [{:.d$}, {:.d$}]",
                self.mean,
                self.mean - self.ci95,
                self.mean + self.ci95,
                d = decimals
            )
        } else {
            format!("{:.d$}", self.mean, d = decimals)
        }
    }
}

/// The 97.5% quantile of Student's t with `df` degrees of freedom (exact table to 30, then the
/// Cornish-Fisher expansion, within 1e-3).
pub fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    if (1..=30).contains(&df) {
        return TABLE[df - 1];
    }
    let z: f64 = 1.959_964;
    let d = df.max(1) as f64;
    z + (z.powi(3) + z) / (4.0 * d)
        + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * d * d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_by_hand() {
        let s = Summary::of(&[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(
            (s.n, s.mean, s.median, s.min, s.max),
            (4, 2.5, 2.5, 1.0, 4.0)
        );
        assert!((s.sd - 1.290_994).abs() < 1e-6);
        assert!((s.ci95 - 3.182 * s.sd / 2.0).abs() < 1e-12);
        assert!((t_975(120) - 1.980).abs() < 1e-3);
        assert_eq!(Summary::of(&[1.0, 3.0]).mean_ci(1), "2.0 [-10.7, 14.7]");
        assert_eq!(Summary::of(&[5.0]).mean_ci(2), "5.00");
    }
}
