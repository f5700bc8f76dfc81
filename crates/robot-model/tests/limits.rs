//! The reproducers of hangs, aborts, panics and vanishing NaNs: each is now a typed
//! error, a bounded cost, or a NaN carried to the result.

use rand::SeedableRng;
use robot_model::{
    Arena, Body, Camera, DiffDrive, Error, GrayImage, Infrared, KoConfig, KoWorld, NxtConfig,
    NxtWorld, Point, Polygon, Pose, Preprocessor, ScalarField, TopDown, Ultrasonic, VsamConfig,
    VsamWorld,
};
use somrl_traits::{ActionId, Environment};

fn message(e: Error) -> String {
    e.to_string()
}

#[test]
fn a_huge_dt_costs_no_more_than_the_arena_holds() {
    // Before: one collision check per half radius of arc, ~50 hours for dt = 1e12.
    let arena = Arena::new(100.0, 100.0).unwrap();
    let drive = DiffDrive::new(10.0, 30.0).unwrap();
    let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), 5.0).unwrap();
    assert!(body.move_by(&arena, &drive, 30.0, 30.0, 1e12).unwrap());
    assert!(
        body.pose().x() <= 95.0 && body.pose().x() > 94.9,
        "{:?}",
        body.pose()
    );
    // An arc that closes into a circle inside the arena: any dt, it stays on the circle.
    let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), 5.0).unwrap();
    assert!(!body.move_by(&arena, &drive, 2.0, 8.0, 1e12).unwrap());
    assert!(arena.circle_fits(&body.pose().position(), 5.0));
    // Spinning in place for a very long time.
    assert!(!body.move_by(&arena, &drive, -5.0, 5.0, 1e15).unwrap());
    // The fastest finite wheels for a long time: a typed error only where the turn overflows.
    let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), 5.0).unwrap();
    assert!(body.move_by(&arena, &drive, 1e300, 1e300, 1e10).unwrap());
    assert!(arena.circle_fits(&body.pose().position(), 5.0));
    assert!(
        body.pose().x() <= 95.0 && body.pose().x() > 94.9,
        "{:?}",
        body.pose()
    );
    let before = *body.pose();
    let e = body
        .move_by(&arena, &drive, -f64::MAX, f64::MAX, 1.0)
        .unwrap_err();
    assert!(message(e).contains("finite"));
    assert_eq!(
        *body.pose(),
        before,
        "an error leaves the body where it was"
    );
}

#[test]
fn bad_move_inputs_are_errors_not_silent_stalls() {
    let arena = Arena::new(100.0, 100.0).unwrap();
    let drive = DiffDrive::new(10.0, 30.0).unwrap();
    let mut body = Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), 5.0).unwrap();
    assert!(
        message(
            body.move_by(&arena, &drive, f64::NAN, 1.0, 1.0)
                .unwrap_err()
        )
        .contains("`left`")
    );
    assert!(
        message(
            body.move_by(&arena, &drive, 1.0, f64::INFINITY, 1.0)
                .unwrap_err()
        )
        .contains("`right`")
    );
    assert!(message(body.move_by(&arena, &drive, 1.0, 1.0, -1.0).unwrap_err()).contains("`dt`"));
    assert!(
        message(
            body.move_by(&arena, &drive, 1.0, 1.0, f64::NAN)
                .unwrap_err()
        )
        .contains("`dt`")
    );
    // A body tiny for its arena on a long move: refused with the limit, not run for hours.
    let big = Arena::new(1e9, 1e9).unwrap();
    let mut tiny = Body::place(&big, Pose::new(5e8, 5e8, 0.0).unwrap(), 1e-6).unwrap();
    let e = tiny.move_by(&big, &drive, 30.0, 30.0, 1e9).unwrap_err();
    assert!(message(e).contains("2^20"));
}

#[test]
fn worlds_step_in_bounded_time_for_any_dt() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let mut cfg = NxtConfig::paper().unwrap();
    cfg.dt = 1e12;
    let arena = cfg.arena.clone();
    let mut nxt = NxtWorld::new(cfg).unwrap();
    nxt.reset(&mut rng).unwrap();
    for a in [0, 1, 2, 0, 0] {
        nxt.step(ActionId::new(a), &mut rng).unwrap();
        assert!(arena.circle_fits(&nxt.pose().unwrap().position(), 8.0));
    }
    let mut cfg = VsamConfig::paper().unwrap();
    cfg.dt = 1e12;
    let mut vsam = VsamWorld::new(cfg).unwrap();
    vsam.reset(&mut rng).unwrap();
    for a in 0..6 {
        vsam.step(ActionId::new(a), &mut rng).unwrap();
    }
}

