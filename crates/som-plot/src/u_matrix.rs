//! The U-matrix: how far each unit's weights are from its neighbours'.

use crate::error::Result;
use crate::{Picture, UnitValues};
use som_core::{Float, Som};
use somrl_traits::NonFinite;
use std::io::Write;

/// The Euclidean distance between the weights of two neighbouring units `a < b`: one border of
/// Ultsch's U-matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeighborDistance {
    /// The lower unit index.
    pub a: usize,
    /// The higher unit index, a lattice neighbour of `a`.
    pub b: usize,
    /// The Euclidean distance between their weight vectors.
    pub distance: f64,
}

/// Ultsch's unified distance matrix of a map: the Euclidean distance between the weights of
/// every pair of lattice neighbours (the *borders*; 4 neighbours a unit on a rectangular
/// lattice, 6 on a hexagonal one, across the seams on a torus), and for each unit the mean of
/// its borders (the *unit values*).
///
/// Two conventions are in use, and this type holds both:
///
/// - the unit values alone, one number a unit: MiniSom's `distance_map(scaling="mean")` before
///   its division by the maximum, somoclu's `umatrix` (both also count the 4 diagonal units of
///   a rectangular lattice, somoclu as the units within 1.5 spacings; here they are not
///   neighbours, as in som-core's [`Som::u_matrix`], which these values equal up to rounding);
///   on a hexagonal lattice they are MiniSom 2.3.6's `distance_map(scaling="mean")` times its
///   maximum, MiniSom's unit (x, y) being this lattice's (row y, column x) (checked to 1e-12
///   against MiniSom in this crate's tests);
/// - the full U-matrix (Ultsch 1990; SOM Toolbox's `som_umat`), with a cell between every two
///   neighbours holding their distance: on a rectangular lattice SOM Toolbox interleaves these
///   cells between the units' ((2 rows - 1) x (2 cols - 1) cells), the unit cells holding the
///   median or (its option `'mean'`, used here) the mean of their borders.
///
/// [`write_png`](Self::write_png) draws the full form in a way that fits hexagons too: each
/// unit's cell in the colour of its unit value, and a band along the boundary between two
/// neighbouring cells in the colour of their distance ([`PictureBuilder::border`](
/// crate::PictureBuilder::border) sets its width; 0 gives the unit values alone). Distances are
/// computed in `f64` from the weights, summed in component order; when that sum overflows or
/// underflows they are recomputed from weights scaled by their largest magnitude, so weights up
/// to `f64::MAX` give finite distances unless the distance itself exceeds `f64::MAX`.
///
/// ```
/// use som_core::{Lattice, Som, Touzet};
/// use som_plot::{Picture, UMatrix};
///
/// // Three units in a row, weights 0, 1 and 3: borders 1 and 2.
/// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 3)?, 1, Touzet::default().into(), &[0.0, 1.0, 3.0])?;
/// let u = UMatrix::of(&som)?;
/// assert_eq!(u.units().values(), &[1.0, 1.5, 2.0]);
/// assert_eq!(u.units().values(), &som.u_matrix()[..]);
/// assert_eq!(u.borders().iter().map(|e| e.distance).collect::<Vec<_>>(), vec![1.0, 2.0]);
/// let (mut png, mut csv) = (Vec::new(), Vec::new());
/// u.write_png(&mut png, &Picture::default())?;
/// u.write_borders_csv(&mut csv)?;
/// assert_eq!(String::from_utf8(csv).unwrap(), "unit_a,unit_b,distance\n0,1,1\n1,2,2\n");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct UMatrix {
    units: UnitValues,
    borders: Vec<NeighborDistance>,
}

