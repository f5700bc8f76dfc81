//! The generalizer's parameters: a builder that checks them all at `build()`.

use crate::error::{Error, Result};
use crate::{Generalizer, Kernel, LabelRule, Scaling, Selection, SvmParams, TrainingSet};
use somrl_traits::param::{self, ParamGuard};

/// The parameters of a [`Generalizer`] as a user gives them, one method per parameter; nothing
/// is checked until [`build`](GeneralizerBuilder::build). Made by [`Generalizer::builder`].
///
/// Defaults: C = 10, [`Kernel::Rbf`] with gamma = 1, [`Scaling::Standardize`],
/// [`LabelRule::Greedy`], [`Selection::LabelAgreement`], 5 folds.
///
/// ```
/// use qlearn_svm::{Generalizer, LabelRule, Scaling, Selection};
/// let params = Generalizer::builder()
///     .c(100.0)
///     .gamma(20.0)
///     .scaling(Scaling::Standardize)
///     .rule(LabelRule::Greedy)
///     .selection(Selection::GreedyAgreement)
///     .folds(5)
///     .build()?;
/// assert_eq!(params.svm().c(), 100.0);
/// assert!(Generalizer::builder().c(0.0).build().is_err());
/// assert!(Generalizer::builder().gamma(f64::NAN).build().is_err());
/// assert!(Generalizer::builder().rule(LabelRule::Margin(-1.0)).build().is_err());
/// assert!(Generalizer::builder().folds(1).build().is_err());
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use]
pub struct GeneralizerBuilder {
    c: f64,
    kernel: Kernel,
    scaling: Scaling,
    rule: LabelRule,
    selection: Selection,
    folds: usize,
}

impl Default for GeneralizerBuilder {
    fn default() -> Self {
        let svm = SvmParams::default();
        Self {
            c: svm.c(),
            kernel: svm.kernel(),
            scaling: svm.scaling(),
            rule: LabelRule::Greedy,
            selection: Selection::default(),
            folds: 5,
        }
    }
}

impl GeneralizerBuilder {
    /// The soft-margin constant C, in (0, [`SvmParams::MAX_C`]].
    pub fn c(self, c: f64) -> Self {
        Self { c, ..self }
    }

    /// The kernel.
    pub fn kernel(self, kernel: Kernel) -> Self {
        Self { kernel, ..self }
    }

    /// An RBF kernel of inverse width `gamma` (finite, > 0): `kernel(Kernel::Rbf { gamma })`.
    pub fn gamma(self, gamma: f64) -> Self {
        self.kernel(Kernel::Rbf { gamma })
    }

    /// How features are scaled before the kernel sees them.
    pub fn scaling(self, scaling: Scaling) -> Self {
        Self { scaling, ..self }
    }

    /// C, kernel and scaling at once, from parameters already checked.
    pub fn svm(self, svm: SvmParams) -> Self {
        Self {
            c: svm.c(),
            kernel: svm.kernel(),
            scaling: svm.scaling(),
            ..self
        }
    }

    /// How labels come from a Q-table's rows.
    pub fn rule(self, rule: LabelRule) -> Self {
        Self { rule, ..self }
    }

    /// The criterion of [`GeneralizerParams::cross_validate`] and [`GeneralizerParams::choose`].
    pub fn selection(self, selection: Selection) -> Self {
        Self { selection, ..self }
    }

