//! Floats that survive a save and a load bit for bit, whatever the reader's JSON parser does
//! (feature `serde`).
//!
//! serde_json reads numbers with a fast algorithm that is off by one unit in the last place for
//! some 17-digit values unless its `float_roundtrip` feature is on, and a crate cannot turn that
//! feature on for its users. So in human-readable formats (JSON, TOML, YAML: those whose
//! serializer says [`is_human_readable`](serde::Serializer::is_human_readable)) the models'
//! floats are written as strings of the shortest decimal that reads back to the same bits
//! (`"0.1"`, `"-2.5e-300"`, `"NaN"` for a value a validator will then refuse), and read back with
//! Rust's correctly rounded parser. Binary formats (bincode, postcard) keep native floats, which
//! are exact already. Plain JSON numbers are still accepted on reading (a hand-written file), and
//! those go through the reader's own number parser.
//!
//! A plain number read into an `f32` goes through the reader's `f64` first (two roundings);
//! the strings this module writes are parsed as `f32` directly.
//!
//! Used through `#[serde(with = "...")]` on the fields of the family's saved types:
//! [`value`] for one float, [`vec`](mod@vec) for a sequence, [`rows`] for a sequence of
//! sequences, [`option`], [`pair`] and [`pairs`].
//!
//! ```
//! #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
//! struct Saved {
//!     #[serde(with = "somrl_traits::serde_float::value")]
//!     rate: f64,
//!     #[serde(with = "somrl_traits::serde_float::vec")]
//!     weights: Vec<f32>,
//! }
//!
//! let saved = Saved { rate: 0.1, weights: vec![1.0 / 3.0, -2.5e-30] };
//! let json = serde_json::to_string(&saved)?;
//! assert_eq!(json, r#"{"rate":"0.1","weights":["0.33333334","-2.5e-30"]}"#);
//! let loaded: Saved = serde_json::from_str(&json)?;
//! assert_eq!(loaded, saved);
//! // A hand-written number is read too.
//! let typed: Saved = serde_json::from_str(r#"{"rate":0.5,"weights":[1]}"#)?;
//! assert_eq!(typed.weights, [1.0]);
//! # Ok::<(), serde_json::Error>(())
//! ```

use serde::de::{self, Deserialize, Deserializer, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeSeq, Serializer};
use std::fmt;
use std::marker::PhantomData;
use std::str::FromStr;

/// The float types written exactly: `f32` and `f64`.
pub trait ExactFloat:
    Copy + fmt::Display + fmt::LowerExp + FromStr + Serialize + for<'de> Deserialize<'de> + Sealed
{
    /// The value of a number the reader parsed as `f64` (a plain JSON number).
    fn from_f64(v: f64) -> Self;
    /// Whether to write the value in scientific form (very large or very small magnitudes),
    /// so that 1e300 is not 301 digits long.
    fn scientific(self) -> bool;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}
use sealed::Sealed;

impl ExactFloat for f64 {
    fn from_f64(v: f64) -> Self {
        v
    }
    fn scientific(self) -> bool {
        let a = self.abs();
        a != 0.0 && !(1e-5..1e16).contains(&a)
    }
}

impl ExactFloat for f32 {
    fn from_f64(v: f64) -> Self {
        // A plain number written for an f32 field: the nearest f32.
        v as f32
    }
    fn scientific(self) -> bool {
        let a = self.abs();
        a != 0.0 && !(1e-5..1e16).contains(&a)
    }
}

/// The shortest decimal that reads back to `v`'s bits (Rust's `Display` and `LowerExp` both
/// print the shortest round-trip digits).
struct Shortest<T>(T);

impl<T: ExactFloat> fmt::Display for Shortest<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.scientific() {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// One float, written exactly; `#[serde(with = "somrl_traits::serde_float::value")]`.
pub mod value {
    use super::*;

    /// Writes `v` as its shortest round-trip string in human-readable formats, natively
    /// otherwise.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
        if s.is_human_readable() {
            s.collect_str(&Shortest(*v))
        } else {
            v.serialize(s)
        }
    }

