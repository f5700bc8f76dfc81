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

/// Welch's unequal-variance t-test of two samples' means.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Welch {
    /// The t statistic, (mean a - mean b) / sqrt(var a / n_a + var b / n_b).
    pub t: f64,
    /// The Welch-Satterthwaite degrees of freedom.
    pub df: f64,
    /// The two-sided p-value, P(|T| >= |t|) under Student's t with `df` degrees of freedom.
    pub p: f64,
}

/// Welch's t-test of `a` against `b` (each at least two values, finite, not both constant).
/// Returns `None` when it is undefined (fewer than two values in a sample, a non-finite value,
/// both variances zero, or variances too large for f64).
pub fn welch(a: &[f64], b: &[f64]) -> Option<Welch> {
    if a.len() < 2 || b.len() < 2 || a.iter().chain(b).any(|x| !x.is_finite()) {
        return None;
    }
    let (sa, sb) = (Summary::of(a), Summary::of(b));
    let (va, vb) = (sa.sd * sa.sd / sa.n as f64, sb.sd * sb.sd / sb.n as f64);
    let se2 = va + vb;
    // Zero: both samples constant; infinite: the variances overflow (values near f64::MAX).
    if se2 <= 0.0 || !se2.is_finite() {
        return None;
    }
    let t = (sa.mean - sb.mean) / se2.sqrt();
    let df = se2 * se2 / (va * va / (sa.n - 1) as f64 + vb * vb / (sb.n - 1) as f64);
    Some(Welch {
        t,
        df,
        p: t_two_sided_p(t, df),
    })
}

/// The two-sided tail probability P(|T| >= |t|) of Student's t with `df` > 0 degrees of
/// freedom (any real df): the regularized incomplete beta I_x(df/2, 1/2) at x = df/(df + t^2).
pub fn t_two_sided_p(t: f64, df: f64) -> f64 {
    if t.is_nan() || df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    if t.is_infinite() {
        return 0.0;
    }
    let x = df / (df + t * t);
    incomplete_beta(0.5 * df, 0.5, x)
}

/// ln Gamma(x) for x > 0: shift x up to at least 10 by Gamma(x + 1) = x Gamma(x), then
/// Stirling's series to the x^-7 term (relative error below 1e-13 there).
fn ln_gamma(mut x: f64) -> f64 {
    let mut shift = 0.0;
    while x < 10.0 {
        shift += x.ln();
        x += 1.0;
    }
    let x2 = x * x;
    let series = 1.0 / (12.0 * x) - 1.0 / (360.0 * x * x2) + 1.0 / (1260.0 * x * x2 * x2)
        - 1.0 / (1680.0 * x * x2 * x2 * x2);
    (x - 0.5) * x.ln() - x + 0.5 * (2.0 * std::f64::consts::PI).ln() + series - shift
}

