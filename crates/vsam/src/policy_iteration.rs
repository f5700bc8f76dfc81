//! Policy iteration and modified policy iteration on a transition model.

use crate::compiled::Compiled;
use crate::error::{Error, Result};
use crate::{Report, TransitionModel, Unvisited};
use qlearn::QTable;
use somrl_traits::param::{self, ParamGuard};

/// How the policy is evaluated between two improvements.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Evaluation {
    /// Sweeps until the largest change is below the tolerance, at most this many per
    /// evaluation (policy iteration).
    UntilTolerance(u64),
    /// Exactly this many sweeps (modified policy iteration).
    Sweeps(u64),
}

/// Policy iteration (Sutton and Barto, section 4.3; Howard 1960) on a model: evaluate the
/// current policy by sweeps V(s) <- sum_j p_ij(pi(s)) (r + gamma V(j)) until the largest change
/// in a sweep is below `tolerance`, then make it greedy in the values; stop when the greedy
/// sweep changes no state value by `tolerance` or more (the policy is then stable up to that
/// tolerance). Sweeps are in place (Gauss-Seidel), as [`ValueIteration`](crate::ValueIteration)'s.
///
/// Pairs never recorded follow [`Unvisited`] as in the other planners: the policy chooses among
/// the recorded actions (with `Unvisited::Fixed`, among all, the unrecorded ones worth the fixed
/// value). Ties in the improvement keep the current action, else go to the lowest index, so the
/// policy cannot cycle between equal actions.
///
/// Cost: at most `max_iterations` improvements, each one sweep over the known pairs plus at
/// most `max_evaluation_sweeps` evaluation sweeps over the states; reaching a limit is
/// [`Error::NotConverged`].
///
/// ```
/// use vsam::{ExplicitModel, Outcome, PolicyIteration, ValueIteration};
/// use somrl_traits::{ActionId, StateId};
/// // State 0: action 0 pays 1 and stays; action 1 pays 0 and moves to state 1, which pays 2
/// // for ever. With gamma 0.9, moving is worth 0.9 * 20 = 18 against staying's 10.
/// let mut m = ExplicitModel::new(2, 2)?;
/// let (s0, s1) = (StateId::new(0), StateId::new(1));
/// m.set(s0, ActionId::new(0), vec![Outcome::new(s0, 1.0, 1.0, false)])?;
/// m.set(s0, ActionId::new(1), vec![Outcome::new(s1, 1.0, 0.0, false)])?;
/// m.set(s1, ActionId::new(0), vec![Outcome::new(s1, 1.0, 2.0, false)])?;
/// let (pi, report) = PolicyIteration::builder().gamma(0.9).tolerance(1e-12).build()?.run(&m)?;
/// let (vi, _) = ValueIteration::builder().gamma(0.9).tolerance(1e-13).max_sweeps(100_000).build()?.run(&m)?;
/// assert!(pi.max_abs_diff(&vi)? < 1e-9);
/// assert!((pi.get(s0, ActionId::new(1))? - 18.0).abs() < 1e-9);
/// assert!(report.converged);
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolicyIteration {
    gamma: f64,
    tolerance: f64,
    max_iterations: u64,
    max_evaluation_sweeps: u64,
    unvisited: Unvisited,
}

/// The parameters of [`PolicyIteration`], checked by [`build`](PolicyIterationBuilder::build).
///
/// Defaults: gamma 0.9, tolerance 1e-9, 1,000 improvements at most, 100,000 sweeps at most per
/// evaluation, [`Unvisited::Pessimistic`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct PolicyIterationBuilder {
    params: PolicyIteration,
}

