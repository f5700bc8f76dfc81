//! Planning between real steps: what the agent does with its table after learning from a real
//! step and before choosing its next action (Sutton and Barto's Dyna architecture, section 8.2).

use crate::QTable;
use rand::Rng;
use somrl_traits::Transition;

/// Something done after every real step, on the table the agent learns into: planning updates
/// on a model learned from the real steps (Dyna-Q, prioritized sweeping: vsam's
/// `DynaQPlanner` and `PrioritizedSweepingPlanner`), or anything else that reads or improves
/// the values between steps.
///
/// [`Agent::step_planned`](crate::Agent::step_planned) calls [`plan`](Planner::plan) once per
/// real step, after the agent's own update of that step and before it chooses its next action
/// from the table (so that the action is chosen on the planned values, as in the book's tabular
/// Dyna-Q, steps (d) to (f) before (b)); [`Trainer::train_planned`](crate::Trainer::train_planned)
/// runs whole episodes so. `()` plans nothing: [`Agent::step`](crate::Agent::step) is
/// `step_planned` with `()`.
///
/// A planner must keep its cost bounded by what its documentation states (say `n` updates per
/// real step) and must leave every value finite: the table's own setters refuse non-finite
/// values.
///
/// ```
/// use qlearn::{Planner, QTable};
/// use rand::Rng;
/// use somrl_traits::{ActionId, StateId, Transition};
///
/// /// Counts the real steps it is shown, and writes nothing.
/// #[derive(Default)]
/// struct Count(u64);
/// impl Planner for Count {
///     fn plan<R: Rng + ?Sized>(&mut self, _table: &mut QTable, _real: &Transition, _rng: &mut R) -> qlearn::Result<()> {
///         self.0 += 1;
///         Ok(())
///     }
/// }
/// let mut table = QTable::new(2, 2, 0.0)?;
/// let real = Transition::new(StateId::new(0), ActionId::new(1), 1.0, StateId::new(1), true);
/// let mut count = Count::default();
/// count.plan(&mut table, &real, &mut rand::rngs::StdRng::seed_from_u64(0))?;
/// # use rand::SeedableRng;
/// assert_eq!(count.0, 1);
/// # Ok::<(), qlearn::Error>(())
/// ```
pub trait Planner {
    /// After the agent has learned from the real step `real` (its states as the agent's encoder
    /// gave them), before it chooses its next action: plan on `table`.
    ///
    /// # Errors
    ///
    /// The planner's own: a table's error as it is (an update that would overflow is
    /// [`Error::Overflow`](crate::Error::Overflow)), any other as
    /// [`Error::Planner`](crate::Error::Planner) (a model that cannot record `real`).
    fn plan<R: Rng + ?Sized>(
        &mut self,
        table: &mut QTable,
        real: &Transition,
        rng: &mut R,
    ) -> crate::Result<()>;
}

/// Plans nothing: the agent without planning.
impl Planner for () {
    #[inline(always)]
    fn plan<R: Rng + ?Sized>(
        &mut self,
        _: &mut QTable,
        _: &Transition,
        _: &mut R,
    ) -> crate::Result<()> {
        Ok(())
    }
}

impl<P: Planner + ?Sized> Planner for &mut P {
    fn plan<R: Rng + ?Sized>(
        &mut self,
        table: &mut QTable,
        real: &Transition,
        rng: &mut R,
    ) -> crate::Result<()> {
        (**self).plan(table, real, rng)
    }
}
