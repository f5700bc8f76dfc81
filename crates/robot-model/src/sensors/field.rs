use crate::error::{Result, bounded};
use crate::geometry::{Point, Polygon};
use somrl_traits::param::{self, InvalidParameter};

/// A scalar field over the arena, such as light or temperature: a base value, plus for each
/// region its value inside it, fading linearly to nothing over `falloff` cm outside it.
///
/// Ko et al.'s light is such a region: the robot's temperature sensor reads it as it passes.
///
/// ```
/// use robot_model::{Point, Polygon, ScalarField};
/// let light = Polygon::rectangle(40.0, 40.0, 60.0, 60.0)?;
/// let field = ScalarField::new(20.0)?.with_region(light, 15.0, 10.0)?;
/// assert_eq!(field.value(&Point::new(50.0, 50.0)), 35.0);
/// assert_eq!(field.value(&Point::new(65.0, 50.0)), 27.5); // 5 cm out of 10 of falloff
/// assert_eq!(field.value(&Point::new(90.0, 90.0)), 20.0);
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds `{"base": .., "regions": [[polygon, value, falloff], ..]}`; loading builds the
/// field as [`ScalarField::new`] and [`ScalarField::with_region`] do, with their checks.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ScalarFieldRaw")
)]
pub struct ScalarField {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    base: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "serialize_regions"))]
    regions: Vec<(Polygon, f64, f64)>,
}

/// The regions as `[polygon, "value", "falloff"]`, the floats exact strings
/// (`somrl_traits::serde_float`).
#[cfg(feature = "serde")]
fn serialize_regions<S: serde::Serializer>(
    regions: &[(Polygon, f64, f64)],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use somrl_traits::serde_float::Exact;
    s.collect_seq(regions.iter().map(|(p, v, f)| (p, Exact(*v), Exact(*f))))
}

/// A field as a file holds it, before the checks.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ScalarFieldRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    base: f64,
    regions: Vec<(
        Polygon,
        somrl_traits::serde_float::Exact<f64>,
        somrl_traits::serde_float::Exact<f64>,
    )>,
}

#[cfg(feature = "serde")]
impl TryFrom<ScalarFieldRaw> for ScalarField {
    type Error = crate::Error;
    fn try_from(raw: ScalarFieldRaw) -> Result<Self> {
        raw.regions
            .into_iter()
            .try_fold(Self::new(raw.base)?, |f, (r, v, fall)| {
                f.with_region(r, v.0, fall.0)
            })
    }
}

/// Checks a field value: finite and at most [`ScalarField::MAX_VALUE`] in magnitude.
fn field_value(name: &'static str, value: f64) -> std::result::Result<f64, InvalidParameter> {
    let expected = "a field value of magnitude at most 1e15 (ScalarField::MAX_VALUE)";
    bounded(name, value, ScalarField::MAX_VALUE, expected)
}

impl ScalarField {
    /// The largest magnitude of the base and of a region's value (1e15): far beyond any light
    /// or temperature, and small enough that no sum of them overflows.
    pub const MAX_VALUE: f64 = 1e15;

    /// A field of constant value `base` (finite, at most [`MAX_VALUE`](Self::MAX_VALUE) in
    /// magnitude).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `base` if it is out of that range.
    pub fn new(base: f64) -> Result<Self> {
        Ok(Self {
            base: field_value("base", base)?,
            regions: Vec::new(),
        })
    }

    /// Adds `value` (finite, at most [`MAX_VALUE`](Self::MAX_VALUE) in magnitude) inside
    /// `region`, fading over `falloff` cm (>= 0, finite) outside it.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) naming `value` or `falloff` if it is out of range.
    pub fn with_region(mut self, region: Polygon, value: f64, falloff: f64) -> Result<Self> {
        self.regions.push((
            region,
            field_value("value", value)?,
            param::non_negative("falloff", falloff)?,
        ));
        Ok(self)
    }

    /// The regions: (polygon, value inside, falloff).
    pub fn regions(&self) -> &[(Polygon, f64, f64)] {
        &self.regions
    }

    /// Whether `p` is inside any region.
    pub fn inside_region(&self, p: &Point) -> bool {
        self.regions.iter().any(|(r, _, _)| r.contains(p))
    }

    /// The field's value at `p` (NaN if a coordinate of `p` is not finite).
    pub fn value(&self, p: &Point) -> f64 {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return f64::NAN;
        }
        let mut v = self.base;
        for (region, value, falloff) in &self.regions {
            if region.contains(p) {
                v += value;
            } else if *falloff > 0.0 {
                let d = crate::arena::nearest(region.edges().map(|e| e.distance_to(p)));
                if d < *falloff {
                    v += value * (1.0 - d / falloff);
                }
            }
        }
        v
    }
}
