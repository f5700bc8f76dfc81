//! Component planes: one weight component over the whole map.

use crate::UnitValues;
use crate::error::Result;
use som_core::{Float, Som};
use somrl_traits::InvalidParameter;

impl UnitValues {
    /// Component plane `component`: each unit's weight in that dimension (SOM Toolbox's
    /// `som_cplane`, kohonen's `plot(type = "property")` of a codebook column, MiniSom's
    /// `get_weights()[:, :, component]`).
    ///
    /// ```
    /// use som_core::{Lattice, Som, Touzet};
    /// use som_plot::UnitValues;
    ///
    /// // Two units of dimension 2: (0, 10) and (1, 11).
    /// let som = Som::<f32>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &[0.0, 10.0, 1.0, 11.0])?;
    /// assert_eq!(UnitValues::component_plane(&som, 1)?.values(), &[10.0, 11.0]);
    /// assert!(UnitValues::component_plane(&som, 2).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) if `component` is not below
    /// the map's dimension.
    pub fn component_plane<T: Float, N>(som: &Som<T, N>, component: usize) -> Result<Self> {
        if component >= som.dim() {
            return Err(InvalidParameter::new(
                "component",
                component as f64,
                "a component index below the map's dimension",
            )
            .into());
        }
        let values = som
            .weights()
            .row(component)
            .iter()
            .map(|w| w.as_f64())
            .collect();
        Self::new(*som.lattice(), values)
    }

    /// Every component plane, component 0 first: [`component_plane`](Self::component_plane) of
    /// each dimension.
    ///
    /// ```
    /// use som_core::{Lattice, Som, Touzet};
    /// use som_plot::UnitValues;
    ///
    /// let som = Som::<f64>::with_weights(Lattice::rectangular(1, 2)?, 2, Touzet::default().into(), &[0.0, 10.0, 1.0, 11.0])?;
    /// let planes = UnitValues::component_planes(&som)?;
    /// assert_eq!(planes.len(), 2);
    /// assert_eq!(planes[0].values(), &[0.0, 1.0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    ///
    /// None in practice (the map's weights are finite); the `Result` is that of
    /// [`component_plane`](Self::component_plane).
    pub fn component_planes<T: Float, N>(som: &Som<T, N>) -> Result<Vec<Self>> {
        (0..som.dim())
            .map(|c| Self::component_plane(som, c))
            .collect()
    }
}
