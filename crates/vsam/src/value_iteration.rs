//! Value iteration on a transition model.

use crate::compiled::Compiled;
use crate::error::{Error, Result};
use crate::{Report, TransitionModel, Unvisited};
use qlearn::QTable;
use somrl_traits::param::{self, ParamGuard};

/// Value iteration: sweeps Q(s, a) <- sum_j p_ij(a) (r + gamma max_b Q(j, b)) over every known
/// pair, state by state in place (Gauss-Seidel), until the largest change in a sweep is below
/// `tolerance`, or `max_sweeps` sweeps.
///
/// Built with [`ValueIteration::builder`], which checks every parameter at
/// [`build`](ValueIterationBuilder::build); [`run`](ValueIteration::run) then plans on a model.
///
/// ```
/// use vsam::{ExplicitModel, Outcome, ValueIteration};
/// use somrl_traits::{ActionId, StateId};
/// // One state, one action, reward 1 for ever: Q = 1 / (1 - gamma).
/// let mut m = ExplicitModel::new(1, 1)?;
/// m.set(StateId::new(0), ActionId::new(0), vec![Outcome::new(StateId::new(0), 1.0, 1.0, false)])?;
/// let planner = ValueIteration::builder().gamma(0.9).tolerance(1e-10).max_sweeps(10_000).build()?;
/// let (q, report) = planner.run(&m)?;
/// assert!((q.values()[0] - 10.0).abs() < 1e-8);
/// assert!(report.converged);
/// assert!(ValueIteration::builder().tolerance(0.0).build().is_err());
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueIteration {
    gamma: f64,
    tolerance: f64,
    max_sweeps: u64,
    unvisited: Unvisited,
}

/// The parameters of [`ValueIteration`], checked by [`build`](ValueIterationBuilder::build).
///
/// Defaults: gamma 0.9, tolerance 1e-9, 10,000 sweeps at most, [`Unvisited::Pessimistic`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ValueIterationBuilder {
    params: ValueIteration,
}

impl ValueIteration {
    /// The parameters at their defaults (see [`ValueIterationBuilder`]).
    ///
    /// ```
    /// let planner = vsam::ValueIteration::builder().build()?;
    /// assert_eq!(planner.gamma(), 0.9);
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder() -> ValueIterationBuilder {
        ValueIterationBuilder {
            params: ValueIteration {
                gamma: 0.9,
                tolerance: 1e-9,
                max_sweeps: 10_000,
                unvisited: Unvisited::default(),
            },
        }
    }

    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Plans on `model`: the table and how the run went.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyModel`] or [`Error::InvalidParameter`] naming `n_states` for a model whose
    /// sizes overflow, whose memory cannot be reserved, or with more than 2^32 states;
    /// [`Error::StateOutOfRange`], [`Error::InvalidParameter`] naming `probability` or
    /// [`Error::NonFinite`] for a model whose outcomes break [`TransitionModel::outcomes`]'
    /// contract; [`Error::NothingToLearn`] when the model knows no pair; [`Error::NonFinite`]
    /// when the pessimistic value of [`Unvisited::Pessimistic`] overflows (rewards near
    /// `-f64::MAX`); [`Error::Qlearn`] when a Q-value is not finite (rewards so large that
    /// r + gamma Q overflows).
    pub fn run<M: TransitionModel + ?Sized>(&self, model: &M) -> Result<(QTable, Report)> {
        let Self {
            gamma,
            tolerance,
            max_sweeps,
            unvisited,
        } = *self;
        let c = Compiled::new(model)?;
        if c.n_known() == 0 {
            return Err(Error::NothingToLearn(
                "the model knows no (state, action) pair",
            ));
        }
        let na = c.n_actions;
        let mut q: Vec<f64> = c.known.iter().map(|k| unvisited.initial(*k)).collect();
        let mut v: Vec<f64> = (0..c.n_states)
            .map(|s| {
                unvisited.state_value(&q[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na])
            })
            .collect();
        let mut report = Report {
            sweeps: 0,
            updates: 0,
            last_max_change: f64::INFINITY,
            converged: false,
        };
        while report.sweeps < max_sweeps {
            let mut delta: f64 = 0.0;
            for s in 0..c.n_states {
                for a in 0..na {
                    let p = s * na + a;
                    if c.known[p] {
                        let new = c.backup(p, gamma, &v);
                        delta = delta.max((new - q[p]).abs());
                        q[p] = new;
                        report.updates += 1;
                    }
                }
                v[s] =
                    unvisited.state_value(&q[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na]);
            }
            report.sweeps += 1;
            report.last_max_change = delta;
            if delta < tolerance {
                report.converged = true;
                break;
            }
        }
        unvisited.finish(&mut q, &c.known, gamma, || c.lowest_reward())?;
        Ok((QTable::from_values(na, 0.0, q)?, report))
    }
}

impl ValueIterationBuilder {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// Stop once the largest change in a sweep is below this (finite, > 0).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.params.tolerance = tolerance;
        self
    }

    /// The most sweeps made.
    pub fn max_sweeps(mut self, max_sweeps: u64) -> Self {
        self.params.max_sweeps = max_sweeps;
        self
    }

    /// How pairs never recorded are valued.
    pub fn unvisited(mut self, unvisited: Unvisited) -> Self {
        self.params.unvisited = unvisited;
        self
    }

    /// Checks every parameter.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `gamma` outside [0, 1), `tolerance` not finite or
    /// not above 0, or `unvisited` for a NaN or infinite [`Unvisited::Fixed`] value.
    pub fn build(self) -> Result<ValueIteration> {
        self.check()
    }
}

impl ParamGuard for ValueIterationBuilder {
    type Checked = ValueIteration;
    type Error = Error;

    fn check(self) -> Result<ValueIteration> {
        let p = self.params;
        param::discount("gamma", p.gamma)?;
        param::check(
            "tolerance",
            p.tolerance,
            p.tolerance > 0.0 && p.tolerance.is_finite(),
            "a finite tolerance > 0",
        )?;
        p.unvisited.check()?;
        Ok(p)
    }
}

/// Value iteration with positional parameters: a thin wrapper of [`ValueIteration`] (prefer
/// the builder: its named parameters cannot be swapped).
///
/// ```
/// use vsam::{ExplicitModel, Outcome, Unvisited, value_iteration};
/// use somrl_traits::{ActionId, StateId};
/// let mut m = ExplicitModel::new(1, 1)?;
/// m.set(StateId::new(0), ActionId::new(0), vec![Outcome::new(StateId::new(0), 1.0, 1.0, false)])?;
/// let (q, _) = value_iteration(&m, 0.9, 1e-10, 10_000, Unvisited::Ignore)?;
/// assert!((q.values()[0] - 10.0).abs() < 1e-8);
/// # Ok::<(), vsam::Error>(())
/// ```
///
/// # Errors
///
/// Those of [`ValueIterationBuilder::build`] and [`ValueIteration::run`].
pub fn value_iteration<M: TransitionModel + ?Sized>(
    model: &M,
    gamma: f64,
    tolerance: f64,
    max_sweeps: u64,
    unvisited: Unvisited,
) -> Result<(QTable, Report)> {
    ValueIteration::builder()
        .gamma(gamma)
        .tolerance(tolerance)
        .max_sweeps(max_sweeps)
        .unvisited(unvisited)
        .build()?
        .run(model)
}
