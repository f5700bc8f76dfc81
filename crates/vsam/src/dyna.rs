//! Dyna-Q: learning from real steps and from steps imagined with the learned model.

use crate::error::{Error, Result, discount};
use crate::{StateActionMap, TransitionModel};
use qlearn::{QTable, StepSize};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, Policy, Quantizer, Schedule, StateId, Transition};

/// What a Dyna-Q run gave.
#[derive(Debug, Clone)]
pub struct DynaOutcome {
    /// The learned values.
    pub table: QTable,
    /// The model learned from the real steps.
    pub map: StateActionMap,
    /// Real steps taken.
    pub real_steps: u64,
    /// Planning updates done.
    pub planning_updates: u64,
    /// The length of every episode, in real steps.
    pub episode_lengths: Vec<u64>,
}

/// Dyna-Q (Sutton and Barto, section 8.2): for `episodes` episodes of at most `max_steps` real
/// steps each, act with `policy` on Q, apply the Q-learning update to the real step, record it in
/// the model, then make `planning` further Q-learning updates on (state, action) pairs drawn
/// uniformly from those seen, with outcomes drawn from the model. gamma in [0, 1).
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `gamma` outside [0, 1) or `max_steps` = 0;
/// [`Error::Qlearn`] or [`Error::EmptyModel`] when the table or map of
/// `quantizer.n_states() x env.n_actions()` cannot be built; [`Error::Environment`],
/// [`Error::Encoder`] and [`Error::Policy`] with the error of the environment, quantizer or
/// policy; the errors of [`StateActionMap::record`] for a step it refuses (a state out of
/// range, a non-finite reward, an overflowing count or reward sum); [`Error::Qlearn`] from the
/// step size or when an update would make a Q-value non-finite.
#[allow(clippy::too_many_arguments)]
pub fn dyna_q<E, Q, P, S, R>(
    env: &mut E,
    quantizer: &Q,
    policy: &P,
    step_size: &StepSize<S>,
    gamma: f64,
    planning: usize,
    episodes: u64,
    max_steps: u64,
    rng: &mut R,
) -> Result<DynaOutcome>
where
    E: Environment,
    E::Error: Send + Sync + 'static,
    Q: Quantizer<E::Observation> + ?Sized,
    Q::Error: Send + Sync + 'static,
    P: Policy,
    P::Error: Send + Sync + 'static,
    S: Schedule,
    R: Rng + ?Sized,
{
    let gamma = discount(gamma)?;
    if max_steps == 0 {
        return Err(Error::InvalidParameter {
            name: "max_steps",
            value: 0.0,
            expected: "at least one step per episode",
        });
    }
    let (ns, na) = (quantizer.n_states(), env.n_actions());
    let mut q = QTable::new(ns, na, 0.0)?;
    let mut map = StateActionMap::new(ns, na)?;
    let mut seen: Vec<usize> = Vec::new();
    let mut is_seen = vec![false; ns * na];
    let mut t = 0u64;
    let mut planning_updates = 0u64;
    // Reserve for the common case only: `episodes` is the caller's and may be huge.
    let mut lengths = Vec::with_capacity(episodes.min(1 << 16) as usize);
    let env_err = |e: E::Error| Error::Environment(Box::new(e));
    let enc_err = |e: Q::Error| Error::Encoder(Box::new(e));
    let update = |q: &mut QTable, tr: &Transition, alpha: f64| -> Result<()> {
        let future = if tr.terminated {
            0.0
        } else {
            q.max_value(tr.next_state)?
        };
        let old = q.get(tr.state, tr.action)?;
        q.set(
            tr.state,
            tr.action,
            old + alpha * (tr.reward + gamma * future - old),
        )?;
        Ok(())
    };
    for _ in 0..episodes {
        let mut s = quantizer
            .quantize(&env.reset(rng).map_err(env_err)?)
            .map_err(enc_err)?;
        let mut steps = 0;
        loop {
            let a = policy
                .choose(q.row(s)?, t, rng)
                .map_err(|e| Error::Policy(Box::new(e)))?;
            let out = env.step(a, rng).map_err(env_err)?;
            let s2 = quantizer.quantize(&out.observation).map_err(enc_err)?;
            let tr = Transition::new(s, a, out.reward, s2, out.terminated);
            update(&mut q, &tr, step_size.alpha(t, 1)?)?;
            map.record(&tr)?;
            let p = s.index() * na + a.index();
            if !is_seen[p] {
                is_seen[p] = true;
                seen.push(p);
            }
            for _ in 0..planning {
                let p = seen[rng.random_range(0..seen.len())];
                let (ps, pa) = (StateId::new(p / na), ActionId::new(p % na));
                if let Some(o) = map.sample(ps, pa, rng) {
                    let imagined = Transition::new(ps, pa, o.reward, o.next, o.terminal);
                    update(&mut q, &imagined, step_size.alpha(t, 1)?)?;
                    planning_updates += 1;
                }
            }
            t += 1;
            steps += 1;
            s = s2;
            if out.done() || steps >= max_steps {
                break;
            }
        }
        lengths.push(steps);
    }
    Ok(DynaOutcome {
        table: q,
        map,
        real_steps: t,
        planning_updates,
        episode_lengths: lengths,
    })
}
