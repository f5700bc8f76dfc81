//! Saving and loading [`Layers`] (feature `serde`): the blocks with built-in distances, their
//! user and distance weights. A loaded file is checked as [`Layers::new`] checks its blocks, and
//! its distance weights must be finite and > 0, one per block; a layer with a custom distance
//! cannot be saved (a closure has no file form), and saving one is an error.

use super::{BlockDistance, Kind, Layer, Layers};
use crate::{Error, Float};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    name: String,
    len: usize,
    #[serde(with = "somrl_traits::serde_float::value")]
    weight: f64,
    distance: BlockDistance,
    #[serde(with = "somrl_traits::serde_float::option_vec", default)]
    dimension_weights: Option<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayersFile {
    layers: Vec<LayerFile>,
    #[serde(with = "somrl_traits::serde_float::vec")]
    distance_weights: Vec<f64>,
}

impl<T: Float> Serialize for Layers<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let layers = self
            .layers
            .iter()
            .map(|l| match &l.kind {
                Kind::Builtin(distance, v) => Ok(LayerFile {
                    name: l.name.clone(),
                    len: l.len,
                    weight: l.weight,
                    distance: *distance,
                    dimension_weights: v.clone(),
                }),
                Kind::Custom(_) => Err(serde::ser::Error::custom(format!(
                    "layer `{}` has a custom distance, which cannot be saved: expected built-in \
                     block distances only",
                    l.name
                ))),
            })
            .collect::<Result<Vec<_>, S::Error>>()?;
        LayersFile {
            layers,
            distance_weights: self.distance_weights.clone(),
        }
        .serialize(s)
    }
}

impl<'de, T: Float> Deserialize<'de> for Layers<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let file = LayersFile::deserialize(d)?;
        from_file(file).map_err(serde::de::Error::custom)
    }
}

/// The layers of a file, checked.
fn from_file<T: Float>(file: LayersFile) -> crate::Result<Layers<T>> {
    let n = file.layers.len();
    if file.distance_weights.len() != n {
        return Err(Error::DimensionMismatch {
            expected: n,
            found: file.distance_weights.len(),
        });
    }
    if let Some(c) = file
        .distance_weights
        .iter()
        .find(|c| !(c.is_finite() && **c > 0.0))
    {
        return Err(somrl_traits::InvalidParameter::new(
            "distance_weights",
            *c,
            "finite distance weights > 0, as Layers::normalize_on makes",
        )
        .into());
    }
    let blocks = file
        .layers
        .into_iter()
        .map(|l| {
            let layer = Layer::new(l.name, l.len, l.distance).weight(l.weight);
            match l.dimension_weights {
                Some(v) => layer.dimension_weights(v),
                None => layer,
            }
        })
        .collect();
    let mut layers = Layers::new(blocks)?;
    layers.distance_weights = file.distance_weights;
    layers.refresh_weights()?;
    Ok(layers)
}

#[cfg(test)]
mod tests {
    use crate::{BlockDistance, Dataset, Layer, Layers, UnitDistance};

    #[test]
    fn layers_round_trip_and_crafted_files_are_refused() {
        let mut layers = Layers::new(vec![
            Layer::<f64>::new("sonar", 2, BlockDistance::SumOfSquares).weight(2.0),
            Layer::new("bumper", 1, BlockDistance::Manhattan).dimension_weights(vec![0.5]),
        ])
        .unwrap();
        let rows = Dataset::new(&[0.0, 0.1, 1.0, 3.0, 0.2, 0.0, 1.0, 0.7, 1.0], 3).unwrap();
        layers.normalize_on(&rows).unwrap();
        let json = serde_json::to_string(&layers).unwrap();
        let back: Layers<f64> = serde_json::from_str(&json).unwrap();
        assert_eq!(back.weights(), layers.weights());
        assert_eq!(back.distance_weights(), layers.distance_weights());
        let (x, w) = ([1.0, 2.0, 3.0], [0.5, 0.0, 1.0]);
        assert_eq!(back.distance(&x, &w), layers.distance(&x, &w));
        for bad in [
            json.replace("\"len\":2", "\"len\":0"),
            json.replace("\"bumper\"", "\"sonar\""),
            json.replace("\"distance_weights\":[", "\"distance_weights\":[\"-1\","),
            json.replace(
                "\"dimension_weights\":[\"0.5\"]",
                "\"dimension_weights\":[\"0.5\",\"1\"]",
            ),
            json.replace("\"weight\":\"2\"", "\"weight\":\"0\""),
            json.replace("\"layers\"", "\"extra\":1,\"layers\""),
        ] {
            assert_ne!(bad, json, "the crafted file differs");
            assert!(serde_json::from_str::<Layers<f64>>(&bad).is_err(), "{bad}");
        }
        let custom = Layers::new(vec![Layer::custom("c", 1, |_: &[f64], _: &[f64]| 0.0)]).unwrap();
        assert!(serde_json::to_string(&custom).is_err());
    }
}
