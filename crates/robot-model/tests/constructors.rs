//! Every public constructor with arbitrary parameters: `Ok` or a typed `Err` naming the
//! problem, never a panic.

use proptest::prelude::*;
use robot_model::{
    Arena, Camera, DiffDrive, GrayImage, Infrared, MotorCommand, Point, Polygon, Pose,
    Preprocessor, ScalarField, Tactile, Ultrasonic,
};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(f64::MAX),
        -1e4f64..1e4,
        proptest::num::f64::ANY,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn geometry_and_bodies(a in any_f64(), b in any_f64(), c in any_f64(), d in any_f64()) {
        let check = |r: Result<(), robot_model::Error>| -> Result<(), TestCaseError> {
            if let Err(e) = r {
                prop_assert!(!e.to_string().is_empty());
            }
            Ok(())
        };
        check(Arena::new(a, b).map(|_| ()))?;
        check(Polygon::rectangle(a, b, c, d).map(|_| ()))?;
        check(Polygon::new(vec![Point::new(a, b), Point::new(c, d), Point::new(a, d)]).map(|_| ()))?;
        check(Pose::new(a, b, c).map(|_| ()))?;
        check(DiffDrive::new(a, b).and_then(|d2| d2.with_noise(c)).map(|_| ()))?;
        check(MotorCommand::new(a, b).map(|_| ()))?;
        check(Tactile::new(a, b, c).map(|_| ()))?;
        check(Ultrasonic::nxt().with_cone(a, 3).and_then(|u| u.with_noise(b)).and_then(|u| u.with_min_range(c)).map(|_| ()))?;
        check(Infrared::sharp(d).and_then(|i| i.with_noise(a)).map(|_| ()))?;
        check(ScalarField::new(a).map(|_| ()))?;
        check(Infrared::with_curve(a, vec![(0.0, b), (c.abs(), d)]).map(|_| ()))?;
        check(robot_model::ActionSet::custom(vec![]).map(|_| ()))?;
        if let Ok(cmd) = MotorCommand::new(a.clamp(-1.0, 1.0), 0.0) {
            check(robot_model::ActionSet::custom(vec![(cmd, "x".into())]).map(|_| ()))?;
        }
        if let (Ok(arena), Ok(pose)) = (Arena::new(100.0, 100.0), Pose::new(a, b, 0.0)) {
            check(robot_model::Body::place(&arena, pose, c).map(|_| ()))?;
            if let Ok(field) = ScalarField::new(1.0)
                && let Ok(region) = Polygon::rectangle(0.0, 0.0, 10.0, 10.0)
            {
                check(field.with_region(region, a, b).map(|_| ()))?;
            }
        }
        if let Err(e) = DiffDrive::new(a, 10.0) {
            prop_assert!(e.to_string().contains("`wheel_base`"));
        }
        if let Err(e) = Arena::new(10.0, b) {
            prop_assert!(e.to_string().contains("`height`"));
        }
    }

    #[test]
    fn cameras_images_preprocessing(w in 0usize..400, h in 0usize..300, fov in any_f64(),
                                    height in any_f64(), tilt in any_f64(), cols in 0usize..30,
                                    rows in 0usize..30, thr in any_f64()) {
        let _ = Camera::new(w.min(200), h.min(150), fov, height, 0.0, tilt);
        match GrayImage::new(w, h, 0) {
            Ok(img) => {
                let pre = Preprocessor::vsam();
                let r = pre.cells(&img);
                prop_assert_eq!(r.is_ok(), w == 160 && h == 120);
            }
            Err(e) => prop_assert!(e.to_string().contains("width x height")),
        }
        if let Err(e) = Preprocessor::new(160, 120, cols, rows, thr, 64, vec![1.0, 0.5]) {
            let m = e.to_string();
            prop_assert!(m.contains("`cols x rows`") || m.contains("`threshold`"), "{}", m);
        }
        prop_assert!(GrayImage::new(usize::MAX / 2, 3, 0).is_err());
    }
}