/// Modified policy iteration (Puterman and Shin 1978; Puterman's *Markov Decision Processes*,
/// section 6.5): each iteration makes the policy greedy in the values with one sweep of the
/// Bellman optimality backup, then evaluates it with exactly `sweeps` further sweeps
/// V(s) <- sum_j p_ij(pi(s)) (r + gamma V(j)); it stops when the greedy sweep changes no state
/// value by `tolerance` or more. `sweeps` = 0 is value iteration; a large `sweeps` approaches
/// [`PolicyIteration`]. Sweeps are in place, ties keep the current action, pairs never
/// recorded follow [`Unvisited`], as in [`PolicyIteration`].
///
/// Cost: at most `max_iterations` iterations, each one sweep over the known pairs and `sweeps`
/// over the states; reaching the limit is [`Error::NotConverged`].
///
/// ```
/// use vsam::{ExplicitModel, ModifiedPolicyIteration, Outcome, ValueIteration};
/// use somrl_traits::{ActionId, StateId};
/// // A chain 0 -> 1 -> ... -> 9 -> goal (reward 1).
/// let mut m = ExplicitModel::new(10, 1)?;
/// for s in 0..10 {
///     let o = Outcome::new(StateId::new((s + 1).min(9)), 1.0, if s == 9 { 1.0 } else { 0.0 }, s == 9);
///     m.set(StateId::new(s), ActionId::new(0), vec![o])?;
/// }
/// let mpi = ModifiedPolicyIteration::builder().gamma(0.9).sweeps(5).tolerance(1e-12).build()?;
/// let (q, _) = mpi.run(&m)?;
/// let (vi, _) = ValueIteration::builder().gamma(0.9).tolerance(1e-13).build()?.run(&m)?;
/// assert!(q.max_abs_diff(&vi)? < 1e-9);
/// // Too few iterations for the tolerance: a typed error, not a silent approximation.
/// let short = ModifiedPolicyIteration::builder().gamma(0.99).max_iterations(1).build()?;
/// let mut slow = ExplicitModel::new(1, 1)?;
/// slow.set(StateId::new(0), ActionId::new(0), vec![Outcome::new(StateId::new(0), 1.0, 1.0, false)])?;
/// assert!(matches!(short.run(&slow), Err(vsam::Error::NotConverged { .. })));
/// # Ok::<(), vsam::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModifiedPolicyIteration {
    gamma: f64,
    tolerance: f64,
    sweeps: u64,
    max_iterations: u64,
    unvisited: Unvisited,
}

/// The parameters of [`ModifiedPolicyIteration`], checked by
/// [`build`](ModifiedPolicyIterationBuilder::build).
///
/// Defaults: gamma 0.9, tolerance 1e-9, 5 evaluation sweeps per iteration, 100,000 iterations
/// at most, [`Unvisited::Pessimistic`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ModifiedPolicyIterationBuilder {
    params: ModifiedPolicyIteration,
}

impl PolicyIteration {
    /// The parameters at their defaults (see [`PolicyIterationBuilder`]).
    ///
    /// ```
    /// let planner = vsam::PolicyIteration::builder().build()?;
    /// assert_eq!(planner.gamma(), 0.9);
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder() -> PolicyIterationBuilder {
        PolicyIterationBuilder {
            params: PolicyIteration {
                gamma: 0.9,
                tolerance: 1e-9,
                max_iterations: 1_000,
                max_evaluation_sweeps: 100_000,
                unvisited: Unvisited::default(),
            },
        }
    }

    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Plans on `model`: the table and how the run went (`sweeps` counts the improvement and
    /// the evaluation sweeps, `updates` the backups of a pair or a state).
    ///
    /// # Errors
    ///
    /// Those of [`ValueIteration::run`](crate::ValueIteration::run) for the model, and
    /// [`Error::NotConverged`] when `max_iterations` improvements or `max_evaluation_sweeps`
    /// sweeps of one evaluation did not reach the tolerance.
    pub fn run<M: TransitionModel + ?Sized>(&self, model: &M) -> Result<(QTable, Report)> {
        solve(
            model,
            self.gamma,
            self.tolerance,
            self.max_iterations,
            Evaluation::UntilTolerance(self.max_evaluation_sweeps),
            self.unvisited,
            "policy iteration",
        )
    }
}

impl ModifiedPolicyIteration {
    /// The parameters at their defaults (see [`ModifiedPolicyIterationBuilder`]).
    ///
    /// ```
    /// let planner = vsam::ModifiedPolicyIteration::builder().sweeps(10).build()?;
    /// assert_eq!(planner.gamma(), 0.9);
    /// # Ok::<(), vsam::Error>(())
    /// ```
    pub fn builder() -> ModifiedPolicyIterationBuilder {
        ModifiedPolicyIterationBuilder {
            params: ModifiedPolicyIteration {
                gamma: 0.9,
                tolerance: 1e-9,
                sweeps: 5,
                max_iterations: 100_000,
                unvisited: Unvisited::default(),
            },
        }
    }

