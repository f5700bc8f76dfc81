//! Building a state-action map by random exploration, as the VSAM paper does.

use crate::StateActionMap;
use crate::error::{Error, Result};
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, InvalidParameter, Quantizer, Transition};

/// The VSAM paper's exploration (its section 4.1): `steps` times, select an action uniformly at
/// random, find the winner node of the new observation, and memorize it and the reward under the
/// action of the previous node. The environment is reset at the start and whenever an episode
/// ends. Returns the number of (mapped state, action) pairs seen after each step: the coverage
/// curve, which never decreases (divide by [`StateActionMap::pairs_possible`] for a fraction; with
/// the mapped states declared beforehand, as the paper's 70 SOM units, that fraction never
/// decreases either).
///
/// ```
/// use qlearn::{GridWorld, Tabular};
/// use vsam::{StateActionMap, record_random};
/// let mut env = GridWorld::new(5, 5)?;
/// let mut map = StateActionMap::new(25, 4)?;
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// let curve = record_random(&mut env, &Tabular::new(25), &mut map, 600, &mut rng)?;
/// assert_eq!(curve.len(), 600);
/// assert_eq!(map.n_records(), 600);
/// assert!(curve.windows(2).all(|w| w[1] >= w[0]));
/// assert_eq!(*curve.last().unwrap(), map.pairs_seen());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
///
/// As [`record_random_observed`].
pub fn record_random<E, Q, R>(
    env: &mut E,
    quantizer: &Q,
    map: &mut StateActionMap,
    steps: u64,
    rng: &mut R,
) -> Result<Vec<usize>>
where
    E: Environment,
    E::Error: Send + Sync + 'static,
    Q: Quantizer<E::Observation> + ?Sized,
    Q::Error: Send + Sync + 'static,
    R: Rng + ?Sized,
{
    // Reserve for the common case only: `steps` is the caller's and may be huge.
    let mut curve: Vec<usize> = Vec::with_capacity(steps.min(1 << 16) as usize);
    record_random_observed(env, quantizer, map, steps, rng, |m: &StateActionMap| {
        curve.push(m.pairs_seen())
    })?;
    Ok(curve)
}

/// [`record_random`], calling `after_step` with the map after each step instead of returning
/// a curve (to measure coverage your own way, say over a chosen set of states).
///
/// # Errors
///
/// [`Error::InvalidParameter`] naming `n_actions` when the environment's action count differs
/// from the map's, or `n_states` when the quantizer has more states than the map (both checked
/// before the first step); [`Error::Environment`] and [`Error::Encoder`] with the error of the
/// environment or the quantizer; the errors of [`StateActionMap::record`] for a transition it
/// refuses (a state beyond the map, a non-finite reward, an overflowing count or reward sum).
/// The steps recorded before the error stay in the map.
pub fn record_random_observed<E, Q, R>(
    env: &mut E,
    quantizer: &Q,
    map: &mut StateActionMap,
    steps: u64,
    rng: &mut R,
    mut after_step: impl FnMut(&StateActionMap),
) -> Result<()>
where
    E: Environment,
    E::Error: Send + Sync + 'static,
    Q: Quantizer<E::Observation> + ?Sized,
    Q::Error: Send + Sync + 'static,
    R: Rng + ?Sized,
{
    use crate::TransitionModel;
    if env.n_actions() != map.n_actions() {
        return Err(InvalidParameter::new(
            "n_actions",
            env.n_actions() as f64,
            "an environment with as many actions as the map",
        )
        .into());
    }
    // Checked before the first step: a quantizer with more states than the map would fail at
    // the first state beyond it, half-way through a long exploration.
    if quantizer.n_states() > map.n_states() {
        return Err(InvalidParameter::new(
            "n_states",
            quantizer.n_states() as f64,
            "a quantizer with at most as many states as the map",
        )
        .into());
    }
    let env_err = |e: E::Error| Error::Environment(Box::new(e));
    let enc_err = |e: Q::Error| Error::Encoder(Box::new(e));
    let mut state = quantizer
        .quantize(&env.reset(rng).map_err(env_err)?)
        .map_err(enc_err)?;
    for _ in 0..steps {
        let action = ActionId::new(rng.random_range(0..map.n_actions()));
        let step = env.step(action, rng).map_err(env_err)?;
        let next = quantizer.quantize(&step.observation).map_err(enc_err)?;
        map.record(&Transition::new(
            state,
            action,
            step.reward,
            next,
            step.terminated,
        ))?;
        after_step(map);
        state = if step.done() {
            quantizer
                .quantize(&env.reset(rng).map_err(env_err)?)
                .map_err(enc_err)?
        } else {
            next
        };
    }
    Ok(())
}
