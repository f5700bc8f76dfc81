//! Fixed discretizers: readings to states by bins, and products of them.

use crate::error::{Error, Result};
use somrl_traits::{NonFinite, Quantizer, StateId, param};

/// One reading into bins given by their edges: with edges e_0 < e_1 < ... < e_{k-1} the states
/// are x < e_0 (state 0), e_0 <= x < e_1 (state 1), ..., x >= e_{k-1} (state k).
///
/// The NXT study's Qa sonar bins 0-19, 20-39, 40+ cm are `Bins::new(vec![20.0, 40.0])`; Qb's
/// nine 12 cm bins are `Bins::uniform(12.0, 12.0, 8)` (edges 12, 24, ..., 96).
///
/// ```
/// use qlearn::Bins;
/// use somrl_traits::{Quantizer, StateId};
/// let sonar = Bins::new(vec![20.0, 40.0])?;
/// assert_eq!(sonar.n_states(), 3);
/// assert_eq!(sonar.quantize(&19.9)?, StateId::new(0));
/// assert_eq!(sonar.quantize(&20.0)?, StateId::new(1));
/// assert_eq!(sonar.quantize(&255.0)?, StateId::new(2));
/// assert!(sonar.quantize(&f64::NAN).is_err());
/// assert!(Bins::new(vec![40.0, 20.0]).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "BinsParams"))]
pub struct Bins {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::vec"))]
    edges: Vec<f64>,
}

/// The limit on edges, as the error message states it.
const MAX_EDGES_TEXT: &str = "at most Bins::MAX_EDGES = 16777216 edges";

impl Bins {
    /// The largest number of edges: 2^24 (128 MiB of edges, 2^24 + 1 states). It bounds the
    /// memory and time of [`uniform`](Bins::uniform), whose count is a plain number.
    pub const MAX_EDGES: usize = 1 << 24;

    /// Bins with the given edges (finite, strictly increasing; none at all gives one state).
    ///
    /// # Errors
    ///
    /// [`Error::BadEdges`] for the first edge that is not finite or not above the one before,
    /// [`Error::InvalidParameter`] for more than [`MAX_EDGES`](Bins::MAX_EDGES) edges.
    pub fn new(edges: Vec<f64>) -> Result<Self> {
        check_count(edges.len())?;
        for (i, e) in edges.iter().enumerate() {
            if !e.is_finite() || (i > 0 && *e <= edges[i - 1]) {
                return Err(Error::BadEdges {
                    index: i,
                    value: *e,
                });
            }
        }
        Ok(Self { edges })
    }

    /// `count` edges `first, first + width, ...`: `count + 1` states.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] for a width that is not finite and positive or a count above
    /// [`MAX_EDGES`](Bins::MAX_EDGES) (checked before anything is allocated),
    /// [`Error::BadEdges`] when the edges are not finite (they overflow) or not strictly
    /// increasing (a width below the spacing of `f64` at `first`).
    pub fn uniform(first: f64, width: f64, count: usize) -> Result<Self> {
        let ok = width > 0.0 && width.is_finite();
        param::check("width", width, ok, "a finite bin width > 0")?;
        check_count(count)?;
        Self::new((0..count).map(|i| first + width * i as f64).collect())
    }

    /// A binary reading: 0 below `threshold`, 1 at or above it (a bumper pressed at 1).
    ///
    /// # Errors
    ///
    /// [`Error::BadEdges`] for a NaN or infinite threshold.
    pub fn binary(threshold: f64) -> Result<Self> {
        Self::new(vec![threshold])
    }

    /// The edges.
    pub fn edges(&self) -> &[f64] {
        &self.edges
    }
}

impl Quantizer<f64> for Bins {
    type Error = Error;

    fn n_states(&self) -> usize {
        self.edges.len() + 1
    }

    #[inline]
    fn quantize(&self, x: &f64) -> Result<StateId> {
        if !x.is_finite() {
            return Err(Error::NonFinite(NonFinite::new("observation", *x)));
        }
        Ok(StateId::new(self.edges.partition_point(|e| e <= x)))
    }
}

fn check_count(count: usize) -> Result<usize> {
    Ok(param::at_most(
        "count",
        count,
        Bins::MAX_EDGES,
        MAX_EDGES_TEXT,
    )?)
}