    /// Reads a float written by [`serialize`], or a plain number.
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is neither a number nor a string that parses
    /// as one.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        if d.is_human_readable() {
            d.deserialize_any(FloatVisitor(PhantomData))
        } else {
            T::deserialize(d)
        }
    }
}

/// A sequence of floats, written exactly; `#[serde(with = "somrl_traits::serde_float::vec")]`
/// on a `Vec<f32>` or `Vec<f64>` (serializing also takes any slice).
pub mod vec {
    use super::*;

    /// Writes each value as [`value::serialize`] does.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(v: &[T], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for x in v {
            seq.serialize_element(&Exact(*x))?;
        }
        seq.end()
    }

    /// Reads a sequence written by [`serialize`] (or of plain numbers). The vector grows with
    /// the values present: a declared length is never trusted for an allocation.
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is not a sequence of floats.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(d: D) -> Result<Vec<T>, D::Error> {
        d.deserialize_seq(SeqVisitor(PhantomData))
    }
}

/// A sequence of sequences of floats (rows of features), written exactly;
/// `#[serde(with = "somrl_traits::serde_float::rows")]` on a `Vec<Vec<f64>>`.
pub mod rows {
    use super::*;

    /// Writes each row as [`vec::serialize`] does.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, R: AsRef<[T]>, S: Serializer>(
        rows: &[R],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(rows.len()))?;
        for row in rows {
            seq.serialize_element(&ExactRow(row.as_ref()))?;
        }
        seq.end()
    }

    /// Reads rows written by [`serialize`] (or of plain numbers), growing with the data present.
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is not a sequence of sequences of floats.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<Vec<T>>, D::Error> {
        d.deserialize_seq(RowsVisitor(PhantomData))
    }
}

/// A float written and read through [`value`]: for floats inside tuples and other shapes the
/// modules do not cover (a `(u64, f64)` count and sum is `(u64, Exact<f64>)`).
///
/// ```
/// use somrl_traits::serde_float::Exact;
/// let json = serde_json::to_string(&(3u64, Exact(0.1f64)))?;
/// assert_eq!(json, r#"[3,"0.1"]"#);
/// let (n, Exact(sum)): (u64, Exact<f64>) = serde_json::from_str(&json)?;
/// assert_eq!((n, sum), (3, 0.1));
/// # Ok::<(), serde_json::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exact<T>(pub T);

impl<T: ExactFloat> Serialize for Exact<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        value::serialize(&self.0, s)
    }
}

impl<'de, T: ExactFloat> Deserialize<'de> for Exact<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        value::deserialize(d).map(Exact)
    }
}

/// A row written through [`vec`](mod@vec).
struct ExactRow<'a, T>(&'a [T]);

impl<T: ExactFloat> Serialize for ExactRow<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        vec::serialize(self.0, s)
    }
}

/// A row read through [`vec`](mod@vec).
struct ExactVec<T>(Vec<T>);

impl<'de, T: ExactFloat> Deserialize<'de> for ExactVec<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        vec::deserialize(d).map(ExactVec)
    }
}

/// Reserved up front at most, whatever length a file declares (the rest grows with the data).
const MAX_RESERVE: usize = 4096;

struct FloatVisitor<T>(PhantomData<T>);

