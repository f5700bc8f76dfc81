//! Points, segments and polygons in the plane (cm).

use crate::error::{Error, Result, coordinate};

/// The largest magnitude (cm) of a coordinate: of a pose, of a segment's or polygon's vertex, and
/// of an arena's width and height. 1e9 cm is 10,000 km: far beyond any arena, and small enough
/// that the squares and products the geometry takes of coordinates never overflow, so that finite
/// inputs always give finite distances and areas.
pub const MAX_COORDINATE: f64 = 1e9;

/// A point in the arena, cm.
pub type Point = nalgebra::Point2<f64>;
/// A displacement, cm.
pub type Vector = nalgebra::Vector2<f64>;

/// The unit vector at angle `theta` (rad, counter-clockwise from +x).
#[inline]
pub fn direction(theta: f64) -> Vector {
    let (s, c) = theta.sin_cos();
    Vector::new(c, s)
}

/// A straight wall piece from `a` to `b`.
///
/// ```
/// use robot_model::{Point, Segment, direction};
/// let wall = Segment::new(Point::new(10.0, -5.0), Point::new(10.0, 5.0))?;
/// assert_eq!(wall.ray_hit(&Point::origin(), &direction(0.0)), Some(10.0));
/// assert_eq!(wall.distance_to(&Point::new(13.0, 0.0)), 3.0);
/// assert!(Segment::new(Point::new(1.0, 1.0), Point::new(1.0, 1.0)).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds the two ends, `{"a": [x, y], "b": [x, y]}`; loading checks them as
/// [`Segment::new`] does.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "SegmentRaw")
)]
pub struct Segment {
    // Private: every segment has ends within `MAX_COORDINATE` whose squared distance is a
    // positive normal number, so that `distance_to` never divides by zero (ends 1e-200 apart are
    // distinct, but their squared distance underflows to 0).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_point"))]
    pub(crate) a: Point,
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_point"))]
    pub(crate) b: Point,
}

/// A segment as a file holds it, before the checks of [`Segment::new`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct SegmentRaw {
    #[serde(with = "crate::serde_point")]
    a: Point,
    #[serde(with = "crate::serde_point")]
    b: Point,
}

#[cfg(feature = "serde")]
impl TryFrom<SegmentRaw> for Segment {
    type Error = Error;
    fn try_from(raw: SegmentRaw) -> Result<Self> {
        Self::new(raw.a, raw.b)
    }
}

impl Segment {
    /// A segment between two distinct points.
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] if a coordinate is not finite or beyond
    /// [`MAX_COORDINATE`] in magnitude; [`Error::DegenerateSegment`] if the ends coincide or
    /// lie so close (under about 1e-154 cm apart) that the square of the length underflows.
    pub fn new(a: Point, b: Point) -> Result<Self> {
        for v in [a.x, a.y, b.x, b.y] {
            coordinate("segment end", v)?;
        }
        if (b - a).norm_squared() < f64::MIN_POSITIVE {
            return Err(Error::DegenerateSegment { x: a.x, y: a.y });
        }
        Ok(Self { a, b })
    }

    /// One end.
    pub fn a(&self) -> Point {
        self.a
    }

    /// The other end.
    pub fn b(&self) -> Point {
        self.b
    }

    /// The length, cm.
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// The distance along the ray from `origin` in unit direction `dir` at which it meets this
    /// segment, if it does (a ray starting on the segment meets it at 0; a ray parallel to it
    /// never does).
    #[inline]
    pub fn ray_hit(&self, origin: &Point, dir: &Vector) -> Option<f64> {
        let (t, meets) = self.ray_meets(origin, dir.x, dir.y);
        meets.then_some(t)
    }

    /// [`Segment::ray_hit`] without branches, for rays on vectors: the distance t (meaningless
    /// where it does not meet) and whether the ray of direction (`dx`, `dy`) meets the segment.
    #[inline(always)]
    pub(crate) fn ray_meets(&self, origin: &Point, dx: f64, dy: f64) -> (f64, bool) {
        let e = self.b - self.a;
        let denom = dx * e.y - dy * e.x;
        let w = self.a - origin;
        let t = (w.x * e.y - w.y * e.x) / denom;
        let u = (w.x * dy - w.y * dx) / denom;
        (t, denom != 0.0 && t >= 0.0 && (0.0..=1.0).contains(&u))
    }

    /// The angle of incidence (rad, in [0, pi/2]) of a ray of unit direction `dir` on this
    /// segment: 0 when the ray meets it head-on (along its normal), pi/2 when the ray runs
    /// along it. A sonar's echo depends on it (see [`crate::UltrasonicBuilder::specular_limit`]).
    #[inline]
    pub fn incidence(&self, dir: &Vector) -> f64 {
        self.incidence_cos(dir).acos()
    }

    /// The cosine of [`Segment::incidence`], in [0, 1] (cheaper: no acos).
    #[inline]
    pub fn incidence_cos(&self, dir: &Vector) -> f64 {
        let e = self.b - self.a;
        // |dir x e| / |e| is the cosine of the angle between dir and the normal.
        ((dir.x * e.y - dir.y * e.x).abs() / e.norm()).min(1.0)
    }

    /// The shortest distance from `p` to this segment, cm.
    #[inline]
    pub fn distance_to(&self, p: &Point) -> f64 {
        let e = self.b - self.a;
        let t = ((p - self.a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
        (p - (self.a + e * t)).norm()
    }
}

/// A simple polygon (an obstacle), vertices in order.
///
/// ```
/// use robot_model::{Point, Polygon};
/// let box_ = Polygon::rectangle(0.0, 0.0, 20.0, 10.0)?;
/// assert!(box_.contains(&Point::new(5.0, 5.0)));
/// assert!(!box_.contains(&Point::new(25.0, 5.0)));
/// assert_eq!(box_.area(), 200.0);
/// assert!(Polygon::new(vec![Point::new(0.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 2.0)]).is_err());
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds the vertices, `{"vertices": [[x, y], ...]}`; loading checks them as
/// [`Polygon::new`] does.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "PolygonRaw")
)]
pub struct Polygon {
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_point::many"))]
    vertices: Vec<Point>,
}

