//! Wrappers: each an [`Environment`](somrl_traits::Environment) around any `Environment`,
//! changing one thing about it (Gymnasium's wrappers).

use rand::Rng;
use somrl_traits::{ActionId, Step};

/// What a wrapper changes around the inner world's calls; everything else of its
/// [`Environment`](somrl_traits::Environment) is the inner world's (written once, by
/// [`wrapper!`]).
trait Hooks<E: somrl_traits::Environment> {
    /// After the inner world's reset has given `first` (not called when the reset failed).
    fn after_reset<R: Rng + ?Sized>(
        &mut self,
        first: &mut E::Observation,
        rng: &mut R,
    ) -> Result<(), E::Error>;

    /// The action the inner world executes when the agent chooses `action`: by default that one.
    fn executed<R: Rng + ?Sized>(&mut self, action: ActionId, rng: &mut R) -> ActionId {
        let _ = rng;
        action
    }

    /// After the inner world has executed `executed` and given `step` (not called when the step
    /// failed).
    fn after_step<R: Rng + ?Sized>(
        &mut self,
        executed: ActionId,
        step: &mut Step<E::Observation>,
        rng: &mut R,
    ) -> Result<(), E::Error>;
}

/// The parts every wrapper `$wrapper<E>` (holding its inner world in a field `env`) has alike:
/// the accessors `inner` and `into_inner`, and the `Environment` impl that keeps the
/// inner world's observation, error and actions and runs its `reset` and `step` through the
/// wrapper's [`Hooks`]. `where` adds bounds on `E` beyond `E: Environment`.
macro_rules! wrapper {
    ($wrapper:ident $(where $($bound:tt)+)?) => {
        impl<E: somrl_traits::Environment> $wrapper<E> $(where $($bound)+)? {
            /// The inner world.
            pub fn inner(&self) -> &E {
                &self.env
            }

            /// The inner world, owned.
            pub fn into_inner(self) -> E {
                self.env
            }
        }

        impl<E: somrl_traits::Environment> somrl_traits::Environment for $wrapper<E>
        $(where $($bound)+)?
        {
            type Observation = E::Observation;
            type Error = E::Error;

            fn n_actions(&self) -> usize {
                self.env.n_actions()
            }

            fn reset<R: rand::Rng + ?Sized>(
                &mut self,
                rng: &mut R,
            ) -> std::result::Result<E::Observation, E::Error> {
                let mut first = self.env.reset(rng)?;
                super::Hooks::<E>::after_reset(self, &mut first, rng)?;
                Ok(first)
            }

            fn step<R: rand::Rng + ?Sized>(
                &mut self,
                action: somrl_traits::ActionId,
                rng: &mut R,
            ) -> std::result::Result<somrl_traits::Step<E::Observation>, E::Error> {
                let executed = super::Hooks::<E>::executed(self, action, rng);
                let mut step = self.env.step(executed, rng)?;
                super::Hooks::<E>::after_step(self, executed, &mut step, rng)?;
                Ok(step)
            }
        }
    };
}

mod observation_noise;
mod sticky_actions;
mod time_limit;

pub use observation_noise::ObservationNoise;
pub use sticky_actions::StickyActions;
pub use time_limit::TimeLimit;