impl<T: ExactFloat> Visitor<'_> for FloatVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a float, as a number or as a string of its decimal digits")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<T, E> {
        Ok(T::from_f64(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<T, E> {
        Ok(T::from_f64(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<T, E> {
        Ok(T::from_f64(v as f64))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<T, E> {
        v.parse()
            .map_err(|_| E::invalid_value(de::Unexpected::Str(v), &self))
    }
}

struct SeqVisitor<T>(PhantomData<T>);

impl<'de, T: ExactFloat> Visitor<'de> for SeqVisitor<T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a sequence of floats")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_RESERVE));
        while let Some(Exact(x)) = seq.next_element::<Exact<T>>()? {
            out.push(x);
        }
        Ok(out)
    }
}

struct RowsVisitor<T>(PhantomData<T>);

impl<'de, T: ExactFloat> Visitor<'de> for RowsVisitor<T> {
    type Value = Vec<Vec<T>>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a sequence of sequences of floats")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Vec<T>>, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_RESERVE));
        while let Some(ExactVec(row)) = seq.next_element::<ExactVec<T>>()? {
            out.push(row);
        }
        Ok(out)
    }
}

/// An optional float, written exactly;
/// `#[serde(with = "somrl_traits::serde_float::option")]` on an `Option<f64>`.
pub mod option {
    use super::*;

    /// Writes `None` as the format's none, `Some(v)` as [`value::serialize`] does.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(v: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            None => s.serialize_none(),
            Some(x) => s.serialize_some(&Exact(*x)),
        }
    }

    /// Reads what [`serialize`] wrote (or a plain number, or null).
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is neither null nor a float.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<T>, D::Error> {
        Ok(Option::<Exact<T>>::deserialize(d)?.map(|Exact(x)| x))
    }
}

/// A sequence of pairs of floats (a calibration curve), written exactly;
/// `#[serde(with = "somrl_traits::serde_float::pairs")]` on a `Vec<(f64, f64)>`.
pub mod pairs {
    use super::*;

    /// Writes each pair as a two-element sequence of [`value::serialize`]d floats.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(v: &[(T, T)], s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(v.len()))?;
        for (a, b) in v {
            seq.serialize_element(&(Exact(*a), Exact(*b)))?;
        }
        seq.end()
    }

    /// Reads pairs written by [`serialize`] (or of plain numbers), growing with the data
    /// present.
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is not a sequence of pairs of floats.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Vec<(T, T)>, D::Error> {
        d.deserialize_seq(PairsVisitor(PhantomData))
    }
}

struct PairsVisitor<T>(PhantomData<T>);

impl<'de, T: ExactFloat> Visitor<'de> for PairsVisitor<T> {
    type Value = Vec<(T, T)>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a sequence of pairs of floats")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<(T, T)>, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(MAX_RESERVE));
        while let Some((Exact(a), Exact(b))) = seq.next_element::<(Exact<T>, Exact<T>)>()? {
            out.push((a, b));
        }
        Ok(out)
    }
}

/// A pair of floats (a point's coordinates), written exactly as a two-element sequence;
/// `#[serde(with = "somrl_traits::serde_float::pair")]` on an `(f64, f64)`.
pub mod pair {
    use super::*;

    /// Writes `(a, b)` as a two-element sequence of [`value::serialize`]d floats.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(v: &(T, T), s: S) -> Result<S::Ok, S::Error> {
        (Exact(v.0), Exact(v.1)).serialize(s)
    }

    /// Reads a pair written by [`serialize`] (or of plain numbers).
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is not a pair of floats.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(d: D) -> Result<(T, T), D::Error> {
        let (Exact(a), Exact(b)) = <(Exact<T>, Exact<T>)>::deserialize(d)?;
        Ok((a, b))
    }
}

/// An optional sequence of floats (a record kept on request), written exactly;
/// `#[serde(with = "somrl_traits::serde_float::option_vec")]` on an `Option<Vec<f64>>`.
pub mod option_vec {
    use super::*;

    /// Writes `None` as the format's none, `Some(v)` as [`vec::serialize`] does.
    ///
    /// # Errors
    ///
    /// The serializer's own error.
    pub fn serialize<T: ExactFloat, S: Serializer>(
        v: &Option<Vec<T>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            None => s.serialize_none(),
            Some(v) => s.serialize_some(&ExactRow(v)),
        }
    }

    /// Reads what [`serialize`] wrote (or plain numbers, or null), growing with the data present.
    ///
    /// # Errors
    ///
    /// The deserializer's error when the value is neither null nor a sequence of floats.
    pub fn deserialize<'de, T: ExactFloat, D: Deserializer<'de>>(
        d: D,
    ) -> Result<Option<Vec<T>>, D::Error> {
        Ok(Option::<ExactVec<T>>::deserialize(d)?.map(|ExactVec(v)| v))
    }
}
