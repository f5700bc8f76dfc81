use super::{UpdateRule, bootstrap, toward};
use crate::QTable;
use crate::error::{Error, Result};
use crate::table::{pairs, reserve_to};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Transition, param};

/// How weighted Q-learning turns the spread of the targets seen at (s, a) into the standard
/// deviation of its estimate Q(s, a).
///
/// With step sizes alpha_1, alpha_2, ... the estimate is a weighted mean sum_i c_i y_i of the
/// targets, with w1 = sum_i c_i and w2 = sum_i c_i^2 (both kept per pair); the targets' variance
/// s^2 is the exponentially weighted one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum VarianceWeights {
    /// mushroom-rl's `WeightedQLearning`: s^2 w2 / (2 w1 + 1e-10).
    #[default]
    MushroomRl,
    /// The variance of a weighted mean, s^2 w2 / w1^2 (D'Eramo, Restelli and Nuara's
    /// derivation); with alpha_1 = 1, w1 = 1 and this is s^2 w2, twice mushroom-rl's.
    WeightedMean,
}

/// What weighted Q-learning keeps per pair (s, a).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
struct PairStats {
    /// Updates of the pair so far.
    updates: u64,
    /// The standard deviation s of the targets (exponentially weighted, with the step sizes).
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    sd: f64,
    /// sum_i c_i: w1 <- (1 - alpha) w1 + alpha.
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    w1: f64,
    /// sum_i c_i^2: w2 <- (1 - alpha)^2 w2 + alpha^2.
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    w2: f64,
}

/// Weighted Q-learning (D'Eramo, Restelli and Nuara, 2016), as mushroom-rl's
/// `WeightedQLearning` with `sampling=True`: the target is r + gamma sum_b w_b Q(s', b), where
/// w_b is the probability that action b has the largest value when each Q(s', b) is taken as a
/// Gaussian with mean Q(s', b) and the standard deviation of its estimate ([`VarianceWeights`]).
/// The weights are estimated from `samples` joint draws (mushroom-rl's `precision`, 1000), each
/// won by its largest action (ties: the lowest index).
///
/// Q-learning's max overestimates and double Q-learning underestimates; the weighted estimate's
/// bias lies between theirs (the paper's Section 4), so in absolute value it is at most the
/// larger of the two, whichever way the noise of the estimates (a robot's rewards) pushes.
///
/// A pair's standard deviation is `prior_sd` (mushroom-rl's 1e10: nothing known) until it has
/// had two updates, then that of its estimate, at least 1e-5 (mushroom-rl's variance floor of
/// 1e-10). The targets' variance is kept as the standard deviation s, updated as
/// s' = sqrt(1 - alpha) hypot(s, sqrt(alpha) (y - Q(s, a))): the same value as mushroom-rl's
/// second moment minus the squared mean for a table that starts at 0 (from another start
/// mushroom-rl counts the start value in the second moment's place as 0), but without squaring
/// the targets, so that targets above 1e154 do not overflow, and never negative. The exact
/// weights, by numerical integration, mushroom-rl leaves unimplemented (`sampling=False`), and
/// so does this rule.
///
/// ```
/// use qlearn::{QTable, VarianceWeights, WeightedQLearning};
/// let q = QTable::new(3, 2, 0.0)?;
/// let rule = WeightedQLearning::builder()
///     .samples(1000)
///     .prior_sd(1e10)
///     .variance_weights(VarianceWeights::MushroomRl)
///     .build(&q)?;
/// assert_eq!(rule.sd(0, 0), Some(1e10));
/// assert!(WeightedQLearning::builder().samples(0).build(&q).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "WeightedRaw"))]
pub struct WeightedQLearning {
    samples: usize,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    prior_sd: f64,
    variance_weights: VarianceWeights,
    n_actions: usize,
    stats: Vec<PairStats>,
    /// Wins of each action among the samples of one update (scratch).
    #[cfg_attr(feature = "serde", serde(skip))]
    wins: Vec<u64>,
    /// The standard deviations of the next state's estimates (scratch).
    #[cfg_attr(feature = "serde", serde(skip))]
    sds: Vec<f64>,
}

/// Equal parameters and statistics (the scratch space of the last update aside).
impl PartialEq for WeightedQLearning {
    fn eq(&self, other: &Self) -> bool {
        self.samples == other.samples
            && self.prior_sd == other.prior_sd
            && self.variance_weights == other.variance_weights
            && self.n_actions == other.n_actions
            && self.stats == other.stats
    }
}

/// The builder of a [`WeightedQLearning`] rule.
///
/// ```
/// use qlearn::{QTable, WeightedQLearning};
/// let rule = WeightedQLearning::builder().build(&QTable::new(3, 2, 0.0)?)?;
/// assert_eq!(rule.samples(), 1000);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedQLearningBuilder {
    samples: usize,
    prior_sd: f64,
    variance_weights: VarianceWeights,
}

