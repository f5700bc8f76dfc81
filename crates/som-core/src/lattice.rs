//! The grid of units: rectangular or hexagonal, planar or toroidal.

use crate::error::{Error, Result};

/// How units are packed in the plane.
///
/// `#[non_exhaustive]`, like [`Boundary`], so that a packing can be added without breaking
/// users: a `match` outside this crate needs a wildcard arm.
///
/// ```compile_fail,E0004
/// use som_core::Topology;
/// fn name(t: Topology) -> &'static str {
///     match t {
///         Topology::Rectangular => "rectangular",
///         Topology::Hexagonal => "hexagonal",
///     }
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Topology {
    /// A square grid: unit (r, c) sits at (r, c); its 4 Manhattan neighbours are at distance 1,
    /// its diagonal ones at sqrt(2).
    #[default]
    Rectangular,
    /// A hexagonal grid in "odd-r" layout: odd rows are shifted right by half a unit and rows
    /// are sqrt(3)/2 apart, so all 6 neighbours of a unit are at distance exactly 1.
    Hexagonal,
}

/// What happens at the edges of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Boundary {
    /// Edges are edges: units on them have fewer neighbours.
    #[default]
    Planar,
    /// Opposite edges are joined (a torus): every unit has the same neighbourhood, and distances
    /// are the shortest way round.
    Toroidal,
}

/// A grid of `rows x cols` units, numbered row by row: unit `r * cols + c` is at row `r`,
/// column `c`.
///
/// Distances are in units of the grid spacing. In a hexagonal lattice every one of a unit's six
/// neighbours is at distance exactly 1, also across the seam of a torus; distances are computed
/// from integer offsets (the vertical part as 3/4 of the squared row offset) so that this holds
/// in floating point too, which MiniSom's and somoclu's hexagonal code does not guarantee.
///
/// ```
/// use som_core::{Boundary, Lattice, Topology};
/// let hex = Lattice::new(4, 6, Topology::Hexagonal, Boundary::Toroidal)?;
/// assert_eq!(hex.n_units(), 24);
/// for n in hex.neighbors(0) {
///     assert_eq!(hex.distance(0, n), 1.0); // across the seam too
/// }
/// assert_eq!(hex.neighbors(0).len(), 6);
/// let rect = Lattice::rectangular(3, 3)?;
/// assert_eq!(rect.neighbors(4), vec![1, 3, 5, 7]);
/// assert_eq!(rect.squared_distance(0, 8), 8.0);
/// # Ok::<(), som_core::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "LatticeParams"))]
pub struct Lattice {
    rows: usize,
    cols: usize,
    topology: Topology,
    boundary: Boundary,
}

impl Lattice {
    /// A lattice of `rows x cols` units.
    ///
    /// # Errors
    ///
    /// [`Error::EmptyLattice`] for zero rows or columns, [`Error::LatticeTooLarge`] for more
    /// than 2^32 units, [`Error::OddHexagonalTorus`] for a hexagonal torus with an odd number of
    /// rows (its seam would not close).
    pub fn new(rows: usize, cols: usize, topology: Topology, boundary: Boundary) -> Result<Self> {
        if rows == 0 || cols == 0 {
            return Err(Error::EmptyLattice { rows, cols });
        }
        if rows.checked_mul(cols).is_none_or(|n| n as u64 > 1 << 32) {
            return Err(Error::LatticeTooLarge { rows, cols });
        }
        if topology == Topology::Hexagonal
            && boundary == Boundary::Toroidal
            && !rows.is_multiple_of(2)
        {
            return Err(Error::OddHexagonalTorus { rows });
        }
        Ok(Self {
            rows,
            cols,
            topology,
            boundary,
        })
    }

    /// A planar rectangular lattice.
    ///
    /// # Errors
    ///
    /// As [`Lattice::new`].
    pub fn rectangular(rows: usize, cols: usize) -> Result<Self> {
        Self::new(rows, cols, Topology::Rectangular, Boundary::Planar)
    }

    /// A planar hexagonal lattice.
    ///
    /// # Errors
    ///
    /// As [`Lattice::new`].
    pub fn hexagonal(rows: usize, cols: usize) -> Result<Self> {
        Self::new(rows, cols, Topology::Hexagonal, Boundary::Planar)
    }

    /// Rows of the grid.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns of the grid.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// `rows * cols`.
    pub fn n_units(&self) -> usize {
        self.rows * self.cols
    }

    /// The packing.
    pub fn topology(&self) -> Topology {
        self.topology
    }

    /// The edges.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }

    /// The (row, column) of `unit`, or `None` beyond the lattice.
    pub fn coords(&self, unit: usize) -> Option<(usize, usize)> {
        (unit < self.n_units()).then(|| (unit / self.cols, unit % self.cols))
    }

