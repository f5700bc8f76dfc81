//! Saving and loading maps (feature `serde`). A loaded map is checked like a built one: a valid
//! lattice, a dimension of at least 1, exactly `units x dim` weights, every weight finite.

use crate::{Distance, Error, Float, Lattice, Som};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize)]
struct SomRef<'a, T, N> {
    lattice: &'a Lattice,
    dim: usize,
    distance: Distance,
    neighborhood: &'a N,
    weights: &'a [T],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SomOwned<T, N> {
    lattice: Lattice,
    dim: usize,
    distance: Distance,
    neighborhood: N,
    weights: Vec<T>,
}

impl<T: Float + Serialize, N: Serialize> Serialize for Som<T, N> {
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

impl<'de, T: Float + Deserialize<'de>, N: Deserialize<'de>> Deserialize<'de> for Som<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let raw = SomOwned::<T, N>::deserialize(d)?;
        let som: Result<Self, Error> =
            Som::with_weights(raw.lattice, raw.dim, raw.neighborhood, &raw.weights)
                .map(|s| s.with_distance(raw.distance));
        som.map_err(serde::de::Error::custom)
    }
}
