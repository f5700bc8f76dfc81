//! Prediction: the values V(s) of the policy followed, learned with traces over states (the
//! book's chapter 12 before control; its 19-state random walk).

use super::sparse::SparseTraces;
use super::{TraceParams, plain_step, td_error, trace_learner, true_online_step};
use crate::error::{Error, Result};
use crate::update::{check_alpha, check_discount};
use somrl_traits::{StateId, param};

/// Checks a prediction step's inputs; returns V(s) and V(s') (0 without a successor).
fn check_step(
    values: &[f64],
    s: StateId,
    reward: f64,
    next: Option<StateId>,
    alpha: f64,
    gamma: f64,
) -> Result<(f64, f64)> {
    let value = |s: StateId| -> Result<f64> {
        let v = *values.get(s.index()).ok_or(Error::StateOutOfRange {
            state: s.index(),
            n_states: values.len(),
        })?;
        Ok(param::finite_value("state value", v)?)
    };
    let v = value(s)?;
    let v_next = next.map(value).transpose()?.unwrap_or(0.0);
    param::finite_value("reward", reward)?;
    check_alpha(alpha)?;
    check_discount(gamma)?;
    Ok((v, v_next))
}

/// TD(lambda) prediction (Sutton and Barto, 2nd ed., section 12.2, tabular; with
/// [`Trace::Accumulating`](super::Trace::Accumulating), the book's figure 12.6): delta =
/// r + gamma V(s') - V(s) (r - V(s) at the end of an episode); the trace of s grows, every state
/// with a trace moves by alpha delta z, then every trace decays by gamma lambda. Sparse (see the
/// [module](crate::traces)); call [`begin_episode`](Self::begin_episode) at each episode's start.
///
/// ```
/// use qlearn::traces::TdLambda;
/// use somrl_traits::StateId;
///
/// let mut v = vec![0.0; 3];
/// let mut td = TdLambda::builder().lambda(0.5).build()?;
/// td.begin_episode();
/// td.update(&mut v, StateId::new(0), 0.0, Some(StateId::new(1)), 0.5, 1.0)?;
/// td.update(&mut v, StateId::new(1), 1.0, None, 0.5, 1.0)?; // the end: reward 1
/// assert_eq!(v, [0.25, 0.5, 0.0]);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TdLambda {
    params: TraceParams,
    traces: SparseTraces,
}

impl TdLambda {
    fn from_params(params: TraceParams) -> Self {
        Self {
            params,
            traces: SparseTraces::default(),
        }
    }

    /// Forgets the traces: call it at the start of every episode.
    pub fn begin_episode(&mut self) {
        self.traces.clear();
    }

    /// Learns from the step s -> `next` with `reward` (`next` is `None` when the episode ended
    /// there: nothing is bootstrapped), step size `alpha` and discount `gamma`; returns the TD
    /// error. Costs O(active states).
    ///
    /// # Errors
    ///
    /// [`Error::StateOutOfRange`] for a state beyond `values`, [`Error::NonFinite`] for a NaN or
    /// infinite reward or V(s), V(s'), [`Error::InvalidParameter`] for alpha outside (0, 1] or
    /// gamma outside [0, 1], [`Error::Overflow`] when the TD error or a new value is not finite,
    /// [`Error::ShapeMismatch`] when the traces hold a state beyond `values`. On an error
    /// `values` and the traces are unchanged.
    pub fn update(
        &mut self,
        values: &mut [f64],
        s: StateId,
        reward: f64,
        next: Option<StateId>,
        alpha: f64,
        gamma: f64,
    ) -> Result<f64> {
        let (v, v_next) = check_step(values, s, reward, next, alpha, gamma)?;
        let td = td_error(reward + gamma * v_next, v)?;
        let step = plain_step(&self.params, s.index(), alpha, gamma, td);
        self.traces.apply(values, &step)?;
        if next.is_none() {
            self.traces.clear();
        }
        Ok(td)
    }
}

trace_learner!(TdLambda, dutch_only = false);

/// True online TD(lambda) (van Seijen and Sutton 2014; Sutton and Barto, 2nd ed., section 12.5,
/// its boxed algorithm, with tabular features; the book's figure 12.8): with V = V(s), V' = V(s')
/// (0 at the end of an episode) and delta = r + gamma V' - V, the dutch trace of s grows, every
/// state moves by alpha (delta + V - V_old) z, s also by -alpha (V - V_old), and V_old = V'. With
/// the cut-off 0 it gives the online lambda-return algorithm's values (the crate's tests check
/// it to 1e-12 on recorded trajectories). Call [`begin_episode`](Self::begin_episode) at each
/// episode's start.
///
/// ```
/// use qlearn::traces::TrueOnlineTdLambda;
/// use somrl_traits::StateId;
///
/// let mut v = vec![0.0; 3];
/// let mut td = TrueOnlineTdLambda::builder().lambda(1.0).cutoff(0.0).build()?;
/// td.begin_episode();
/// td.update(&mut v, StateId::new(0), 0.0, Some(StateId::new(1)), 0.5, 1.0)?;
/// td.update(&mut v, StateId::new(1), 1.0, None, 0.5, 1.0)?;
/// // lambda = 1: each state moved halfway to the return 1 (the Monte Carlo target), online.
/// assert_eq!(v, [0.5, 0.5, 0.0]);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TrueOnlineTdLambda {
    params: TraceParams,
    traces: SparseTraces,
    v_old: f64,
}

impl TrueOnlineTdLambda {
    fn from_params(params: TraceParams) -> Self {
        Self {
            params,
            traces: SparseTraces::default(),
            v_old: 0.0,
        }
    }

    /// Forgets the traces and V_old: call it at the start of every episode.
    pub fn begin_episode(&mut self) {
        self.traces.clear();
        self.v_old = 0.0;
    }

    /// Learns from the step s -> `next` with `reward`, as [`TdLambda::update`] does, with the
    /// true online update; returns the TD error. Costs O(active states).
    ///
    /// # Errors
    ///
    /// Those of [`TdLambda::update`]. On an error `values`, the traces and V_old are unchanged.
    pub fn update(
        &mut self,
        values: &mut [f64],
        s: StateId,
        reward: f64,
        next: Option<StateId>,
        alpha: f64,
        gamma: f64,
    ) -> Result<f64> {
        let (v, v_next) = check_step(values, s, reward, next, alpha, gamma)?;
        let td = td_error(reward + gamma * v_next, v)?;
        let step = true_online_step(&self.params, s.index(), alpha, gamma, td, v, self.v_old);
        self.traces.apply(values, &step)?;
        if next.is_none() {
            self.begin_episode();
        } else {
            self.v_old = v_next;
        }
        Ok(td)
    }
}

trace_learner!(TrueOnlineTdLambda, dutch_only = true);
