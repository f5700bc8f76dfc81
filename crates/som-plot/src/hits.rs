//! Hit maps: how many samples each unit wins.

use crate::UnitValues;
use crate::error::Result;
use som_core::{Dataset, Float, Som};

impl UnitValues {
    /// The hit map: how many samples of `data` each unit wins
    /// ([`Som::hit_counts`](som_core::Som::hit_counts), the winner by the map's distance), as
    /// `f64` (exact up to 2^53 samples): MiniSom's `activation_response`, kohonen's
    /// `plot(type = "counts")`, SOM Toolbox's `som_hits`.
    ///
    /// ```
    /// use som_core::{Dataset, Lattice, Som, Touzet};
    /// use som_plot::UnitValues;
    ///
    /// let weights = [0.0, 1.0, 2.0, 3.0];
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(2, 2)?, 1, Touzet::default().into(), &weights)?;
    /// let data = Dataset::new(&[0.1, 0.2, 2.9, 1.1, 3.2], 1)?;
    /// assert_eq!(UnitValues::hits(&som, &data)?.values(), &[2.0, 1.0, 0.0, 2.0]);
    /// // A data set of another dimension is an error.
    /// let wrong = Dataset::new(&[0.1, 0.2], 2)?;
    /// assert!(UnitValues::hits(&som, &wrong).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::Som`](crate::Error::Som) with
    /// [`DimensionMismatch`](som_core::Error::DimensionMismatch) if `data`'s dimension is not
    /// the map's. (An empty data set cannot be built: [`Dataset`] refuses it.)
    pub fn hits<T: Float, N>(som: &Som<T, N>, data: &Dataset<'_, T>) -> Result<Self> {
        let hits = som.hit_counts(data)?;
        Self::new(*som.lattice(), hits.into_iter().map(|h| h as f64).collect())
    }
}