impl UMatrix {
    /// The U-matrix of `som`. Its cost is that of two distances per neighbour pair (at most
    /// 6 units x `n_units` x `dim` operations).
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`](crate::Error::NonFinite) if a distance exceeds `f64::MAX` (weights near `f64::MAX` of
    /// opposite signs).
    pub fn of<T: Float, N>(som: &Som<T, N>) -> Result<Self> {
        let lattice = som.lattice();
        let distance = |a: usize, b: usize| -> Result<f64> {
            let d = weight_distance(som.unit_weights(a)?, som.unit_weights(b)?);
            if d.is_finite() {
                Ok(d)
            } else {
                Err(NonFinite::new("U-matrix distance", d).into())
            }
        };
        let mut borders = Vec::new();
        let mut units = Vec::with_capacity(lattice.n_units());
        for u in 0..lattice.n_units() {
            let ns = lattice.neighbors(u);
            let mut ds = Vec::with_capacity(ns.len());
            for &n in &ns {
                let d = distance(u, n)?;
                if n > u {
                    borders.push(NeighborDistance {
                        a: u,
                        b: n,
                        distance: d,
                    });
                }
                ds.push(d);
            }
            units.push(mean(&ds));
        }
        Ok(Self {
            units: UnitValues::new(*lattice, units)?,
            borders,
        })
    }

    /// The unit values: for each unit, the mean distance to its neighbours' weights (0 for a
    /// unit without neighbours, on a one-unit map).
    pub fn units(&self) -> &UnitValues {
        &self.units
    }

    /// The borders, each pair of neighbours once, ordered by `a` then `b`.
    pub fn borders(&self) -> &[NeighborDistance] {
        &self.borders
    }

    /// Writes the unit values as CSV ([`UnitValues::write_csv`]).
    ///
    /// # Errors
    ///
    /// [`Error::Io`](crate::Error::Io) if writing fails.
    pub fn write_csv<W: Write>(&self, writer: W) -> Result<()> {
        self.units.write_csv(writer)
    }

    /// Writes the borders as CSV: a header `unit_a,unit_b,distance`, then one line per pair of
    /// neighbours, with the numbers written exactly (as [`UnitValues::write_csv`] writes them).
    ///
    /// # Errors
    ///
    /// [`Error::Io`](crate::Error::Io) if writing fails.
    pub fn write_borders_csv<W: Write>(&self, mut writer: W) -> Result<()> {
        writeln!(writer, "unit_a,unit_b,distance")?;
        for e in &self.borders {
            writeln!(writer, "{},{},{}", e.a, e.b, e.distance)?;
        }
        writer.flush()?;
        Ok(())
    }

    /// Writes the full U-matrix as PNG: the unit values in the cells, the borders between
    /// them; the colour map spans the smallest to the largest of both unless a range is given.
    ///
    /// # Errors
    ///
    /// As [`UnitValues::write_png`].
    pub fn write_png<W: Write>(&self, writer: W, picture: &Picture) -> Result<()> {
        picture.render(&self.units, &self.borders, writer)
    }
}

impl From<UMatrix> for UnitValues {
    /// The unit values.
    fn from(u: UMatrix) -> Self {
        u.units
    }
}

/// The mean of `ds` (0 for none), without overflow for values up to `f64::MAX`.
fn mean(ds: &[f64]) -> f64 {
    if ds.is_empty() {
        return 0.0;
    }
    let n = ds.len() as f64;
    let sum: f64 = ds.iter().sum();
    if sum.is_finite() {
        sum / n
    } else {
        ds.iter().map(|d| d / n).sum()
    }
}

/// The Euclidean distance between `a` and `b`, in `f64`: the direct sum of squares, or, when
/// it overflows or underflows, the same from the values divided by their largest magnitude.
fn weight_distance<T: Float>(a: &[T], b: &[T]) -> f64 {
    let pairs = a.iter().zip(b).map(|(x, y)| (x.as_f64(), y.as_f64()));
    let direct: f64 = pairs.clone().map(|(x, y)| (x - y) * (x - y)).sum();
    if direct.is_finite() && direct >= f64::MIN_POSITIVE {
        return direct.sqrt();
    }
    let scale = pairs
        .clone()
        .fold(0.0f64, |m, (x, y)| m.max(x.abs()).max(y.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    let scaled: f64 = pairs.map(|(x, y)| (x / scale - y / scale).powi(2)).sum();
    scale * scaled.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_survive_huge_and_tiny_weights() {
        let d = weight_distance::<f64>;
        assert_eq!(d(&[3.0, 0.0], &[0.0, 4.0]), 5.0);
        assert_eq!(d(&[3e300, 0.0], &[0.0, 4e300]), 5e300);
        assert!((d(&[3e-200, 0.0], &[0.0, 4e-200]) / 5e-200 - 1.0).abs() < 1e-15);
        assert_eq!(d(&[f64::MAX], &[-f64::MAX]), f64::INFINITY);
        assert_eq!(
            weight_distance::<f32>(&[f32::MAX], &[-f32::MAX]),
            2.0 * f32::MAX as f64
        );
        assert_eq!(mean(&[f64::MAX, f64::MAX]), f64::MAX);
        assert_eq!(mean(&[]), 0.0);
    }
}
