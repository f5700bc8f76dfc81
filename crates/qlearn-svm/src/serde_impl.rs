//! Saving and loading a generalizer (feature `serde`).
//!
//! What is saved is what the generalizer was trained from (features, labels, label rule, SVM
//! parameters), not linfa's internal model: on load the SVMs are fitted again, which checks
//! every value (finite features of one length, labels per action) and, since linfa's SMO solver
//! is deterministic, gives a generalizer that predicts exactly as the saved one did.

use crate::{Generalizer, LabelRule, SvmParams};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Serialize)]
struct Saved<'a> {
    rule: LabelRule,
    params: SvmParams,
    #[serde(with = "somrl_traits::serde_float::rows")]
    features: &'a [Vec<f64>],
    labels: &'a [Vec<bool>],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Loaded {
    rule: LabelRule,
    params: SvmParams,
    #[serde(with = "somrl_traits::serde_float::rows")]
    features: Vec<Vec<f64>>,
    labels: Vec<Vec<bool>>,
}

impl Serialize for Generalizer {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (features, labels) = self.training();
        Saved {
            rule: self.rule(),
            params: self.params(),
            features,
            labels,
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Generalizer {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let l = Loaded::deserialize(d)?;
        Generalizer::from_training(l.features, l.labels, l.rule, l.params)
            .map_err(serde::de::Error::custom)
    }
}