    /// The folds of cross-validation, at least 2 (and at most the states of the training set
    /// it is used on, checked there).
    pub fn folds(self, folds: usize) -> Self {
        Self { folds, ..self }
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `c` (outside (0, 1e6]), `gamma` (not finite and
    /// positive), `margin` or `fraction` (the label rule's), or `folds` (below 2).
    pub fn build(self) -> Result<GeneralizerParams> {
        self.check()
    }

    /// Checks the parameters and fits a generalizer on `data` in one call:
    /// `build()?.fit(data)` (linfa's `params.fit(&dataset)` on unchecked parameters).
    ///
    /// ```
    /// use qlearn::QTable;
    /// use qlearn_svm::{Generalizer, TrainingSet};
    /// use somrl_traits::{ActionId, ActionValues, StateId};
    /// let mut q = QTable::new(4, 2, 0.0)?;
    /// for s in 0..4 {
    ///     q.set(StateId::new(s), ActionId::new(usize::from(s < 2)), 1.0)?;
    /// }
    /// let states: Vec<StateId> = (0..4).map(StateId::new).collect();
    /// let data = TrainingSet::from_table(&q, &states, &[[0.0], [1.0], [2.0], [3.0]])?;
    /// let g = Generalizer::builder().c(100.0).gamma(1.0).fit(&data)?;
    /// assert_eq!(g.greedy(&[0.4][..])?, ActionId::new(1));
    /// assert!(Generalizer::builder().c(-1.0).fit(&data).is_err()); // checked first
    /// # Ok::<(), qlearn_svm::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// Those of [`build`](Self::build), then of [`GeneralizerParams::fit`].
    pub fn fit(self, data: &TrainingSet) -> Result<Generalizer> {
        self.build()?.fit(data)
    }
}

impl ParamGuard for GeneralizerBuilder {
    type Checked = GeneralizerParams;
    type Error = Error;

    fn check(self) -> Result<GeneralizerParams> {
        let svm = SvmParams::new(self.c, self.kernel)?.with_scaling(self.scaling);
        self.rule.check()?;
        check_folds(self.folds, usize::MAX)?;
        Ok(GeneralizerParams {
            svm,
            rule: self.rule,
            selection: self.selection,
            folds: self.folds,
        })
    }
}

/// `k` folds for `n` states: 2 <= k <= n.
pub(crate) fn check_folds(k: usize, n: usize) -> Result<usize> {
    param::check(
        "folds",
        k as f64,
        (2..=n).contains(&k),
        "between 2 folds and one fold per state",
    )?;
    Ok(k)
}

/// Checked parameters of a [`Generalizer`] ([`Generalizer::builder`]): what fits it, measures
/// it by cross-validation and chooses its C and gamma, all from a [`TrainingSet`] (a Q-table's
/// rows or labels).
///
/// ```
/// use qlearn::QTable;
/// use qlearn_svm::{Generalizer, TrainingSet};
/// use rand::SeedableRng;
/// use somrl_traits::{ActionId, ActionValues, StateId};
/// // A line of 8 states: action 1 (right) is best left of the middle, action 0 right of it.
/// let mut q = QTable::new(8, 2, 0.0)?;
/// for s in 0..8 {
///     q.set(StateId::new(s), ActionId::new(usize::from(s < 4)), 1.0)?;
/// }
/// let states: Vec<StateId> = (0..8).map(StateId::new).collect();
/// let features: Vec<[f64; 1]> = (0..8).map(|s| [s as f64]).collect();
/// let data = TrainingSet::from_table(&q, &states, &features)?;
/// let params = Generalizer::builder().folds(4).build()?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(1);
/// let held_out = params.cross_validate(&data, &mut rng)?;
/// assert!((0.0..=1.0).contains(&held_out));
/// let g = params.fit(&data)?;
/// assert_eq!(g.greedy(&[0.7][..])?, ActionId::new(1));
/// # Ok::<(), qlearn_svm::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralizerParams {
    svm: SvmParams,
    rule: LabelRule,
    selection: Selection,
    folds: usize,
}

impl Default for GeneralizerParams {
    /// The defaults of [`GeneralizerBuilder`].
    fn default() -> Self {
        let b = GeneralizerBuilder::default();
        Self {
            svm: SvmParams::default(),
            rule: b.rule,
            selection: b.selection,
            folds: b.folds,
        }
    }
}

impl GeneralizerParams {
    /// The SVMs' parameters (C, kernel, scaling).
    pub fn svm(&self) -> SvmParams {
        self.svm
    }

    /// The label rule.
    pub fn rule(&self) -> LabelRule {
        self.rule
    }

    /// The selection criterion.
    pub fn selection(&self) -> Selection {
        self.selection
    }

    /// The folds of cross-validation.
    pub fn folds(&self) -> usize {
        self.folds
    }

    /// The same parameters with other SVM parameters (a point of a grid search).
    pub(crate) fn with_svm(self, svm: SvmParams) -> Self {
        Self { svm, ..self }
    }

    /// A builder starting from these parameters.
    pub fn to_builder(&self) -> GeneralizerBuilder {
        GeneralizerBuilder {
            rule: self.rule,
            selection: self.selection,
            folds: self.folds,
            ..GeneralizerBuilder::default()
        }
        .svm(self.svm)
    }

    /// One SVM per action on `data` (labels by the rule from a Q-table's rows, or as given).
    ///
    /// # Errors
    ///
    /// The solver's failure ([`Error::Solver`]); the training set was checked when it was made.
    pub fn fit(&self, data: &TrainingSet) -> Result<Generalizer> {
        Generalizer::from_training(
            data.features().to_vec(),
            data.labels(self.rule)?,
            self.rule,
            self.svm,
        )
    }
}
