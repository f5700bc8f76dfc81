//! Arenas: a rectangle of walls with obstacles inside.

use crate::error::{Error, Result, extent};
use crate::geometry::{Point, Polygon, Segment, Vector};

/// A rectangular arena `width x height` cm with its corner at the origin, walls around it, and
/// polygonal obstacles inside.
///
/// ```
/// use robot_model::{Arena, Point, Polygon, direction};
/// let arena = Arena::new(90.0, 180.0)?.with_obstacle(Polygon::rectangle(40.0, 80.0, 50.0, 100.0)?)?;
/// // From (45, 10) looking up (+y) the obstacle is 70 cm away.
/// assert_eq!(arena.ray_cast(&Point::new(45.0, 10.0), &direction(std::f64::consts::FRAC_PI_2), 500.0), Some(70.0));
/// assert!(arena.circle_fits(&Point::new(20.0, 20.0), 10.0));
/// assert!(!arena.circle_fits(&Point::new(45.0, 75.0), 10.0));
/// # Ok::<(), robot_model::Error>(())
/// ```
///
/// A file holds the width, the height and the obstacles (the wall pieces follow from them);
/// loading builds the arena as [`Arena::new`] and [`Arena::with_obstacle`] do, with their checks.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "ArenaRaw")
)]
pub struct Arena {
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    width: f64,
    #[cfg_attr(feature = "serde", serde(with = "somrl_traits::serde_float::value"))]
    height: f64,
    obstacles: Vec<Polygon>,
    // Derived from the rest: not written, rebuilt on loading.
    #[cfg_attr(feature = "serde", serde(skip_serializing))]
    segments: Vec<Segment>,
}

/// An arena as a file holds it, before the checks of [`Arena::new`] and
/// [`Arena::with_obstacle`] (a `segments` field, written by earlier versions, is ignored).
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
struct ArenaRaw {
    #[serde(with = "somrl_traits::serde_float::value")]
    width: f64,
    #[serde(with = "somrl_traits::serde_float::value")]
    height: f64,
    obstacles: Vec<Polygon>,
}

#[cfg(feature = "serde")]
impl TryFrom<ArenaRaw> for Arena {
    type Error = Error;
    fn try_from(raw: ArenaRaw) -> Result<Self> {
        raw.obstacles
            .into_iter()
            .try_fold(Self::new(raw.width, raw.height)?, Self::with_obstacle)
    }
}