    /// The discount.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Plans on `model`: the table and how the run went (as [`PolicyIteration::run`]).
    ///
    /// # Errors
    ///
    /// Those of [`ValueIteration::run`](crate::ValueIteration::run) for the model, and
    /// [`Error::NotConverged`] when `max_iterations` iterations did not reach the tolerance.
    pub fn run<M: TransitionModel + ?Sized>(&self, model: &M) -> Result<(QTable, Report)> {
        solve(
            model,
            self.gamma,
            self.tolerance,
            self.max_iterations,
            Evaluation::Sweeps(self.sweeps),
            self.unvisited,
            "modified policy iteration",
        )
    }
}

/// The value of the policy's action `a` in pair `p`: its backup when known, the fixed value of
/// [`Unvisited::Fixed`] otherwise (the policy picks an unknown action only then).
#[inline]
fn action_value(c: &Compiled, unvisited: Unvisited, p: usize, gamma: f64, v: &[f64]) -> f64 {
    if c.known[p] {
        c.backup(p, gamma, v)
    } else {
        unvisited.initial(false)
    }
}

/// The greedy sweep: each state's value set to its best action's (in place), the policy to that
/// action (ties keep the current one, else the lowest index); the largest change of a value.
fn improve(
    c: &Compiled,
    unvisited: Unvisited,
    gamma: f64,
    v: &mut [f64],
    policy: &mut [Option<usize>],
    report: &mut Report,
) -> f64 {
    let na = c.n_actions;
    let fixed = matches!(unvisited, Unvisited::Fixed(_));
    let mut delta: f64 = 0.0;
    for s in 0..c.n_states {
        let mut best: Option<(usize, f64)> = None;
        for a in 0..na {
            let p = s * na + a;
            if !(c.known[p] || fixed) {
                continue;
            }
            let q = action_value(c, unvisited, p, gamma, v);
            report.updates += u64::from(c.known[p]);
            let better = match best {
                None => true,
                Some((b, bq)) => {
                    q > bq || (q == bq && policy[s] == Some(a) && policy[s] != Some(b))
                }
            };
            if better {
                best = Some((a, q));
            }
        }
        // A state with no action that counts keeps the value 0, as in the other planners.
        if let Some((a, q)) = best {
            delta = delta.max((q - v[s]).abs());
            v[s] = q;
            policy[s] = Some(a);
        }
    }
    report.sweeps += 1;
    delta
}

/// One evaluation sweep of `policy` (in place); the largest change of a value.
fn evaluate(
    c: &Compiled,
    unvisited: Unvisited,
    gamma: f64,
    v: &mut [f64],
    policy: &[Option<usize>],
    report: &mut Report,
) -> f64 {
    let mut delta: f64 = 0.0;
    for (s, a) in policy.iter().enumerate() {
        if let Some(a) = a {
            let new = action_value(c, unvisited, s * c.n_actions + a, gamma, v);
            delta = delta.max((new - v[s]).abs());
            v[s] = new;
            report.updates += 1;
        }
    }
    report.sweeps += 1;
    delta
}

/// Policy iteration with `evaluation` between the improvements (see [`PolicyIteration`] and
/// [`ModifiedPolicyIteration`]).
fn solve<M: TransitionModel + ?Sized>(
    model: &M,
    gamma: f64,
    tolerance: f64,
    max_iterations: u64,
    evaluation: Evaluation,
    unvisited: Unvisited,
    what: &'static str,
) -> Result<(QTable, Report)> {
    let c = Compiled::new(model)?;
    if c.n_known() == 0 {
        return Err(Error::NothingToLearn(
            "the model knows no (state, action) pair",
        ));
    }
    let (ns, na) = (c.n_states, c.n_actions);
    let q0: Vec<f64> = c.known.iter().map(|k| unvisited.initial(*k)).collect();
    let mut v: Vec<f64> = (0..ns)
        .map(|s| unvisited.state_value(&q0[s * na..(s + 1) * na], &c.known[s * na..(s + 1) * na]))
        .collect();
    let mut policy: Vec<Option<usize>> = vec![None; ns];
    let mut report = Report {
        sweeps: 0,
        updates: 0,
        last_max_change: f64::INFINITY,
        converged: false,
    };
    let not_converged = |limit, unit, last_max_change| Error::NotConverged {
        what,
        limit,
        unit,
        last_max_change,
    };
    for _ in 0..max_iterations {
        report.last_max_change = improve(&c, unvisited, gamma, &mut v, &mut policy, &mut report);
        if report.last_max_change < tolerance {
            report.converged = true;
            break;
        }
        match evaluation {
            Evaluation::Sweeps(m) => {
                for _ in 0..m {
                    evaluate(&c, unvisited, gamma, &mut v, &policy, &mut report);
                }
            }
            Evaluation::UntilTolerance(limit) => {
                let mut delta = f64::INFINITY;
                let mut sweeps = 0;
                while delta >= tolerance {
                    if sweeps == limit {
                        return Err(not_converged(limit, "evaluation sweeps", delta));
                    }
                    delta = evaluate(&c, unvisited, gamma, &mut v, &policy, &mut report);
                    sweeps += 1;
                }
            }
        }
    }
    if !report.converged {
        return Err(not_converged(
            max_iterations,
            "iterations",
            report.last_max_change,
        ));
    }
    let mut q = q0;
    for (p, qp) in q.iter_mut().enumerate() {
        if c.known[p] {
            *qp = c.backup(p, gamma, &v);
        }
    }
    unvisited.finish(&mut q, &c.known, gamma, || c.lowest_reward())?;
    Ok((QTable::from_values(na, 0.0, q)?, report))
}

/// Checks the parameters the two planners share.
fn check_common(gamma: f64, tolerance: f64, unvisited: Unvisited) -> Result<()> {
    param::discount("gamma", gamma)?;
    param::check(
        "tolerance",
        tolerance,
        tolerance > 0.0 && tolerance.is_finite(),
        "a finite tolerance > 0",
    )?;
    unvisited.check()?;
    Ok(())
}

impl PolicyIterationBuilder {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// Evaluation stops once the largest change in a sweep is below this, and the planner once
    /// the greedy sweep changes no value by this much (finite, > 0).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.params.tolerance = tolerance;
        self
    }