/// The product of one discretizer per component of an observation vector: the state is the
/// mixed-radix number of the components' states, the first component most significant.
///
/// The NXT study's Qa is bumpers x current action x three sonar bins (2 x 2 x 3 x 3 = 36 states),
/// Qb bumpers x nine sonar bins (2 x 2 x 9 = 36):
///
/// ```
/// use qlearn::{Bins, Product};
/// use somrl_traits::{Quantizer, StateId};
/// let bumper = Bins::binary(0.5)?;
/// let action = Bins::new(vec![0.5, 1.5])?; // actions 0, 1, 2
/// let qa = Product::new(vec![bumper.clone(), bumper.clone(), action, Bins::new(vec![20.0, 40.0])?])?;
/// let qb = Product::new(vec![bumper.clone(), bumper, Bins::uniform(12.0, 12.0, 8)?])?;
/// assert_eq!((qa.n_states(), qb.n_states()), (36, 36));
/// // left bumper free, right pressed, action 2, sonar 30 cm:
/// assert_eq!(qa.quantize(&[0.0, 1.0, 2.0, 30.0][..])?, StateId::new(((0 * 2 + 1) * 3 + 2) * 3 + 1));
/// assert!(qa.quantize(&[0.0, 1.0][..]).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "ProductParams"))]
pub struct Product {
    parts: Vec<Bins>,
    n_states: usize,
}

impl Product {
    /// The product of `parts`, one per component (at least one; at most 2^32 states in all).
    ///
    /// # Errors
    ///
    /// [`Error::DimensionMismatch`] for no parts, [`Error::TooManyStates`] for more than 2^32
    /// states.
    pub fn new(parts: Vec<Bins>) -> Result<Self> {
        if parts.is_empty() {
            return Err(Error::DimensionMismatch {
                expected: 1,
                found: 0,
            });
        }
        let mut n: usize = 1;
        for p in &parts {
            n = n
                .checked_mul(p.n_states())
                .filter(|n| *n as u64 <= 1 << 32)
                .ok_or(Error::TooManyStates)?;
        }
        Ok(Self { parts, n_states: n })
    }

    /// The number of states: the product of the parts' numbers of states.
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// The discretizers, one per component.
    pub fn parts(&self) -> &[Bins] {
        &self.parts
    }
}

impl Quantizer<[f64]> for Product {
    type Error = Error;

    fn n_states(&self) -> usize {
        self.n_states
    }

    fn quantize(&self, x: &[f64]) -> Result<StateId> {
        if x.len() != self.parts.len() {
            return Err(Error::DimensionMismatch {
                expected: self.parts.len(),
                found: x.len(),
            });
        }
        let mut s = 0;
        for (p, v) in self.parts.iter().zip(x) {
            s = s * p.n_states() + p.quantize(v)?.index();
        }
        Ok(StateId::new(s))
    }
}

impl Quantizer<Vec<f64>> for Product {
    type Error = Error;
    fn n_states(&self) -> usize {
        self.n_states
    }
    fn quantize(&self, x: &Vec<f64>) -> Result<StateId> {
        Quantizer::<[f64]>::quantize(self, x.as_slice())
    }
}

/// The identity on states already discrete (the reference environments observe a `StateId`):
/// checks that the state is below `n_states`.
///
/// ```
/// use qlearn::Tabular;
/// use somrl_traits::{Quantizer, StateId};
/// let t = Tabular::new(10);
/// assert_eq!(t.quantize(&StateId::new(3))?, StateId::new(3));
/// assert!(t.quantize(&StateId::new(10)).is_err());
/// # Ok::<(), qlearn::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Tabular {
    n_states: usize,
}

impl Tabular {
    /// States `0..n_states`.
    pub fn new(n_states: usize) -> Self {
        Self { n_states }
    }
}

impl Quantizer<StateId> for Tabular {
    type Error = Error;
    fn n_states(&self) -> usize {
        self.n_states
    }
    #[inline]
    fn quantize(&self, x: &StateId) -> Result<StateId> {
        if x.index() < self.n_states {
            Ok(*x)
        } else {
            Err(Error::StateOutOfRange {
                state: x.index(),
                n_states: self.n_states,
            })
        }
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BinsParams {
    #[serde(with = "somrl_traits::serde_float::vec")]
    edges: Vec<f64>,
}

#[cfg(feature = "serde")]
impl TryFrom<BinsParams> for Bins {
    type Error = Error;
    fn try_from(p: BinsParams) -> Result<Self> {
        Bins::new(p.edges)
    }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ProductParams {
    parts: Vec<Bins>,
    n_states: usize,
}

#[cfg(feature = "serde")]
impl TryFrom<ProductParams> for Product {
    type Error = Error;
    fn try_from(p: ProductParams) -> Result<Self> {
        let product = Product::new(p.parts)?;
        if product.n_states != p.n_states {
            return Err(Error::ShapeMismatch(
                "the saved number of states is not the product of the parts' numbers of states",
            ));
        }
        Ok(product)
    }
}
