use crate::error::{Result, finite, non_negative};
use crate::geometry::{Point, Polygon};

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
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ScalarField {
    base: f64,
    regions: Vec<(Polygon, f64, f64)>,
}

impl ScalarField {
    /// A field of constant value `base` (finite).
    pub fn new(base: f64) -> Result<Self> {
        Ok(Self {
            base: finite("base", base)?,
            regions: Vec::new(),
        })
    }

    /// Adds `value` (finite) inside `region`, fading over `falloff` cm (>= 0) outside it.
    pub fn with_region(mut self, region: Polygon, value: f64, falloff: f64) -> Result<Self> {
        self.regions.push((
            region,
            finite("value", value)?,
            non_negative("falloff", falloff)?,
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

    /// The field's value at `p`.
    pub fn value(&self, p: &Point) -> f64 {
        let mut v = self.base;
        for (region, value, falloff) in &self.regions {
            if region.contains(p) {
                v += value;
            } else if *falloff > 0.0 {
                let d = region
                    .edges()
                    .map(|e| e.distance_to(p))
                    .fold(f64::INFINITY, f64::min);
                if d < *falloff {
                    v += value * (1.0 - d / falloff);
                }
            }
        }
        v
    }
}