impl Arena {
    /// An empty arena of `width x height` cm (both finite, > 0 and at most
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE)).
    ///
    /// # Errors
    ///
    /// [`Error::InvalidParameter`] naming `width` or `height` if it is out of that range.
    pub fn new(width: f64, height: f64) -> Result<Self> {
        let (w, h) = (extent("width", width)?, extent("height", height)?);
        let c = [
            Point::new(0.0, 0.0),
            Point::new(w, 0.0),
            Point::new(w, h),
            Point::new(0.0, h),
        ];
        let segments = (0..4)
            .map(|i| Segment {
                a: c[i],
                b: c[(i + 1) % 4],
            })
            .collect();
        Ok(Self {
            width: w,
            height: h,
            obstacles: Vec::new(),
            segments,
        })
    }

    /// Adds an obstacle, which must lie within the walls.
    ///
    /// # Errors
    ///
    /// [`Error::OutsideArena`] if part of the obstacle lies outside the walls.
    pub fn with_obstacle(mut self, obstacle: Polygon) -> Result<Self> {
        let (x0, y0, x1, y1) = obstacle.bounds();
        if x0 < 0.0 || y0 < 0.0 || x1 > self.width || y1 > self.height {
            return Err(Error::OutsideArena("the obstacle"));
        }
        self.segments.extend(obstacle.edges());
        self.obstacles.push(obstacle);
        Ok(self)
    }

    /// Width, cm.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Height, cm.
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// Every wall piece: the four walls, then the obstacles' edges.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The distance (cm) from `origin` along unit direction `dir` to the nearest wall or
    /// obstacle, if one is within `max_range`. A ray with a non-finite origin or direction meets
    /// nothing (`None`).
    #[inline]
    pub fn ray_cast(&self, origin: &Point, dir: &Vector, max_range: f64) -> Option<f64> {
        let mut best = max_range;
        let mut hit = false;
        for s in &self.segments {
            if let Some(t) = s.ray_hit(origin, dir)
                && t <= best
            {
                best = t;
                hit = true;
            }
        }
        hit.then_some(best)
    }

    /// [`Arena::ray_cast`] from one `origin` along each direction (`dx[i]`, `dy[i]`), with
    /// `max_range` where nothing is within it: `out[i]` is
    /// `ray_cast(origin, &Vector::new(dx[i], dy[i]), max_range).unwrap_or(max_range)` bit for bit
    /// (the same arithmetic, with the wall pieces in the outer loop so that the rays run on
    /// vectors; the nearest distance does not depend on the order of the pieces). The slices are
    /// taken to their shortest length.
    #[inline]
    pub(crate) fn ray_cast_many(
        &self,
        origin: &Point,
        dx: &[f64],
        dy: &[f64],
        max_range: f64,
        out: &mut [f64],
    ) {
        let n = out.len().min(dx.len()).min(dy.len());
        let (dx, dy, out) = (&dx[..n], &dy[..n], &mut out[..n]);
        out.fill(max_range);
        for s in &self.segments {
            for ((best, x), y) in out.iter_mut().zip(dx).zip(dy) {
                let (t, meets) = s.ray_meets(origin, *x, *y);
                *best = if meets && t <= *best { t } else { *best };
            }
        }
    }

    /// The distance (cm) from `origin` along unit direction `dir` to the nearest wall or
    /// obstacle within `max_range`, with the angle of incidence (rad, [`Segment::incidence`]) on
    /// the piece it meets (at a corner, where two pieces meet at the same distance, the smaller
    /// angle).
    #[inline]
    pub fn ray_cast_incidence(
        &self,
        origin: &Point,
        dir: &Vector,
        max_range: f64,
    ) -> Option<(f64, f64)> {
        self.ray_cast_incidence_cos(origin, dir, max_range)
            .map(|(t, cos)| (t, cos.acos()))
    }

    /// [`Arena::ray_cast_incidence`] with the cosine of the angle ([`Segment::incidence_cos`]),
    /// for the sonar's inner loop (no acos).
    #[inline]
    pub fn ray_cast_incidence_cos(
        &self,
        origin: &Point,
        dir: &Vector,
        max_range: f64,
    ) -> Option<(f64, f64)> {
        let mut best: Option<(f64, &Segment)> = None;
        for s in &self.segments {
            if let Some(t) = s.ray_hit(origin, dir)
                && t <= max_range
            {
                match best {
                    // The angle only for ties, and once for the piece met.
                    Some((bt, bs))
                        if t > bt || (t == bt && s.incidence_cos(dir) <= bs.incidence_cos(dir)) => {
                    }
                    _ => best = Some((t, s)),
                }
            }
        }
        best.map(|(t, s)| (t, s.incidence_cos(dir)))
    }

    /// The distance (cm) from `p` to the nearest wall piece; NaN if a coordinate of `p` is NaN
    /// (a NaN is carried to the result, never dropped as `f64::min` would drop it).
    #[inline]
    pub fn clearance(&self, p: &Point) -> f64 {
        nearest(self.segments.iter().map(|s| s.distance_to(p)))
    }

    /// Whether `p` lies inside the walls and outside every obstacle.
    pub fn is_free(&self, p: &Point) -> bool {
        p.x > 0.0
            && p.y > 0.0
            && p.x < self.width
            && p.y < self.height
            && !self.obstacles.iter().any(|o| o.contains(p))
    }

    /// Whether a disc of `radius` cm centred at `c` fits: its centre is free and it touches no
    /// wall piece.
    #[inline]
    pub fn circle_fits(&self, c: &Point, radius: f64) -> bool {
        self.is_free(c) && self.clearance(c) >= radius
    }
}

/// The smallest of `distances` (infinity for none), NaN if any is NaN.
pub(crate) fn nearest(distances: impl Iterator<Item = f64>) -> f64 {
    distances.fold(
        f64::INFINITY,
        |best, d| {
            if d < best || d.is_nan() { d } else { best }
        },
    )
}
