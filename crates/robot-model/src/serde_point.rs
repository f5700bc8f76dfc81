//! Points saved with exact floats (feature `serde`): `[x, y]` as somrl_traits' `serde_float`
//! writes a pair, so that an arena's or a segment's corners reload bit for bit whatever the
//! reader's JSON parser does (nalgebra's own serde writes plain numbers).

use crate::geometry::Point;
use serde::{Deserializer, Serializer};
use somrl_traits::serde_float;

/// One point; `#[serde(with = "crate::serde_point")]`.
pub(crate) fn serialize<S: Serializer>(p: &Point, s: S) -> Result<S::Ok, S::Error> {
    serde_float::pair::serialize(&(p.x, p.y), s)
}

/// One point written by [`serialize`] (or as two plain numbers).
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Point, D::Error> {
    serde_float::pair::deserialize(d).map(|(x, y)| Point::new(x, y))
}

/// A sequence of points; `#[serde(with = "crate::serde_point::many")]`.
pub(crate) mod many {
    use super::*;

    pub(crate) fn serialize<S: Serializer>(points: &[Point], s: S) -> Result<S::Ok, S::Error> {
        let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.x, p.y)).collect();
        serde_float::pairs::serialize(&pairs, s)
    }

    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
        let pairs: Vec<(f64, f64)> = serde_float::pairs::deserialize(d)?;
        Ok(pairs.into_iter().map(|(x, y)| Point::new(x, y)).collect())
    }
}