impl Default for WeightedQLearningBuilder {
    /// mushroom-rl's defaults: 1000 samples, a prior standard deviation of 1e10, its variance
    /// weights.
    fn default() -> Self {
        Self {
            samples: 1000,
            prior_sd: 1e10,
            variance_weights: VarianceWeights::MushroomRl,
        }
    }
}

impl WeightedQLearningBuilder {
    /// Joint draws per update that estimate the weights, in
    /// 1..=[`WeightedQLearning::MAX_SAMPLES`] (default 1000).
    pub fn samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }

    /// The standard deviation of a pair updated fewer than twice: finite and > 0 (default 1e10).
    pub fn prior_sd(mut self, prior_sd: f64) -> Self {
        self.prior_sd = prior_sd;
        self
    }

    /// How a pair's standard deviation is computed (default [`VarianceWeights::MushroomRl`]).
    pub fn variance_weights(mut self, weights: VarianceWeights) -> Self {
        self.variance_weights = weights;
        self
    }

    /// The rule for an agent learning into `table` (its shape sets the statistics').
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for 0 samples or more than
    /// [`WeightedQLearning::MAX_SAMPLES`], or a prior standard deviation that is not finite and
    /// > 0; [`Error::TooManyStates`] when the statistics do not fit in memory.
    pub fn build(self, table: &QTable) -> Result<WeightedQLearning> {
        let stats = somrl_traits::__private::try_filled(table.values().len(), PairStats::default())
            .ok_or(Error::TooManyStates)?;
        WeightedQLearning::from_parts(
            self.samples,
            self.prior_sd,
            self.variance_weights,
            table.n_actions(),
            stats,
        )
    }
}

impl WeightedQLearning {
    /// The most samples an update may draw: each update costs samples x actions Gaussian draws.
    pub const MAX_SAMPLES: usize = 1 << 20;

    /// The builder (mushroom-rl's defaults).
    pub fn builder() -> WeightedQLearningBuilder {
        WeightedQLearningBuilder::default()
    }

    fn from_parts(
        samples: usize,
        prior_sd: f64,
        variance_weights: VarianceWeights,
        n_actions: usize,
        stats: Vec<PairStats>,
    ) -> Result<Self> {
        param::nonzero("samples", samples)?;
        param::at_most(
            "samples",
            samples,
            Self::MAX_SAMPLES,
            "at most WeightedQLearning::MAX_SAMPLES = 1048576 samples",
        )?;
        param::check(
            "prior_sd",
            prior_sd,
            prior_sd.is_finite() && prior_sd > 0.0,
            "a standard deviation that is finite and > 0",
        )?;
        crate::table::check_n_actions(n_actions)?;
        Ok(Self {
            samples,
            prior_sd,
            variance_weights,
            n_actions,
            stats,
            wins: somrl_traits::__private::try_filled(n_actions, 0).ok_or(Error::TooManyStates)?,
            sds: somrl_traits::__private::try_filled(n_actions, 0.0).ok_or(Error::TooManyStates)?,
        })
    }

    /// Joint draws per update.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// How a pair's standard deviation is computed.
    pub fn variance_weights(&self) -> VarianceWeights {
        self.variance_weights
    }

    /// The standard deviation of the estimate Q(s, a) that the weights use, or `None` beyond
    /// the rule's states and actions.
    pub fn sd(&self, s: usize, a: usize) -> Option<f64> {
        if a >= self.n_actions {
            return None;
        }
        let i = s.checked_mul(self.n_actions)?.checked_add(a)?;
        Some(sd_of(
            self.prior_sd,
            self.variance_weights,
            self.stats.get(i)?,
        ))
    }

    /// sum_b w_b Q(s', b), the weights from `samples` joint Gaussian draws.
    fn weighted_value<R: Rng + ?Sized>(&mut self, q: &QTable, s2: usize, rng: &mut R) -> f64 {
        let means = q.row_unchecked(s2);
        if means.len() == 1 {
            return means[0];
        }
        let row = &self.stats[s2 * self.n_actions..(s2 + 1) * self.n_actions];
        for (o, p) in self.sds.iter_mut().zip(row) {
            *o = sd_of(self.prior_sd, self.variance_weights, p);
        }
        self.wins.fill(0);
        let mut spare = None;
        for _ in 0..self.samples {
            let (mut best, mut best_value) = (0, f64::NEG_INFINITY);
            for (b, (mean, sd)) in means.iter().zip(&self.sds).enumerate() {
                let z = match spare.take() {
                    Some(z) => z,
                    None => {
                        let (z0, z1) = standard_normal_pair(rng);
                        spare = Some(z1);
                        z0
                    }
                };
                let x = mean + sd * z;
                if b == 0 || x > best_value {
                    (best, best_value) = (b, x);
                }
            }
            self.wins[best] += 1;
        }
        let n = self.samples as f64;
        self.wins
            .iter()
            .zip(means)
            .map(|(w, m)| (*w as f64 / n) * m)
            .sum()
    }
}