    /// The most policy improvements.
    pub fn max_iterations(mut self, max_iterations: u64) -> Self {
        self.params.max_iterations = max_iterations;
        self
    }

    /// The most sweeps of one policy evaluation.
    pub fn max_evaluation_sweeps(mut self, max_evaluation_sweeps: u64) -> Self {
        self.params.max_evaluation_sweeps = max_evaluation_sweeps;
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
    pub fn build(self) -> Result<PolicyIteration> {
        self.check()
    }
}

impl ParamGuard for PolicyIterationBuilder {
    type Checked = PolicyIteration;
    type Error = Error;

    fn check(self) -> Result<PolicyIteration> {
        let p = self.params;
        check_common(p.gamma, p.tolerance, p.unvisited)?;
        Ok(p)
    }
}

impl ModifiedPolicyIterationBuilder {
    /// The discount, in [0, 1).
    pub fn gamma(mut self, gamma: f64) -> Self {
        self.params.gamma = gamma;
        self
    }

    /// Stop once the greedy sweep changes no value by this much (finite, > 0).
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.params.tolerance = tolerance;
        self
    }

    /// Evaluation sweeps after each improvement (0: value iteration).
    pub fn sweeps(mut self, sweeps: u64) -> Self {
        self.params.sweeps = sweeps;
        self
    }

    /// The most iterations (improvement and evaluation).
    pub fn max_iterations(mut self, max_iterations: u64) -> Self {
        self.params.max_iterations = max_iterations;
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
    pub fn build(self) -> Result<ModifiedPolicyIteration> {
        self.check()
    }
}

impl ParamGuard for ModifiedPolicyIterationBuilder {
    type Checked = ModifiedPolicyIteration;
    type Error = Error;

    fn check(self) -> Result<ModifiedPolicyIteration> {
        let p = self.params;
        check_common(p.gamma, p.tolerance, p.unvisited)?;
        Ok(p)
    }
}
