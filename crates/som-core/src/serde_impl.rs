//! Saving and loading maps (feature `serde`). A loaded map is checked like a built one: a valid
//! lattice, a dimension of at least 1, exactly `units x dim` weights, every weight finite.
//!
//! Sizes are checked against the data present before anything is allocated for them: the
//! weights are read first as the file holds them (a vector no longer than the file), and only
//! once `units x dim` equals their number is the map built, so a small file that declares a
//! huge dimension or lattice costs no more than its own size (the map's codebook and scratch
//! are at most about twice the weights read).

use crate::{Distance, Error, Float, Lattice, Som};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use somrl_traits::serde_float::ExactFloat;

#[derive(Serialize)]
#[serde(bound(serialize = "T: ExactFloat, N: Serialize"))]
struct SomRef<'a, T, N> {
    lattice: &'a Lattice,
    dim: usize,
    distance: Distance,
    neighborhood: &'a N,
    #[serde(with = "somrl_traits::serde_float::vec")]
    weights: &'a [T],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(bound(deserialize = "T: ExactFloat, N: Deserialize<'de>"))]
struct SomOwned<T, N> {
    lattice: Lattice,
    dim: usize,
    distance: Distance,
    neighborhood: N,
    #[serde(with = "somrl_traits::serde_float::vec")]
    weights: Vec<T>,
}

impl<T: Float + ExactFloat, N: Serialize> Serialize for Som<T, N> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        SomRef {
            lattice: &self.lattice,
            dim: self.dim,
            distance: self.distance,
            neighborhood: &self.neighborhood,
            weights: &self.weights_flat(),
        }
        .serialize(s)
    }
}

impl<'de, T: Float + ExactFloat, N: Deserialize<'de>> Deserialize<'de> for Som<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let raw = SomOwned::<T, N>::deserialize(d)?;
        let units = raw.lattice.n_units();
        if raw.dim == 0 {
            return Err(serde::de::Error::custom(Error::ZeroDimension));
        }
        // Before `Som::new` allocates units x dim weights: the file must hold them all.
        if units.checked_mul(raw.dim) != Some(raw.weights.len()) {
            return Err(serde::de::Error::custom(Error::WeightShape {
                expected: units.saturating_mul(raw.dim),
                found: raw.weights.len(),
                units,
                dim: raw.dim,
            }));
        }
        let som: Result<Self, Error> =
            Som::with_weights(raw.lattice, raw.dim, raw.neighborhood, &raw.weights)
                .map(|s| s.with_distance(raw.distance));
        som.map_err(serde::de::Error::custom)
    }
}
