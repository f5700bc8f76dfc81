use crate::error::Result;
use rand::{Rng, RngExt};
use somrl_traits::{ActionId, Environment, NonFinite, Step, param};

/// Adds Gaussian noise of standard deviation `sigma` to each component of a continuous
/// observation (`Vec<f64>`, `[f64; N]`: any `AsMut<[f64]>`), at every reset and step: a sensor
/// noisier than the simulated one. The noise is drawn from the caller's rng, by the Box-Muller
/// transform (two `f64` draws per component, `sqrt(-2 ln u1) cos(2 pi u2)` with `u1` in (0, 1]),
/// so the same seed gives the same noise, bit for bit.
///
/// A noisy value that is not finite (an observation near `f64::MAX`) is an error,
/// [`NonFinite`] in the inner world's error type, rather than an infinity passed on. Other
/// errors are the inner world's, unchanged.
///
/// ```
/// use qlearn::ObservationNoise;
/// use somrl_traits::{ActionId, Environment, Rng, Step};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// /// A world that always observes (1, 2).
/// struct Still;
/// impl Environment for Still {
///     type Observation = [f64; 2];
///     type Error = qlearn::Error;
///     fn n_actions(&self) -> usize { 1 }
///     fn reset<R: Rng + ?Sized>(&mut self, _: &mut R) -> qlearn::Result<[f64; 2]> { Ok([1.0, 2.0]) }
///     fn step<R: Rng + ?Sized>(&mut self, _: ActionId, _: &mut R) -> qlearn::Result<Step<[f64; 2]>> {
///         Ok(Step::new([1.0, 2.0], 0.0, false, false))
///     }
/// }
///
/// let mut env = ObservationNoise::new(Still, 0.1)?;
/// let mut rng = StdRng::seed_from_u64(0);
/// let x = env.reset(&mut rng)?;
/// assert!(x != [1.0, 2.0] && (x[0] - 1.0).abs() < 1.0 && (x[1] - 2.0).abs() < 1.0);
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationNoise<E> {
    env: E,
    sigma: f64,
}

impl<E> ObservationNoise<E>
where
    E: Environment,
    E::Observation: AsMut<[f64]>,
    E::Error: From<NonFinite>,
{
    /// `env` with noise of standard deviation `sigma` (finite, >= 0; 0 adds nothing and draws
    /// nothing).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) for a NaN, infinite or
    /// negative `sigma`.
    pub fn new(env: E, sigma: f64) -> Result<Self> {
        Ok(Self {
            env,
            sigma: param::non_negative("sigma", sigma)?,
        })
    }

    /// The standard deviation of the noise.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    fn add_noise<R: Rng + ?Sized>(
        &self,
        x: &mut E::Observation,
        rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        if self.sigma == 0.0 {
            return Ok(());
        }
        for (i, v) in x.as_mut().iter_mut().enumerate() {
            let u1 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random();
            let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            let noisy = *v + self.sigma * z;
            if !noisy.is_finite() {
                return Err(NonFinite::at("noisy observation", i, noisy).into());
            }
            *v = noisy;
        }
        Ok(())
    }
}

wrapper!(ObservationNoise where E::Observation: AsMut<[f64]>, E::Error: From<NonFinite>);

impl<E> super::Hooks<E> for ObservationNoise<E>
where
    E: Environment,
    E::Observation: AsMut<[f64]>,
    E::Error: From<NonFinite>,
{
    fn after_reset<R: Rng + ?Sized>(
        &mut self,
        first: &mut E::Observation,
        rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.add_noise(first, rng)
    }

    fn after_step<R: Rng + ?Sized>(
        &mut self,
        _executed: ActionId,
        step: &mut Step<E::Observation>,
        rng: &mut R,
    ) -> std::result::Result<(), E::Error> {
        self.add_noise(&mut step.observation, rng)
    }
}
