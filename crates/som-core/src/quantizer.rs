//! A map as a state encoder: somrl-traits' `Quantizer` and `AdaptiveQuantizer`, for slices,
//! `Vec`s, nalgebra vectors and fixed-size arrays (`[T; K]`, quantized in place: a robot's
//! `[f64; 3]` observation needs no `Vec` per step).

use crate::{Error, Float, Neighborhood, Som};
use somrl_traits::{AdaptiveQuantizer, PrototypeMap, Quantizer, StateId};

macro_rules! quantizer_for {
    ($x:ty, [$($generics:tt)*], $v:ident => $slice:expr) => {
        impl<T: Float, N, $($generics)*> Quantizer<$x> for Som<T, N> {
            type Error = Error;
            fn n_states(&self) -> usize {
                self.n_units()
            }
            /// The best-matching unit of `x`.
            fn quantize(&self, $v: &$x) -> Result<StateId, Error> {
                self.best_matching_unit($slice).map(StateId::new)
            }
        }

        impl<T: Float, N: Neighborhood, $($generics)*> AdaptiveQuantizer<$x> for Som<T, N> {
            /// One online step of eq. 2 on `x` at `step`; returns the winner that was moved
            /// toward `x`.
            fn adapt(&mut self, $v: &$x, step: u64) -> Result<StateId, Error> {
                self.step($slice, step).map(StateId::new)
            }
        }
    };
}

quantizer_for!([T], [], x => x);
quantizer_for!(Vec<T>, [], x => x.as_slice());
quantizer_for!(nalgebra::DVector<T>, [], x => x.as_slice());
quantizer_for!([T; K], [const K: usize], x => x.as_slice());

/// The map's units as prototypes (Smith's action map is a SOM over motor commands).
///
/// ```
/// use som_core::{Gaussian, Lattice, Som};
/// use somrl_traits::{Constant, PrototypeMap};
/// let rule = Gaussian::new(Constant::new(0.5)?, Constant::new(0.1)?);
/// let mut m = Som::<f64, _>::new(Lattice::rectangular(1, 3)?, 2, rule)?;
/// m.pull(&[1.0, -1.0], 2, 0)?;
/// assert_eq!(m.prototype(2), Some(&[0.5, -0.5][..])); // the unit chosen, not the nearest
/// assert!(m.pull(&[1.0], 2, 0).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
impl<N: Neighborhood> PrototypeMap for Som<f64, N> {
    type Error = Error;
    fn n_units(&self) -> usize {
        Som::n_units(self)
    }
    fn dim(&self) -> usize {
        Som::dim(self)
    }
    fn prototype(&self, unit: usize) -> Option<&[f64]> {
        self.unit_weights(unit).ok()
    }
    /// [`Som::update`] with `unit` as the winner.
    fn pull(&mut self, x: &[f64], unit: usize, step: u64) -> Result<(), Error> {
        self.update(x, unit, step)
    }
}
