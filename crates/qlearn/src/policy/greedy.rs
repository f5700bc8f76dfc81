use super::check_values;
use crate::error::{Error, Result};
use crate::table::argmax;
use rand::Rng;
use somrl_traits::{ActionId, Policy};

/// The action of highest value; ties go to the lowest index (so a fresh table always starts with
/// action 0, and runs are reproducible).
///
/// ```
/// use qlearn::Greedy;
/// use somrl_traits::{ActionId, Policy};
/// let mut rng = rand::rngs::StdRng::seed_from_u64(0);
/// # use rand::SeedableRng;
/// assert_eq!(Greedy.choose(&[1.0, 3.0, 3.0], 0, &mut rng)?, ActionId::new(1));
/// assert!(Greedy.choose(&[], 0, &mut rng).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Greedy;

impl Policy for Greedy {
    type Error = Error;

    #[inline]
    fn choose<R: Rng + ?Sized>(
        &self,
        values: &[f64],
        _step: u64,
        _rng: &mut R,
    ) -> Result<ActionId> {
        check_values(values)?;
        Ok(ActionId::new(argmax(values)))
    }
}