    /// The unit at (row, column), or `None` beyond the lattice.
    pub fn unit(&self, row: usize, col: usize) -> Option<usize> {
        (row < self.rows && col < self.cols).then(|| row * self.cols + col)
    }

    /// The position of `unit` in the plane, (x, y) in grid spacings: (c, r) in a rectangular
    /// lattice, (c + 0.5 (r odd), r sqrt(3)/2) in a hexagonal one. For plots.
    pub fn position(&self, unit: usize) -> (f64, f64) {
        let (r, c) = (unit / self.cols, unit % self.cols);
        match self.topology {
            Topology::Rectangular => (c as f64, r as f64),
            Topology::Hexagonal => (
                c as f64 + 0.5 * (r % 2) as f64,
                r as f64 * 3f64.sqrt() / 2.0,
            ),
        }
    }

    /// The squared lattice distance between units `a` and `b` (both below `n_units()`).
    ///
    /// Computed in 128-bit integers: a side may have up to 2^32 units, whose squared offsets
    /// (2^64) overflow 64 bits.
    pub fn squared_distance(&self, a: usize, b: usize) -> f64 {
        let (ra, ca) = ((a / self.cols) as i128, (a % self.cols) as i128);
        let (rb, cb) = ((b / self.cols) as i128, (b % self.cols) as i128);
        let (dr, dc) = (rb - ra, cb - ca);
        match (self.topology, self.boundary) {
            (Topology::Rectangular, Boundary::Planar) => (dr * dr + dc * dc) as f64,
            (Topology::Rectangular, Boundary::Toroidal) => {
                let dr = wrap(dr, self.rows as i128);
                let dc = wrap(dc, self.cols as i128);
                (dr * dr + dc * dc) as f64
            }
            (Topology::Hexagonal, boundary) => {
                // x offset in half units: 2 dc + (parity b - parity a).
                let half = (rb & 1) - (ra & 1);
                let images: &[i128] = match boundary {
                    Boundary::Planar => &[0],
                    Boundary::Toroidal => &[-1, 0, 1],
                };
                let (rows, cols) = (self.rows as i128, self.cols as i128);
                let mut best = i128::MAX;
                for kr in images {
                    for kc in images {
                        let dr = dr + kr * rows;
                        let dx2 = 2 * (dc + kc * cols) + half;
                        // (dx2/2)^2 + 3/4 dr^2, times 4 to stay in integers
                        best = best.min(dx2 * dx2 + 3 * dr * dr);
                    }
                }
                best as f64 / 4.0
            }
        }
    }

    /// The lattice distance between units `a` and `b`.
    pub fn distance(&self, a: usize, b: usize) -> f64 {
        self.squared_distance(a, b).sqrt()
    }