#[test]
fn a_huge_camera_is_a_typed_error() {
    // Before: an abort (80 GB of ray slopes).
    let e = Camera::builder()
        .resolution(100_000, 100_000)
        .build()
        .unwrap_err();
    assert!(message(e).contains("2^22"));
    // Before: accepted, and 27 s to build (2^28 pixels).
    assert!(Camera::builder().resolution(1 << 28, 1).build().is_err());
    let e = Camera::builder()
        .resolution(usize::MAX, 2)
        .build()
        .unwrap_err();
    assert!(message(e).contains("width x height"));
    assert!(Camera::builder().resolution(0, 5).build().is_err());
}

#[test]
fn preprocessor_errors_never_overflow_and_blur_is_bounded() {
    // Before: a panic while building the error message (cols x rows overflowed).
    let e = Preprocessor::builder()
        .image(10, 10)
        .cells(usize::MAX, 2)
        .blur(vec![1.0])
        .build()
        .unwrap_err();
    assert!(message(e).contains("`cols x rows`"));
    assert!(
        Preprocessor::builder()
            .image(usize::MAX, usize::MAX)
            .cells(2, 2)
            .blur(vec![])
            .build()
            .is_err()
    );
    assert!(
        Preprocessor::builder()
            .image(1 << 40, 1 << 40)
            .cells(2, 2)
            .blur(vec![])
            .build()
            .is_err()
    );
    assert!(
        Preprocessor::builder()
            .image(0, 10)
            .cells(1, 1)
            .blur(vec![])
            .build()
            .is_err()
    );
    // Before: any blur length, quadratic per image.
    let e = Preprocessor::builder()
        .blur(vec![0.5; 1 << 16])
        .build()
        .unwrap_err();
    assert!(message(e).contains("at most 64"));
    // The longest blur allowed costs what the grid holds, and matches a blur of the grid's
    // reach exactly.
    let long = Preprocessor::builder().blur(vec![0.5; 64]).build().unwrap();
    let short = Preprocessor::builder().blur(vec![0.5; 12]).build().unwrap();
    let mut cells = vec![0u8; 108];
    cells[0] = 1;
    cells[107] = 1;
    assert_eq!(long.blur(&cells).unwrap(), short.blur(&cells).unwrap());
    // Before: 4096 x 4096 cells with 64 weights were accepted, and an all-black image ran for
    // more than a minute (2.7e11 cell updates).
    let e = Preprocessor::builder()
        .image(4096, 4096)
        .cells(4096, 4096)
        .blur(vec![0.5; 64])
        .build()
        .unwrap_err();
    assert!(message(e).contains("MAX_BLUR_WORK"));
    assert!(
        Preprocessor::builder()
            .image(4096, 4096)
            .cells(1024, 1024)
            .blur(vec![1.0, 0.66, 0.33])
            .build()
            .is_ok()
    );
}

#[test]
fn ultrasonic_ray_count_is_bounded() {
    // Before: accepted, one ray cast per ray for 2^40 rays on every reading.
    let e = Ultrasonic::builder()
        .half_cone(0.2)
        .rays(1 << 40)
        .build()
        .unwrap_err();
    assert!(message(e).contains("1024"));
    assert!(
        Ultrasonic::builder()
            .half_cone(0.2)
            .rays(1024)
            .build()
            .is_ok()
    );
    assert!(
        Ultrasonic::builder()
            .half_cone(0.2)
            .rays(usize::MAX)
            .build()
            .is_err()
    );
}

#[test]
fn ko_world_with_a_tiny_cell_is_an_error() {
    // Before: accepted, then n_cells() overflowed.
    for cell in [1e-300, 1e-6, 200.0 / (1u64 << 17) as f64] {
        let mut cfg = KoConfig::paper().unwrap();
        cfg.cell = cell;
        let e = KoWorld::new(cfg).unwrap_err();
        assert!(message(e).contains("`cell`"), "cell {cell}");
    }
    let mut cfg = KoConfig::paper().unwrap();
    cfg.cell = 200.0 / 1024.0;
    assert_eq!(KoWorld::new(cfg).unwrap().n_cells(), 1 << 20);
    let mut cfg = KoConfig::paper().unwrap();
    cfg.goal_reward = f64::NAN;
    assert!(message(KoWorld::new(cfg).unwrap_err()).contains("`goal_reward`"));
}

#[test]
fn clearance_and_fields_carry_nan() {
    // Before: f64::min dropped the NaN and clearance read infinity.
    let arena = Arena::new(100.0, 100.0).unwrap();
    assert!(arena.clearance(&Point::new(f64::NAN, 5.0)).is_nan());
    assert!(arena.clearance(&Point::new(5.0, f64::NAN)).is_nan());
    assert_eq!(arena.clearance(&Point::new(5.0, 50.0)), 5.0);
    assert!(!arena.circle_fits(&Point::new(f64::NAN, 5.0), 1.0));
    let field = ScalarField::new(20.0)
        .unwrap()
        .with_region(Polygon::rectangle(0.0, 0.0, 5.0, 5.0).unwrap(), 3.0, 10.0)
        .unwrap();
    assert!(field.value(&Point::new(f64::NAN, 1.0)).is_nan());
    assert!(field.value(&Point::new(f64::INFINITY, 1.0)).is_nan());
}

