//! Ray casts and shapes against analytic answers; bad shapes are errors.

use proptest::prelude::*;
use robot_model::{Arena, Error, Point, Polygon, Segment, direction};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// In an empty rectangle the ray cast equals the analytic distance to the boundary.
    #[test]
    fn ray_casts_match_analytic_distances(x in 1.0f64..89.0, y in 1.0f64..179.0, theta in -std::f64::consts::PI..std::f64::consts::PI) {
        let arena = Arena::new(90.0, 180.0).unwrap();
        let (c, s) = (theta.cos(), theta.sin());
        let tx = if c > 0.0 { (90.0 - x) / c } else if c < 0.0 { -x / c } else { f64::INFINITY };
        let ty = if s > 0.0 { (180.0 - y) / s } else if s < 0.0 { -y / s } else { f64::INFINITY };
        let expected = tx.min(ty);
        let got = arena.ray_cast(&Point::new(x, y), &direction(theta), 1000.0).unwrap();
        prop_assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
        // Clearance is the distance to the nearest wall.
        let clearance = x.min(90.0 - x).min(y).min(180.0 - y);
        prop_assert!((arena.clearance(&Point::new(x, y)) - clearance).abs() < 1e-12);
    }
}

#[test]
fn rays_hit_obstacles_first_and_respect_the_range() {
    let arena = Arena::new(100.0, 100.0)
        .unwrap()
        .with_obstacle(
            Polygon::new(vec![
                Point::new(50.0, 40.0),
                Point::new(60.0, 50.0),
                Point::new(50.0, 60.0),
            ])
            .unwrap(),
        )
        .unwrap();
    let d = arena
        .ray_cast(&Point::new(10.0, 50.0), &direction(0.0), 1000.0)
        .unwrap();
    assert!((d - 40.0).abs() < 1e-12);
    assert_eq!(
        arena.ray_cast(&Point::new(10.0, 50.0), &direction(0.0), 39.0),
        None
    );
    assert!(!arena.is_free(&Point::new(52.0, 50.0)));
    assert!(arena.is_free(&Point::new(70.0, 50.0)));
    assert!(!arena.is_free(&Point::new(-1.0, 50.0)));
}

#[test]
fn segments_measure_distances_to_their_ends_and_interior() {
    let s = Segment::new(Point::new(0.0, 0.0), Point::new(10.0, 0.0)).unwrap();
    assert_eq!(s.distance_to(&Point::new(5.0, 3.0)), 3.0);
    assert_eq!(s.distance_to(&Point::new(13.0, 4.0)), 5.0);
    assert_eq!(s.length(), 10.0);
    // Parallel rays miss.
    assert_eq!(s.ray_hit(&Point::new(0.0, 1.0), &direction(0.0)), None);
}

#[test]
fn degenerate_shapes_and_bad_sizes_are_errors() {
    // Before: ends 1e-200 apart were accepted, and distance_to gave NaN (the squared length
    // underflowed to 0, then 0 / 0).
    let (o, near) = (Point::new(0.0, 0.0), Point::new(1e-200, 0.0));
    assert!(matches!(
        Segment::new(o, near),
        Err(Error::DegenerateSegment { .. })
    ));
    let s = Segment::new(o, Point::new(1e-150, 0.0)).unwrap();
    assert!(s.distance_to(&Point::new(0.0, 5.0)).is_finite());
    let sliver = vec![o, near, Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
    assert!(matches!(
        Polygon::new(sliver),
        Err(Error::DegeneratePolygon(_))
    ));
    assert!(matches!(
        Polygon::new(vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)]),
        Err(Error::DegeneratePolygon(_))
    ));
    assert!(
        Polygon::new(vec![
            Point::new(0.0, 0.0),
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0)
        ])
        .is_err()
    );
    assert!(
        Polygon::new(vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0)
        ])
        .is_err()
    );
    assert!(
        Polygon::new(vec![
            Point::new(0.0, f64::NAN),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0)
        ])
        .is_err()
    );
    assert!(Polygon::rectangle(5.0, 0.0, 5.0, 3.0).is_err());
    assert!(Segment::new(Point::new(1.0, 2.0), Point::new(1.0, 2.0)).is_err());
    assert!(Arena::new(-90.0, 180.0).is_err());
    assert!(Arena::new(90.0, f64::INFINITY).is_err());
    let e = Arena::new(50.0, 50.0)
        .unwrap()
        .with_obstacle(Polygon::rectangle(40.0, 40.0, 60.0, 60.0).unwrap())
        .unwrap_err();
    assert_eq!(e, Error::OutsideArena("the obstacle"));
}