/// A polygon as a file holds it, before the checks of [`Polygon::new`].
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct PolygonRaw {
    #[serde(with = "crate::serde_point::many")]
    vertices: Vec<Point>,
}

#[cfg(feature = "serde")]
impl TryFrom<PolygonRaw> for Polygon {
    type Error = Error;
    fn try_from(raw: PolygonRaw) -> Result<Self> {
        Self::new(raw.vertices)
    }
}

impl Polygon {
    /// A polygon with at least 3 vertices, no two consecutive ones equal, and an area.
    ///
    /// # Errors
    ///
    /// [`Error::DegeneratePolygon`] for fewer than 3 vertices, two consecutive equal ones or no
    /// area; [`Error::InvalidParameter`] for a coordinate that is not finite or beyond
    /// [`MAX_COORDINATE`] in magnitude.
    pub fn new(vertices: Vec<Point>) -> Result<Self> {
        if vertices.len() < 3 {
            return Err(Error::DegeneratePolygon("fewer than 3 vertices"));
        }
        for v in &vertices {
            coordinate("vertex x", v.x)?;
            coordinate("vertex y", v.y)?;
        }
        for i in 0..vertices.len() {
            // The edges are segments: their ends must be as far apart as `Segment::new` asks.
            let edge = vertices[(i + 1) % vertices.len()] - vertices[i];
            if edge.norm_squared() < f64::MIN_POSITIVE {
                return Err(Error::DegeneratePolygon(
                    "two consecutive vertices coincide (or lie under 1e-154 cm apart)",
                ));
            }
        }
        let p = Self { vertices };
        if p.area() <= 1e-12 {
            return Err(Error::DegeneratePolygon("the vertices enclose no area"));
        }
        Ok(p)
    }

    /// The axis-aligned rectangle with corners (x0, y0) and (x1, y1), x0 < x1, y0 < y1.
    ///
    /// # Errors
    ///
    /// [`Error::DegeneratePolygon`] unless x0 < x1 and y0 < y1; [`Error::InvalidParameter`] for
    /// a coordinate beyond [`MAX_COORDINATE`] in magnitude.
    pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Self> {
        if !(x0 < x1 && y0 < y1) {
            return Err(Error::DegeneratePolygon(
                "a rectangle needs x0 < x1 and y0 < y1",
            ));
        }
        Self::new(vec![
            Point::new(x0, y0),
            Point::new(x1, y0),
            Point::new(x1, y1),
            Point::new(x0, y1),
        ])
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The edges, each from a vertex to the next.
    pub fn edges(&self) -> impl Iterator<Item = Segment> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| Segment {
            a: self.vertices[i],
            b: self.vertices[(i + 1) % n],
        })
    }

    /// The enclosed area, cm^2 (shoelace formula).
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        let twice: f64 = (0..n)
            .map(|i| {
                let (p, q) = (self.vertices[i], self.vertices[(i + 1) % n]);
                p.x * q.y - q.x * p.y
            })
            .sum();
        twice.abs() / 2.0
    }

    /// Whether `p` lies inside (even-odd rule; points on an edge may go either way).
    pub fn contains(&self, p: &Point) -> bool {
        let mut inside = false;
        let n = self.vertices.len();
        let mut j = n - 1;
        for i in 0..n {
            let (a, b) = (self.vertices[i], self.vertices[j]);
            if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
                inside = !inside;
            }
            j = i;
        }
        inside
    }

    /// The bounding box (min x, min y, max x, max y).
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        self.vertices.iter().fold(
            (
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ),
            |(a, b, c, d), v| (a.min(v.x), b.min(v.y), c.max(v.x), d.max(v.y)),
        )
    }
}
