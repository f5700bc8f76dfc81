//! [`UnitValues`]: one number per unit of a lattice, the data behind every picture.

use crate::error::{Error, Result};
use som_core::Lattice;
use std::io::Write;

/// One finite number per unit of a [`Lattice`] (unit `r * cols + c` at row `r`, column `c`),
/// with the lattice's geometry: what a U-matrix, a hit map or a component plane is.
///
/// Build it with [`UMatrix::of`](crate::UMatrix::of), [`UnitValues::hits`],
/// [`UnitValues::component_plane`], or [`UnitValues::new`] from your own numbers (a Q-value
/// or a label per unit); write it with [`write_csv`](Self::write_csv) and
/// [`write_png`](Self::write_png).
///
/// ```
/// use som_core::Lattice;
/// use som_plot::UnitValues;
///
/// let values = UnitValues::new(Lattice::hexagonal(2, 3)?, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0])?;
/// assert_eq!(values.range(), (0.0, 5.0));
/// let mut csv = Vec::new();
/// values.write_csv(&mut csv)?;
/// let csv = String::from_utf8(csv).unwrap();
/// assert_eq!(csv.lines().next(), Some("unit,row,col,x,y,value"));
/// // Unit 3 is row 1, column 0; odd rows are shifted right by half a unit.
/// assert!(csv.lines().nth(4).unwrap().starts_with("3,1,0,0.5,0.866"));
/// assert!(UnitValues::new(Lattice::hexagonal(2, 3)?, vec![f64::NAN; 6]).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct UnitValues {
    lattice: Lattice,
    values: Vec<f64>,
}

impl UnitValues {
    /// The numbers `values` (one per unit, in unit order) on `lattice`.
    ///
    /// # Errors
    ///
    /// [`Error::ValueCount`] unless there is one value per unit, [`Error::NonFinite`] for a NaN
    /// or infinite value.
    pub fn new(lattice: Lattice, values: Vec<f64>) -> Result<Self> {
        if values.len() != lattice.n_units() {
            return Err(Error::ValueCount {
                expected: lattice.n_units(),
                found: values.len(),
            });
        }
        somrl_traits::param::all_finite("unit values", &values)?;
        Ok(Self { lattice, values })
    }

    /// The lattice.
    pub fn lattice(&self) -> &Lattice {
        &self.lattice
    }

    /// The values, unit by unit.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The smallest and largest value (the colour map's default range).
    pub fn range(&self) -> (f64, f64) {
        self.values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            })
    }

    /// Writes the values as CSV: a header `unit,row,col,x,y,value`, then one line per unit in
    /// unit order, with its row and column, its position in the plane (x, y) in grid spacings
    /// as [`Lattice::position`] gives it, and its value. Numbers are written as Rust's shortest
    /// representation that reads back to the same `f64` (`1e300`, `0.1`), so the file holds
    /// the values exactly.
    ///
    /// # Errors
    ///
    /// [`Error::Io`] if writing fails.
    pub fn write_csv<W: Write>(&self, mut writer: W) -> Result<()> {
        writeln!(writer, "unit,row,col,x,y,value")?;
        let cols = self.lattice.cols();
        for (u, v) in self.values.iter().enumerate() {
            let (x, y) = self.lattice.position(u);
            writeln!(writer, "{u},{},{},{x},{y},{v}", u / cols, u % cols)?;
        }
        writer.flush()?;
        Ok(())
    }

    /// Writes the picture as PNG: each unit a cell (a hexagon on a hexagonal lattice, a square
    /// on a rectangular one) in the colour of its value; see [`Picture`](crate::Picture) for
    /// the layout, the colour map and the limits.
    ///
    /// ```
    /// use som_core::Lattice;
    /// use som_plot::{Picture, UnitValues};
    ///
    /// let values = UnitValues::new(Lattice::rectangular(2, 2)?, vec![0.0, 1.0, 2.0, 3.0])?;
    /// let mut png = Vec::new();
    /// values.write_png(&mut png, &Picture::default())?;
    /// assert_eq!(&png[1..4], b"PNG");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::ImageTooLarge`] if the picture would exceed the size limits (checked before
    /// anything is allocated), [`Error::Io`] or [`Error::Encoding`] if writing fails.
    pub fn write_png<W: Write>(&self, writer: W, picture: &crate::Picture) -> Result<()> {
        picture.render(self, &[], writer)
    }
}