    /// The units at distance exactly 1 from `unit`, in increasing order: the 4 Manhattan
    /// neighbours of a rectangular lattice, the 6 of a hexagonal one (fewer on planar edges and
    /// on tori so small that two directions reach the same unit).
    pub fn neighbors(&self, unit: usize) -> Vec<usize> {
        let mut out = Vec::with_capacity(6);
        self.for_each_neighbor(unit, |n| out.push(n));
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Calls `f` for each neighbour of `unit` (possibly twice on tiny tori).
    pub(crate) fn for_each_neighbor(&self, unit: usize, mut f: impl FnMut(usize)) {
        let Some((r, c)) = self.coords(unit) else {
            return;
        };
        let (r, c) = (r as i64, c as i64);
        let offsets: &[(i64, i64)] = match (self.topology, r & 1) {
            (Topology::Rectangular, _) => &[(-1, 0), (0, -1), (0, 1), (1, 0)],
            (Topology::Hexagonal, 0) => &[(-1, -1), (-1, 0), (0, -1), (0, 1), (1, -1), (1, 0)],
            (Topology::Hexagonal, _) => &[(-1, 0), (-1, 1), (0, -1), (0, 1), (1, 0), (1, 1)],
        };
        let (rows, cols) = (self.rows as i64, self.cols as i64);
        for (dr, dc) in offsets {
            let (mut nr, mut nc) = (r + dr, c + dc);
            match self.boundary {
                Boundary::Planar => {
                    if nr < 0 || nr >= rows || nc < 0 || nc >= cols {
                        continue;
                    }
                }
                Boundary::Toroidal => {
                    nr = nr.rem_euclid(rows);
                    nc = nc.rem_euclid(cols);
                }
            }
            let n = (nr * cols + nc) as usize;
            if n != unit {
                f(n);
            }
        }
    }

    /// For a rectangular lattice, the offset along each axis from `unit` to every row and every
    /// column (the shorter way round on a torus): the separable form used by the fast Gaussian.
    /// `false` for hexagonal lattices.
    pub(crate) fn axis_offsets(&self, unit: usize, rows: &mut [usize], cols: &mut [usize]) -> bool {
        if self.topology != Topology::Rectangular {
            return false;
        }
        let torus = self.boundary == Boundary::Toroidal;
        let offset = |from: usize, to: usize, n: usize| {
            let d = to as i128 - from as i128;
            (if torus { wrap(d, n as i128) } else { d }).unsigned_abs() as usize
        };
        let (r0, c0) = (unit / self.cols, unit % self.cols);
        for (r, slot) in rows.iter_mut().enumerate() {
            *slot = offset(r0, r, self.rows);
        }
        for (c, slot) in cols.iter_mut().enumerate() {
            *slot = offset(c0, c, self.cols);
        }
        true
    }
}

/// The shortest signed offset on a ring of `n`: |result| <= n / 2.
fn wrap(d: i128, n: i128) -> i128 {
    let d = d.rem_euclid(n);
    if d > n / 2 { d - n } else { d }
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LatticeParams {
    rows: usize,
    cols: usize,
    topology: Topology,
    boundary: Boundary,
}

#[cfg(feature = "serde")]
impl TryFrom<LatticeParams> for Lattice {
    type Error = Error;
    fn try_from(p: LatticeParams) -> Result<Self> {
        Lattice::new(p.rows, p.cols, p.topology, p.boundary)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_offsets_square_and_add_to_the_lattice_distance() {
        for (rows, cols) in [(1usize, 1usize), (4, 7), (5, 5), (6, 3)] {
            for torus in [false, true] {
                let boundary = if torus {
                    Boundary::Toroidal
                } else {
                    Boundary::Planar
                };
                let l = Lattice::new(rows, cols, Topology::Rectangular, boundary).unwrap();
                let (mut r, mut c) = (vec![0; rows], vec![0; cols]);
                for u in 0..l.n_units() {
                    assert!(l.axis_offsets(u, &mut r, &mut c));
                    for j in 0..l.n_units() {
                        let (dr, dc) = (r[j / cols], c[j % cols]);
                        assert_eq!((dr * dr + dc * dc) as f64, l.squared_distance(u, j));
                    }
                }
            }
        }
        let hex = Lattice::hexagonal(3, 3).unwrap();
        assert!(!hex.axis_offsets(0, &mut [0; 3], &mut [0; 3]));
    }

    #[test]
    fn hexagonal_neighbors_are_all_at_distance_one() {
        for boundary in [Boundary::Planar, Boundary::Toroidal] {
            let l = Lattice::new(6, 5, Topology::Hexagonal, boundary).unwrap();
            for u in 0..l.n_units() {
                let ns = l.neighbors(u);
                if boundary == Boundary::Toroidal {
                    assert_eq!(ns.len(), 6, "unit {u}");
                }
                for n in ns {
                    assert_eq!(l.squared_distance(u, n), 1.0, "{u}-{n} {boundary:?}");
                    assert_eq!(l.squared_distance(n, u), 1.0);
                }
            }
        }
    }

    #[test]
    fn hexagonal_distances_match_positions_on_the_plane() {
        let l = Lattice::hexagonal(5, 7).unwrap();
        for a in 0..l.n_units() {
            for b in 0..l.n_units() {
                let (pa, pb) = (l.position(a), l.position(b));
                let d2 = (pa.0 - pb.0).powi(2) + (pa.1 - pb.1).powi(2);
                assert!((l.squared_distance(a, b) - d2).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn rectangular_torus_wraps_the_shortest_way() {
        let l = Lattice::new(4, 10, Topology::Rectangular, Boundary::Toroidal).unwrap();
        // (0,0) to (3,9): one step up and one step left across the seams.
        assert_eq!(l.squared_distance(0, l.unit(3, 9).unwrap()), 2.0);
        assert_eq!(l.neighbors(0), vec![1, 9, 10, 30]);
    }

    #[test]
    fn invalid_lattices_are_errors() {
        assert_eq!(
            Lattice::rectangular(0, 3),
            Err(Error::EmptyLattice { rows: 0, cols: 3 })
        );
        assert!(matches!(
            Lattice::new(3, 4, Topology::Hexagonal, Boundary::Toroidal),
            Err(Error::OddHexagonalTorus { rows: 3 })
        ));
        assert!(Lattice::rectangular(usize::MAX, 2).is_err());
    }

    #[test]
    fn planar_edges_have_fewer_neighbors() {
        let l = Lattice::hexagonal(3, 3).unwrap();
        assert_eq!(l.neighbors(0), vec![1, 3]);
        // centre unit (1,1), odd row: 6 neighbours
        assert_eq!(l.neighbors(4).len(), 6);
    }
}