/// The standard deviation of a pair's estimate: `prior` before its second update.
fn sd_of(prior: f64, weights: VarianceWeights, p: &PairStats) -> f64 {
    if p.updates <= 1 {
        return prior;
    }
    // sqrt(max(s^2 w, 1e-10)) written without squaring s.
    let sd = match weights {
        VarianceWeights::MushroomRl => p.sd * (p.w2 / (p.w1 * 2.0 + 1e-10)).sqrt(),
        VarianceWeights::WeightedMean => p.sd * p.w2.sqrt() / p.w1,
    };
    // At least 1e-5 (NaN, from a loaded 0 / 0, too), at most f64::MAX: a draw mean + sd z is
    // then never NaN.
    if sd.is_nan() {
        1e-5
    } else {
        sd.clamp(1e-5, f64::MAX)
    }
}

/// Two independent standard normal draws (Box and Muller), from two uniforms of the rng.
fn standard_normal_pair<R: Rng + ?Sized>(rng: &mut R) -> (f64, f64) {
    // 1 - U lies in (0, 1]: its log is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    let r = (-2.0 * u1.ln()).sqrt();
    let (sin, cos) = (std::f64::consts::TAU * u2).sin_cos();
    (r * cos, r * sin)
}

impl UpdateRule for WeightedQLearning {
    fn check_shape(&self, q: &QTable) -> Result<()> {
        if self.n_actions != q.n_actions() || self.stats.len() != q.values().len() {
            return Err(Error::ShapeMismatch(
                "weighted Q-learning's statistics have a different shape from the agent's table",
            ));
        }
        Ok(())
    }

    fn ensure_states(&mut self, n_states: usize) -> Result<()> {
        let len = pairs(n_states, self.n_actions)?;
        if len > self.stats.len() {
            reserve_to(&mut self.stats, len)?;
            self.stats.resize(len, PairStats::default());
        }
        Ok(())
    }

    /// # Errors
    ///
    /// Besides [`UpdateRule::update_checked`]'s: [`Error::ShapeMismatch`] when the statistics'
    /// shape is not the agent table's; [`Error::Overflow`] also when the targets' spread would
    /// not be finite. Costs O(samples x actions) (O(1) after a terminal step).
    fn update_checked<R: Rng + ?Sized>(
        &mut self,
        q: &mut QTable,
        t: &Transition,
        _next_action: Option<ActionId>,
        alpha: f64,
        gamma: f64,
        _step: u64,
        rng: &mut R,
    ) -> Result<f64> {
        self.check_shape(q)?;
        let target = bootstrap(t, gamma, |s2| self.weighted_value(q, s2, rng));
        let (s, a) = (t.state.index(), t.action.index());
        let i = s * self.n_actions + a;
        let (td, new) = toward(q.row_unchecked(s)[a], target, alpha)?;
        let p = self.stats[i];
        let sd = (1.0 - alpha).sqrt() * p.sd.hypot(alpha.sqrt() * td);
        if !sd.is_finite() {
            return Err(Error::Overflow {
                what: "targets' standard deviation",
                value: sd,
            });
        }
        self.stats[i] = PairStats {
            updates: p.updates.saturating_add(1),
            sd,
            w1: (1.0 - alpha) * p.w1 + alpha,
            w2: (1.0 - alpha) * (1.0 - alpha) * p.w2 + alpha * alpha,
        };
        *q.entry_mut(s, a) = new;
        Ok(td)
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct WeightedRaw {
    samples: usize,
    #[serde(with = "somrl_traits::serde_float::value")]
    prior_sd: f64,
    variance_weights: VarianceWeights,
    n_actions: usize,
    stats: Vec<PairStats>,
}

#[cfg(feature = "serde")]
impl TryFrom<WeightedRaw> for WeightedQLearning {
    type Error = Error;
    /// The parameters as the builder checks them; the statistics whole rows of finite values,
    /// a spread >= 0, sums of weights in [0, 1].
    fn try_from(raw: WeightedRaw) -> Result<Self> {
        let rule = Self::from_parts(
            raw.samples,
            raw.prior_sd,
            raw.variance_weights,
            raw.n_actions,
            raw.stats,
        )?;
        if !rule.stats.len().is_multiple_of(rule.n_actions) {
            return Err(Error::ShapeMismatch(
                "weighted Q-learning's statistics are not a whole number of rows",
            ));
        }
        for p in &rule.stats {
            param::check(
                "sd",
                p.sd,
                p.sd.is_finite() && p.sd >= 0.0,
                "finite and >= 0",
            )?;
            param::check("w1", p.w1, (0.0..=1.0).contains(&p.w1), "in [0, 1]")?;
            param::check("w2", p.w2, (0.0..=1.0).contains(&p.w2), "in [0, 1]")?;
        }
        Ok(rule)
    }
}
