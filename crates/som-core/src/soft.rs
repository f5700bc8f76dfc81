//! A map as a soft state encoder: the membership of an observation in every unit, through
//! somrl-traits' `SoftQuantizer`.

use crate::activation::check_len;
use crate::error::Result;
use crate::{AnyNeighborhood, Error, Float, Som};
use somrl_traits::{Quantizer, SoftQuantizer, StateId, param};

/// How [`SoftSom`] shares an observation between units. Every rule gives memberships that are
/// finite, non-negative and sum to 1, the winner's the largest.
///
/// - [`Membership::lattice_gaussian`]: exp(-d_lattice(c, j)^2 / (2 sigma^2)) around the winner
///   c, normalized: the shape of the Gaussian neighbourhood of training (Smith, MiniSom), so a
///   learner shares values between units that are neighbours on the map. It depends on `x`
///   only through its winner.
/// - [`Membership::inverse_distance`]: Shepard's inverse-distance weights d_j^-p over the `k`
///   units nearest to `x` in input space (0 for the others), normalized: the sharing follows how
///   far `x` is from each unit. An `x` equal to a unit's weights belongs to it entirely,
///   shared equally with any other of the `k` nearest that holds the same weights (with `k` 1,
///   only the winner: the lowest index).
///
/// ```
/// use som_core::Membership;
/// assert!(Membership::lattice_gaussian(1.0).is_ok());
/// assert!(Membership::lattice_gaussian(0.0).is_err());
/// assert!(Membership::inverse_distance(2.0, 4).is_ok());
/// assert!(Membership::inverse_distance(2.0, 0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Membership(Rule);

#[derive(Debug, Clone, Copy, PartialEq)]
enum Rule {
    LatticeGaussian { two_sigma2: f64 },
    InverseDistance { power: f64, k: usize },
}

impl Membership {
    /// A Gaussian of the lattice distance around the winner, of width `sigma` (in grid
    /// spacings).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (named `sigma`) unless `sigma` is finite, > 0 and 2 sigma^2
    /// is finite and > 0 (sigma in about [1e-154, 1e154]).
    pub fn lattice_gaussian(sigma: f64) -> Result<Self> {
        let sigma = param::positive("sigma", sigma)?;
        let two_sigma2 = 2.0 * sigma * sigma;
        let ok = two_sigma2.is_finite() && two_sigma2 > 0.0;
        param::check(
            "sigma",
            sigma,
            ok,
            "a width whose 2 sigma^2 is finite and > 0",
        )?;
        Ok(Self(Rule::LatticeGaussian { two_sigma2 }))
    }

    /// Inverse distances d_j^-`power` over the `k` nearest units (`k` at least 1; at most the
    /// map's units, checked by [`SoftSom::new`]), normalized.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a `power` that is not finite and > 0 (named `power`) or
    /// a `k` of 0 (named `k`).
    pub fn inverse_distance(power: f64, k: usize) -> Result<Self> {
        let power = param::positive("power", power)?;
        let k = param::nonzero("k", k)?;
        Ok(Self(Rule::InverseDistance { power, k }))
    }

    /// Checks that the rule fits a map of `units` units (an inverse-distance `k` <= units).
    pub(crate) fn check_units(self, units: usize) -> Result<()> {
        if let Rule::InverseDistance { k, .. } = self.0 {
            param::at_most("k", k, units, "a count of units in 1..=units of the map")?;
        }
        Ok(())
    }
}

/// A [`Som`] with a [`Membership`] rule: a `somrl_traits::SoftQuantizer`, whose hard state is
/// the best-matching unit and whose memberships share the observation between units, so that a
/// learner (`qlearn::SoftAgent`) shares values between neighbouring states.
///
/// ```
/// use som_core::{Lattice, Membership, SoftSom, Som, Touzet};
/// use somrl_traits::{SoftQuantizer, StateId};
///
/// // Three units on a line at 0, 1 and 2.
/// let som = Som::<f64>::with_weights(
///     Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 1.0, 2.0],
/// )?;
/// let soft = SoftSom::new(som, Membership::inverse_distance(1.0, 2)?)?;
/// let mut m = [0.0; 3];
/// // 0.25 is 0.25 from unit 0 and 0.75 from unit 1: weights 1/0.25 and 1/0.75.
/// assert_eq!(soft.memberships(&[0.25][..], &mut m)?, StateId::new(0));
/// assert!((m[0] - 0.75).abs() < 1e-12 && (m[1] - 0.25).abs() < 1e-12 && m[2] == 0.0);
/// // On a unit exactly: all of it.
/// soft.memberships(&[1.0][..], &mut m)?;
/// assert_eq!(m, [0.0, 1.0, 0.0]);
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct SoftSom<T: Float, N = AnyNeighborhood> {
    som: Som<T, N>,
    membership: Membership,
}

impl<T: Float, N> SoftSom<T, N> {
    /// `som` with the membership rule `membership`.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] (named `k`) for an inverse-distance rule over more units than
    /// the map has.
    pub fn new(som: Som<T, N>, membership: Membership) -> Result<Self> {
        membership.check_units(som.n_units())?;
        Ok(Self { som, membership })
    }

    /// The map.
    pub fn som(&self) -> &Som<T, N> {
        &self.som
    }

