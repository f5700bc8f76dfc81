//! A map of prototype vectors that learns by pulling a chosen unit toward a vector.

/// Units each holding a prototype vector (a SOM's "ideal input"), read by index, and learning
/// by moving a chosen unit (and, for a SOM, its lattice neighbours) toward a vector.
///
/// Smith's action map is one: its prototypes are motor commands, the unit is the one chosen by
/// Q-learning (not the nearest to the vector), and the vector is the perturbed command that did
/// better than expected. Implemented by `som_core::Som<f64, _>` (its `unit_weights` and
/// `update`).
///
/// ```
/// use somrl_traits::PrototypeMap;
///
/// /// Two units on a line, no neighbourhood, rate 1/2.
/// struct Halfway([[f64; 1]; 2]);
/// impl PrototypeMap for Halfway {
///     type Error = std::convert::Infallible;
///     fn n_units(&self) -> usize { 2 }
///     fn dim(&self) -> usize { 1 }
///     fn prototype(&self, unit: usize) -> Option<&[f64]> { self.0.get(unit).map(|p| &p[..]) }
///     fn pull(&mut self, x: &[f64], unit: usize, _step: u64) -> Result<(), Self::Error> {
///         if let Some(p) = self.0.get_mut(unit) { p[0] += 0.5 * (x[0] - p[0]); }
///         Ok(())
///     }
/// }
///
/// let mut m = Halfway([[0.0], [1.0]]);
/// m.pull(&[4.0], 1, 0).unwrap();
/// assert_eq!(m.prototype(1), Some(&[2.5][..]));
/// assert_eq!(m.prototype(2), None);
/// ```
pub trait PrototypeMap {
    /// What goes wrong: a vector of the wrong length or with a NaN, a unit out of range, an
    /// update that would leave a prototype non-finite.
    type Error: std::error::Error;

    /// How many units there are.
    fn n_units(&self) -> usize;

    /// The length of every prototype.
    fn dim(&self) -> usize;

    /// The prototype of `unit` (`None` beyond [`n_units`](PrototypeMap::n_units)).
    fn prototype(&self, unit: usize) -> Option<&[f64]>;

    /// Moves `unit` (and whatever neighbours the map's rule moves with it) toward `x`, at
    /// learning step `step`.
    ///
    /// # Errors
    ///
    /// `Self::Error` for an `x` the map cannot take or a `unit` out of range; the map is then
    /// unchanged.
    fn pull(&mut self, x: &[f64], unit: usize, step: u64) -> Result<(), Self::Error>;
}
