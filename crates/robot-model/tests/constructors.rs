//! Every public constructor with arbitrary parameters: `Ok` or a typed `Err` naming the
//! problem, never a panic.

use proptest::prelude::*;
use robot_model::{
    Arena, Camera, DiffDrive, GrayImage, Infrared, MotorCommand, Point, Polygon, Pose,
    Preprocessor, ScalarField, Tactile, Ultrasonic,
};

/// Sizes log-uniform over the whole range of `usize`: 0, then 2^e for e uniform in [0, 64)
/// (saturating at `usize::MAX`), with the extremes and the 2^40 always in the mix.
fn any_size() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1usize),
        Just(1usize << 40),
        Just(usize::MAX),
        (0.0f64..64.0).prop_map(|e| 2f64.powf(e) as usize),
    ]
}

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
        check(Ultrasonic::builder().half_cone(a).rays(3).noise(b).min_range(c).build().map(|_| ()))?;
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
    fn cameras_images_preprocessing(w in any_size(), h in any_size(), fov in any_f64(),
                                    height in any_f64(), tilt in any_f64(), cols in any_size(),
                                    rows in any_size(), thr in any_f64(), blur_len in any_size()) {
        let pixels = w.checked_mul(h);
        // Cameras: building one costs a step per pixel, so the accepted sizes are tried small;
        // beyond Camera::MAX_PIXELS (and on overflow) the error comes before any work.
        match pixels {
            Some(n) if n > 0 && n <= 1 << 16 => {
                if let Ok(cam) = Camera::builder().resolution(w, h).hfov(fov).mounting_height(height).forward(0.0).tilt(tilt).build() {
                    prop_assert_eq!((cam.width(), cam.height()), (w, h));
                }
            }
            Some(n) if n > 0 && n <= Camera::MAX_PIXELS => {}
            _ => {
                let e = Camera::builder().resolution(w, h).hfov(fov).mounting_height(height).forward(0.0).tilt(tilt).build().unwrap_err();
                prop_assert!(e.to_string().contains("width x height"), "{}", e);
            }
        }
        // Images: from_pixels never allocates, so every size is tried; new only small ones.
        let few = vec![0u8; 7];
        match GrayImage::from_pixels(w, h, few) {
            Ok(img) => prop_assert_eq!(img.pixels().len(), 7),
            Err(e) => prop_assert!(pixels != Some(7), "{}", e),
        }
        if pixels.is_some_and(|n| n <= 1 << 16) {
            match GrayImage::new(w, h, 0) {
                Ok(img) => {
                    let r = Preprocessor::vsam().cells(&img);
                    prop_assert_eq!(r.is_ok(), w == 160 && h == 120);
                }
                Err(e) => prop_assert!(e.to_string().contains("width x height")),
            }
        }
        // Preprocessing: any sizes, never a panic (the checks do not overflow); a blur of any
        // length up to 2^12 weights (beyond the limit: refused).
        let blur = vec![0.5f32; blur_len.min(1 << 12)];
        match Preprocessor::builder().image(w, h).cells(cols, rows).threshold(thr).blur(blur.clone()).build() {
            Ok(pre) => {
                prop_assert!(cols <= w && rows <= h && blur.len() <= Preprocessor::MAX_BLUR);
                prop_assert_eq!(pre.len(), cols * rows);
                if pixels.is_some_and(|n| n <= 1 << 16) {
                    let img = GrayImage::new(w, h, 0).unwrap();
                    let v = pre.features(&img).unwrap();
                    prop_assert!(v.iter().all(|x| (0.0..=1.0).contains(x)));
                }
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("`cols x rows`") || m.contains("`threshold`")
                    || m.contains("`width x height`") || m.contains("`blur`"), "{}", m);
            }
        }
        // Sonar rays and Ko cells: any count.
        match Ultrasonic::builder().half_cone(0.2).rays(blur_len).build() {
            Ok(_) => prop_assert!((1..=Ultrasonic::MAX_RAYS).contains(&blur_len)),
            Err(e) => prop_assert!(e.to_string().contains("`rays`")),
        }
        let mut ko = robot_model::KoConfig::paper().unwrap();
        ko.cell = 200.0 / w.max(1) as f64;
        match robot_model::KoWorld::new(ko) {
            Ok(world) => prop_assert!(world.n_cells() <= robot_model::KoWorld::MAX_CELLS),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
        prop_assert!(GrayImage::new(usize::MAX / 2, 3, 0).is_err());
    }
}

#[test]
fn a_parameter_error_is_the_family_s_shared_type_with_the_same_message() {
    // robot-model's parameter errors are somrl_traits::InvalidParameter, wrapped: the fields
    // can be read and the text is what it was before the shared type.
    match Arena::new(-1.0, 1.0) {
        Err(robot_model::Error::InvalidParameter(p)) => {
            let shared: somrl_traits::InvalidParameter = p;
            assert_eq!((shared.name, shared.value), ("width", -1.0));
            assert_eq!(
                robot_model::Error::from(shared).to_string(),
                "invalid parameter `width` = -1: expected a finite length in (0, 1e9] cm"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn builders_name_the_parameter_out_of_range() {
    let name = |e: robot_model::Error| match e {
        robot_model::Error::InvalidParameter(p) => p.name,
        other => panic!("{other:?}"),
    };
    // The camera's height above the floor is `mounting_height` (it was `height`, the name of
    // the image's height too).
    let e = Camera::builder().mounting_height(-1.0).build().unwrap_err();
    assert_eq!(name(e), "mounting_height");
    assert_eq!(
        name(Camera::builder().forward(f64::NAN).build().unwrap_err()),
        "forward"
    );
    assert_eq!(
        name(Camera::builder().tilt(f64::INFINITY).build().unwrap_err()),
        "tilt"
    );
    let pre = Preprocessor::builder().black_level(0).threshold(1.5);
    assert_eq!(name(pre.build().unwrap_err()), "threshold");
    let sonar = Ultrasonic::builder().min_range(3.0);
    assert_eq!(name(sonar.angle(f64::NAN).build().unwrap_err()), "angle");
    assert_eq!(name(sonar.noise(-0.1).build().unwrap_err()), "noise");
    assert_eq!(
        name(sonar.min_range(255.0).build().unwrap_err()),
        "min_range"
    );
    assert_eq!(
        name(sonar.specular_limit(2.0).build().unwrap_err()),
        "max_incidence"
    );
    // A drive's wheel base and top speed have no default: unset, they are named.
    let drive = DiffDrive::builder().noise(0.1);
    assert_eq!(
        name(drive.max_speed(10.0).build().unwrap_err()),
        "wheel_base"
    );
    assert_eq!(
        name(drive.wheel_base(20.0).build().unwrap_err()),
        "max_speed"
    );
    let built = drive.wheel_base(20.0).max_speed(10.0).build().unwrap();
    assert_eq!(
        built,
        DiffDrive::new(20.0, 10.0).unwrap().with_noise(0.1).unwrap()
    );
    assert_eq!(
        name(built.to_builder().noise(1.0).build().unwrap_err()),
        "noise"
    );
    // Parameters not set keep the paper's values, and a sensor's own parameters come back.
    let specular = Ultrasonic::builder().specular_limit(0.5).build().unwrap();
    assert_eq!(specular.to_builder().build().unwrap(), specular);
    assert_eq!(
        specular.to_builder().without_specular().build().unwrap(),
        Ultrasonic::nxt()
    );
}