    /// The map, to train further. Training keeps its lattice; a map put in its place with
    /// fewer units than an inverse-distance rule's `k` shares each observation among all of
    /// its units.
    pub fn som_mut(&mut self) -> &mut Som<T, N> {
        &mut self.som
    }

    /// The membership rule.
    pub fn membership(&self) -> Membership {
        self.membership
    }

    /// The map, giving up the rule.
    pub fn into_som(self) -> Som<T, N> {
        self.som
    }

    /// The membership of `x` in every unit, into `out` (one value per unit); returns the
    /// best-matching unit. Cost O(units x dim) (plus O(units) memory for an inverse-distance
    /// rule over fewer than all units).
    ///
    /// ```
    /// use som_core::{Lattice, Membership, SoftSom, Som, Touzet};
    ///
    /// let som = Som::<f64>::with_weights(
    ///     Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 1.0, 2.0],
    /// )?;
    /// // Shared with the lattice neighbours of the winner (unit 2), by exp(-d^2 / 2).
    /// let soft = SoftSom::new(som, Membership::lattice_gaussian(1.0)?)?;
    /// let mut m = [0.0; 3];
    /// assert_eq!(soft.memberships_of(&[1.8], &mut m)?, 2);
    /// assert!(m[2] > m[1] && m[1] > m[0] && m[0] > 0.0);
    /// assert!((m.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    /// # Ok::<(), som_core::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// The errors of [`Som::best_matching_unit`] for `x`; [`Error::LengthMismatch`] if `out`
    /// does not hold one value per unit.
    pub fn memberships_of(&self, x: &[T], out: &mut [f64]) -> Result<usize> {
        memberships(&self.som, self.membership, x, out)
    }
}

/// The membership of `x` in every unit of `som` by `rule` (its `k` checked against the map),
/// into `out`; returns the best-matching unit. [`SoftSom::memberships_of`] and the weighted
/// vote of [`Som::predict`] share it.
pub(crate) fn memberships<T: Float, N>(
    som: &Som<T, N>,
    rule: Membership,
    x: &[T],
    out: &mut [f64],
) -> Result<usize> {
    som.check_sample(x)?;
    check_len("membership buffer", som.n_units(), out.len())?;
    match rule.0 {
        Rule::LatticeGaussian { two_sigma2 } => {
            let c = som.winner_unchecked(x);
            for (j, o) in out.iter_mut().enumerate() {
                *o = (-som.lattice.squared_distance(c, j) / two_sigma2).exp();
            }
            // exp(0) = 1 at the winner: the sum is in [1, units], finite.
            normalize(out);
            Ok(c)
        }
        Rule::InverseDistance { power, k } => {
            // The winner as the search finds it (not the smallest root, which two
            // different squared distances can share); NaN marks the units left out.
            let c = if k == som.n_units() {
                som.activate(x, out)?;
                som.winner_unchecked(x)
            } else {
                out.fill(f64::NAN);
                let best = som.k_best_unchecked(x, k);
                for &j in &best {
                    out[j] = som.distance.between(x, som.weights.row(j));
                }
                best[0]
            };
            let nearest = out[c];
            if nearest.is_nan() {
                // Not reached by the distances of this crate (finite, or +inf on overflow);
                // kept so that a NaN could never reach the memberships: the winner takes all.
                out.fill(0.0);
                out[c] = 1.0;
                return Ok(c);
            }
            // (d_min / d_j)^p rather than d_j^-p: the same weights once normalized, and in
            // [0, 1] whatever the distances (1/d overflows for tiny d; inf/inf is NaN).
            for d in out.iter_mut() {
                *d = if d.is_nan() {
                    0.0
                } else if *d <= nearest {
                    1.0
                } else {
                    (nearest / *d).powf(power)
                };
            }
            normalize(out);
            Ok(c)
        }
    }
}

/// Divides by the sum, which the callers keep in [1, len].
fn normalize(out: &mut [f64]) {
    let sum: f64 = out.iter().sum();
    for v in out.iter_mut() {
        *v /= sum;
    }
}

macro_rules! soft_quantizer_for {
    ($x:ty, [$($generics:tt)*], $v:ident => $slice:expr) => {
        impl<T: Float, N, $($generics)*> Quantizer<$x> for SoftSom<T, N> {
            type Error = Error;
            fn n_states(&self) -> usize {
                self.som.n_units()
            }
            /// The best-matching unit of `x`.
            fn quantize(&self, $v: &$x) -> Result<StateId> {
                self.som.best_matching_unit($slice).map(StateId::new)
            }
        }

        impl<T: Float, N, $($generics)*> SoftQuantizer<$x> for SoftSom<T, N> {
            /// [`SoftSom::memberships_of`].
            fn memberships(&self, $v: &$x, out: &mut [f64]) -> Result<StateId> {
                self.memberships_of($slice, out).map(StateId::new)
            }
        }
    };
}

soft_quantizer_for!([T], [], x => x);
soft_quantizer_for!(Vec<T>, [], x => x.as_slice());
soft_quantizer_for!(nalgebra::DVector<T>, [], x => x.as_slice());
soft_quantizer_for!([T; K], [const K: usize], x => x.as_slice());
