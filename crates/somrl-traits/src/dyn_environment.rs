//! [`Environment`] behind `dyn`: a list of different worlds in one `Vec`.

use crate::{ActionId, Environment, Rng, Step};

/// The dyn-compatible face of every [`Environment`], so that different worlds with the same
/// observation and error types can live in one `Vec<Box<dyn DynEnvironment<..>>>`.
///
/// [`Environment`]'s methods are generic over the rng (`R: Rng + ?Sized`), which a trait object
/// cannot carry; these take `&mut dyn Rng` instead. Every `Environment` is a `DynEnvironment`
/// (a blanket impl: nothing to implement), and a `Box` of one is an `Environment` again, so a
/// boxed world goes wherever an `Environment` goes (an episode runner, a trainer). Through the
/// box each draw is one indirect call more; the draws and so the episodes are the same as the
/// unboxed world's for the same seed.
///
/// The methods have names of their own (`dyn_step`, not `step`), so that a type implementing
/// both traits never makes a call ambiguous when both are in scope.
///
/// # Example
///
/// Two different worlds run by one loop:
///
/// ```
/// use somrl_traits::{ActionId, DynEnvironment, Environment, Rng, Step};
/// use somrl_traits::rand::{SeedableRng, rngs::StdRng};
///
/// #[derive(Debug)]
/// struct Never;
/// impl std::fmt::Display for Never {
///     fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result { f.write_str("never") }
/// }
/// impl std::error::Error for Never {}
///
/// /// Ends after `n` steps.
/// struct Countdown { n: u32, left: u32 }
/// impl Environment for Countdown {
///     type Observation = u32;
///     type Error = Never;
///     fn n_actions(&self) -> usize { 1 }
///     fn reset<R: Rng + ?Sized>(&mut self, _: &mut R) -> Result<u32, Never> {
///         self.left = self.n;
///         Ok(self.left)
///     }
///     fn step<R: Rng + ?Sized>(&mut self, _: ActionId, _: &mut R) -> Result<Step<u32>, Never> {
///         self.left -= 1;
///         Ok(Step::new(self.left, 1.0, self.left == 0, false))
///     }
/// }
///
/// let mut worlds: Vec<Box<dyn DynEnvironment<Observation = u32, Error = Never>>> =
///     vec![Box::new(Countdown { n: 2, left: 0 }), Box::new(Countdown { n: 5, left: 0 })];
/// let mut rng = StdRng::seed_from_u64(0);
/// let mut returns = Vec::new();
/// for world in &mut worlds {
///     world.reset(&mut rng)?; // a boxed world is an `Environment`
///     let mut total = 0.0;
///     loop {
///         let step = world.step(ActionId::new(0), &mut rng)?;
///         total += step.reward;
///         if step.done() { break; }
///     }
///     returns.push(total);
/// }
/// assert_eq!(returns, [2.0, 5.0]);
/// # Ok::<(), Never>(())
/// ```
pub trait DynEnvironment {
    /// [`Environment::Observation`].
    type Observation;
    /// [`Environment::Error`].
    type Error: std::error::Error + Send + Sync + 'static;

    /// [`Environment::n_actions`].
    fn dyn_n_actions(&self) -> usize;

    /// [`Environment::reset`] with a dyn rng.
    ///
    /// # Errors
    ///
    /// As [`Environment::reset`].
    fn dyn_reset(&mut self, rng: &mut dyn Rng) -> Result<Self::Observation, Self::Error>;

    /// [`Environment::step`] with a dyn rng.
    ///
    /// # Errors
    ///
    /// As [`Environment::step`].
    fn dyn_step(
        &mut self,
        action: ActionId,
        rng: &mut dyn Rng,
    ) -> Result<Step<Self::Observation>, Self::Error>;
}

impl<E: Environment> DynEnvironment for E {
    type Observation = E::Observation;
    type Error = E::Error;

    fn dyn_n_actions(&self) -> usize {
        self.n_actions()
    }

    fn dyn_reset(&mut self, rng: &mut dyn Rng) -> Result<E::Observation, E::Error> {
        self.reset(rng)
    }

    fn dyn_step(
        &mut self,
        action: ActionId,
        rng: &mut dyn Rng,
    ) -> Result<Step<E::Observation>, E::Error> {
        self.step(action, rng)
    }
}

/// A boxed world (`Box<dyn DynEnvironment<..>>`, with or without `+ Send`) is an
/// [`Environment`].
impl<T: DynEnvironment + ?Sized> Environment for Box<T> {
    type Observation = T::Observation;
    type Error = T::Error;

    fn n_actions(&self) -> usize {
        (**self).dyn_n_actions()
    }

    fn reset<R: Rng + ?Sized>(&mut self, mut rng: &mut R) -> Result<T::Observation, T::Error> {
        // `&mut R` is a sized rng even when `R` is not, so it coerces to `&mut dyn Rng`.
        (**self).dyn_reset(&mut rng)
    }

    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        mut rng: &mut R,
    ) -> Result<Step<T::Observation>, T::Error> {
        (**self).dyn_step(action, &mut rng)
    }
}