/// The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1], from its
/// continued fraction (evaluated by the modified Lentz method), using
/// I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges slowly.
fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    if x > (a + 1.0) / (a + b + 2.0) {
        return 1.0 - incomplete_beta(b, a, 1.0 - x);
    }
    let ln_front = a * x.ln() + b * (1.0 - x).ln() - ln_gamma(a) - ln_gamma(b) + ln_gamma(a + b);
    // I_x(a, b) = front / a * 1 / (1 + d1 / (1 + d2 / (1 + ...))), with
    // d_2m = m (b - m) x / ((a + 2m - 1)(a + 2m)) and
    // d_2m+1 = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)); Lentz's method keeps the
    // convergents' ratios c and d (guarded away from 0) and multiplies h by c d per term.
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
    let mut h = d;
    for m in 1..=500 {
        let m = f64::from(m);
        let even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        d = 1.0 / guard(1.0 + even * d);
        c = guard(1.0 + even / c);
        h *= c * d;
        let odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        d = 1.0 / guard(1.0 + odd * d);
        c = guard(1.0 + odd / c);
        let delta = c * d;
        h *= delta;
        if (delta - 1.0).abs() < 1e-15 {
            break;
        }
    }
    ln_front.exp() * h / a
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

    #[test]
    fn t_tail_probabilities_match_closed_forms_and_the_table() {
        // df = 1 is Cauchy: P(|T| >= t) = 1 - 2 atan(t) / pi.
        for t in [0.0, 0.3, 1.0, 4.0, 100.0] {
            let exact = 1.0 - 2.0 * f64::atan(t) / std::f64::consts::PI;
            assert!((t_two_sided_p(t, 1.0) - exact).abs() < 1e-12, "t {t}");
        }
        // df = 2: P(|T| >= t) = 1 - t / sqrt(2 + t^2).
        for t in [0.1f64, 1.0, 2.5, 30.0] {
            let exact = 1.0 - t / (2.0 + t * t).sqrt();
            assert!((t_two_sided_p(-t, 2.0) - exact).abs() < 1e-12, "t {t}");
        }
        // The 97.5% quantiles leave 5% in both tails (the table has three decimals).
        for df in [3usize, 10, 29, 30] {
            let p = t_two_sided_p(t_975(df), df as f64);
            assert!((p - 0.05).abs() < 2e-4, "df {df}: {p}");
        }
        // Large df tends to the normal: P(|Z| >= 1.959964) = 0.05.
        assert!((t_two_sided_p(1.959_964, 1e7) - 0.05).abs() < 1e-6);
        assert_eq!(t_two_sided_p(f64::INFINITY, 5.0), 0.0);
        assert!(t_two_sided_p(1.0, 0.0).is_nan());
        let lg = ln_gamma(0.5) - 0.5 * std::f64::consts::PI.ln();
        assert!(lg.abs() < 1e-12, "{lg}");
        let lg5 = ln_gamma(5.0) - 24f64.ln();
        assert!(lg5.abs() < 1e-12, "{lg5}");
    }

    #[test]
    fn welch_by_hand_and_its_undefined_cases() {
        // a: mean 2.5, var 5/3; b: mean 6, var 10. se^2 = 5/12 + 2 = 29/12.
        let w = welch(&[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 6.0, 8.0, 10.0]).unwrap();
        let se2: f64 = 29.0 / 12.0;
        assert!((w.t - (-3.5 / se2.sqrt())).abs() < 1e-12);
        let df = se2 * se2 / ((5.0f64 / 12.0).powi(2) / 3.0 + 4.0 / 4.0);
        assert!((w.df - df).abs() < 1e-12);
        assert!((w.p - t_two_sided_p(w.t, df)).abs() < 1e-15);
        assert!(w.p > 0.05 && w.p < 0.1, "{w:?}");
        // Symmetric in the order of the samples but for the sign of t.
        let v = welch(&[2.0, 4.0, 6.0, 8.0, 10.0], &[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!((v.t, v.df, v.p), (-w.t, w.df, w.p));
        // Offsets of 1e4 do not change it; equal samples give t = 0, p = 1.
        let shifted = welch(
            &[1e4 + 1.0, 1e4 + 2.0, 1e4 + 3.0, 1e4 + 4.0],
            &[1e4 + 2.0, 1e4 + 4.0, 1e4 + 6.0, 1e4 + 8.0, 1e4 + 10.0],
        )
        .unwrap();
        assert!((shifted.p - w.p).abs() < 1e-9);
        let same = welch(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(same.t, 0.0);
        assert!((same.p - 1.0).abs() < 1e-12);
        assert!(welch(&[1.0], &[1.0, 2.0]).is_none());
        assert!(welch(&[1.0, 1.0], &[2.0, 2.0]).is_none());
        assert!(welch(&[1.0, f64::NAN], &[2.0, 3.0]).is_none());
        assert!(welch(&[1e300, -1e300], &[1.0, 2.0]).is_none());
    }
}