#[test]
fn finite_inputs_give_finite_geometry_or_an_error() {
    assert!(Pose::new(1e300, 0.0, 0.0).is_err());
    assert!(Arena::new(f64::MAX, 1.0).is_err());
    assert!(Polygon::rectangle(-f64::MAX, -f64::MAX, f64::MAX, f64::MAX).is_err());
    let p = Polygon::rectangle(-1e9, -1e9, 1e9, 1e9).unwrap();
    assert!(p.area().is_finite());
    // The exact arc from finite speeds that overflow: an error, not an infinite pose.
    let d = DiffDrive::new(1e-300, 1.0).unwrap();
    let start = Pose::new(0.0, 0.0, 0.0).unwrap();
    assert!(d.advance(&start, 0.0, 1e10, 1.0).is_err());
    let d = DiffDrive::new(10.0, 1.0).unwrap();
    assert!(d.advance(&start, f64::MAX, f64::MAX, 10.0).is_err());
    assert!(d.advance(&start, 1.0, 1.0, 1e10).is_err(), "beyond 1e9 cm");
    assert!(Infrared::sharp(f64::NAN).is_err());
    assert!(Infrared::with_curve(0.0, vec![(0.0, f64::MAX), (1.0, -f64::MAX)]).is_err());
    let ir = Infrared::with_curve(0.0, vec![(0.0, 1e15), (1.0, -1e15)]).unwrap();
    assert!(ir.response(0.5).is_finite());
    assert!(ScalarField::new(f64::MAX).is_err());
}

#[test]
fn images_and_pictures_check_sizes_before_allocating() {
    // Before: from_pixels reserved width x height first (a terabyte here) and only then compared.
    let e = GrayImage::from_pixels(1 << 20, 1 << 20, vec![0]).unwrap_err();
    assert!(matches!(e, Error::ImageSize { .. }), "{e}");
    assert!(GrayImage::from_pixels(usize::MAX, 2, vec![]).is_err());
    // Before: a cast overflow (a panic) or an abort for a scale this large.
    let arena = Arena::new(90.0, 180.0).unwrap();
    let e = TopDown::new(&arena, 1e300).unwrap_err();
    assert!(message(e).contains("2^24"));
    assert!(TopDown::new(&arena, 1e4).is_err());
    // A path far outside the picture costs what the picture holds (before: one dot per pixel
    // of the whole line, 1e9 of them here).
    let far = [
        Pose::new(10.0, 10.0, 0.0).unwrap(),
        Pose::new(1e9, 1e9, 0.0).unwrap(),
        Pose::new(-1e9, 1e9, 0.0).unwrap(),
    ];
    let img = TopDown::new(&arena, 1.0)
        .unwrap()
        .trajectory(&far, [200, 0, 0])
        .robot(&far[1], 1e9, [0, 0, 200])
        .region(
            &Polygon::rectangle(-1e9, -1e9, 1e9, 1e9).unwrap(),
            [0, 200, 0],
        )
        .finish();
    assert_eq!(img.get(10, 170), Some([0, 200, 0]));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

    /// Wheel speeds up to 1e300 cm/s and durations up to 1e15 s: a move either ends with the
    /// body in free space or is a typed error that leaves it where it was.
    #[test]
    fn any_finite_move_stays_in_free_space(l_exp in -3.0f64..300.0, r_exp in -3.0f64..300.0,
                                           signs in 0u8..4, dt_exp in -3.0f64..15.0,
                                           theta in -3.0f64..3.0) {
        let arena = Arena::new(100.0, 100.0)
            .unwrap()
            .with_obstacle(Polygon::rectangle(70.0, 20.0, 72.0, 80.0).unwrap())
            .unwrap();
        let drive = DiffDrive::new(10.0, 30.0).unwrap();
        let mut body = Body::place(&arena, Pose::new(40.0, 50.0, theta).unwrap(), 5.0).unwrap();
        let left = 10f64.powf(l_exp) * if signs & 1 == 0 { 1.0 } else { -1.0 };
        let right = 10f64.powf(r_exp) * if signs & 2 == 0 { 1.0 } else { -1.0 };
        let dt = 10f64.powf(dt_exp);
        let before = *body.pose();
        match body.move_by(&arena, &drive, left, right, dt) {
            Ok(_) => proptest::prop_assert!(arena.circle_fits(&body.pose().position(), 5.0),
                                            "{:?}", body.pose()),
            Err(e) => {
                proptest::prop_assert!(e.to_string().contains("finite"), "{}", e);
                proptest::prop_assert_eq!(*body.pose(), before);
            }
        }
    }
}
