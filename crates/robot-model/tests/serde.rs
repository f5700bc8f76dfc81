//! Crafted files: every deserialized type of robot-model refuses what its constructor refuses
//! (a typed error, no panic, no allocation beyond the data present), and valid values survive a
//! round trip bit for bit.
#![cfg(feature = "serde")]

use robot_model::{
    ActionSet, Arena, CellDistance, DiffDrive, GrayImage, Infrared, MotorCommand, Point, Polygon,
    Pose, Preprocessor, ScalarField, Scene, Segment, Tactile, Ultrasonic,
};
use serde::{Serialize, de::DeserializeOwned};

/// `json` must not load as a `T`; the message must name the problem (`needle`).
fn refused<T: DeserializeOwned + std::fmt::Debug>(json: &str, needle: &str) {
    match serde_json::from_str::<T>(json) {
        Ok(v) => panic!("{json} loaded as {v:?}"),
        Err(e) => assert!(e.to_string().contains(needle), "{json}: {e}"),
    }
}

/// `v` written and read back is `v`.
fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(v: &T) {
    let json = serde_json::to_string(v).unwrap();
    let back: T = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, v, "{json}");
}

#[test]
fn gray_image_files_are_checked_against_their_pixels() {
    refused::<GrayImage>(r#"{"width":0,"height":3,"pixels":[]}"#, "width x height");
    refused::<GrayImage>(r#"{"width":4,"height":4,"pixels":[1,2]}"#, "expected 4 x 4");
    // Sides whose product overflows, and a huge declared size with one pixel: refused without
    // reserving the declared size.
    refused::<GrayImage>(
        r#"{"width":18446744073709551615,"height":2,"pixels":[0]}"#,
        "width x height",
    );
    refused::<GrayImage>(
        r#"{"width":1099511627776,"height":1024,"pixels":[0]}"#,
        "expected 1099511627776 x 1024",
    );
    let img = GrayImage::from_pixels(2, 3, vec![0, 1, 2, 3, 4, 255]).unwrap();
    round_trip(&img);
    assert_eq!(
        serde_json::from_str::<GrayImage>(r#"{"width":2,"height":1,"pixels":[7,9]}"#)
            .unwrap()
            .get(1, 0),
        Some(9)
    );
}

#[test]
fn polygon_and_segment_files_are_checked() {
    refused::<Polygon>(r#"{"vertices":[]}"#, "fewer than 3 vertices");
    refused::<Polygon>(r#"{"vertices":[[0,0],[1,1]]}"#, "fewer than 3 vertices");
    refused::<Polygon>(r#"{"vertices":[[0,0],[1,1],[2,2]]}"#, "no area");
    refused::<Polygon>(r#"{"vertices":[[0,0],[0,0],[2,2]]}"#, "coincide");
    refused::<Polygon>(r#"{"vertices":[[0,0],[1e300,0],[0,1e300]]}"#, "vertex x");
    round_trip(&Polygon::rectangle(1.5, 2.0, 10.25, 30.0).unwrap());
    refused::<Segment>(r#"{"a":[1,1],"b":[1,1]}"#, "both ends");
    refused::<Segment>(r#"{"a":[1,1],"b":[1e10,1]}"#, "segment end");
    round_trip(&Segment::new(Point::new(0.1, 0.2), Point::new(-3.0, 4.0)).unwrap());
}

#[test]
fn pose_and_motor_command_files_are_checked() {
    refused::<Pose>(r#"{"x":1e300,"y":0,"theta":0}"#, "`x`");
    refused::<Pose>(r#"{"x":0,"y":-2e9,"theta":0}"#, "`y`");
    refused::<Pose>(r#"{"x":0,"y":0,"theta":10}"#, "`theta`");
    refused::<Pose>(r#"{"x":0,"y":0,"theta":-3.141592653589793}"#, "`theta`");
    round_trip(&Pose::new(12.5, -3.0, 7.0).unwrap());
    round_trip(&Pose::new(0.0, 0.0, std::f64::consts::PI).unwrap());
    refused::<MotorCommand>(r#"{"left":2,"right":0}"#, "`left`");
    refused::<MotorCommand>(r#"{"left":0,"right":-1.0000001}"#, "`right`");
    round_trip(&MotorCommand::new(-1.0, 0.25).unwrap());
}

#[test]
fn diff_drive_files_are_checked() {
    refused::<DiffDrive>(
        r#"{"wheel_base":0,"max_speed":1,"noise":0}"#,
        "`wheel_base`",
    );
    refused::<DiffDrive>(
        r#"{"wheel_base":-5,"max_speed":1,"noise":0}"#,
        "`wheel_base`",
    );
    refused::<DiffDrive>(r#"{"wheel_base":5,"max_speed":0,"noise":0}"#, "`max_speed`");
    refused::<DiffDrive>(r#"{"wheel_base":5,"max_speed":1,"noise":1}"#, "`noise`");
    round_trip(
        &DiffDrive::new(11.5, 26.4)
            .unwrap()
            .with_noise(0.05)
            .unwrap(),
    );
}

#[test]
fn arena_files_are_rebuilt_with_their_checks() {
    refused::<Arena>(
        r#"{"width":-5,"height":10,"obstacles":[],"segments":[]}"#,
        "`width`",
    );
    refused::<Arena>(r#"{"width":5,"height":1e300,"obstacles":[]}"#, "`height`");
    refused::<Arena>(
        r#"{"width":10,"height":10,"obstacles":[{"vertices":[[5,5],[20,5],[20,8]]}]}"#,
        "outside the arena",
    );
    let arena = Arena::new(90.0, 180.0)
        .unwrap()
        .with_obstacle(Polygon::rectangle(10.0, 10.0, 20.0, 30.0).unwrap())
        .unwrap();
    round_trip(&arena);
    // The wall pieces are rebuilt, not read: a file with crafted segments (as earlier versions
    // wrote them) gets the true ones.
    let crafted = r#"{"width":90,"height":180,"obstacles":[],"segments":[{"a":[0,0],"b":[0,0]}]}"#;
    let loaded: Arena = serde_json::from_str(crafted).unwrap();
    assert_eq!(loaded, Arena::new(90.0, 180.0).unwrap());
}

#[test]
fn action_set_files_are_checked() {
    refused::<ActionSet>(r#"{"commands":[],"names":[]}"#, "at least one action");
    refused::<ActionSet>(
        r#"{"commands":[{"left":1,"right":1}],"names":[]}"#,
        "one name per command",
    );
    refused::<ActionSet>(
        r#"{"commands":[{"left":3,"right":1}],"names":["x"]}"#,
        "`left`",
    );
    round_trip(&ActionSet::six());
    round_trip(&ActionSet::three());
}

#[test]
fn preprocessor_files_are_checked() {
    let with = |cols: usize, blur: &str| {
        format!(
            r#"{{"width":160,"height":120,"cols":{cols},"rows":9,"threshold":0.2,"black_level":64,"blur":{blur},"distance":"Chebyshev","combine":"Max"}}"#
        )
    };
    refused::<Preprocessor>(&with(0, "[1.0]"), "`cols x rows`");
    refused::<Preprocessor>(&with(161, "[1.0]"), "`cols x rows`");
    refused::<Preprocessor>(&with(12, "[1.5]"), "`blur`");
    let long = format!("[{}]", vec!["0.5"; 65].join(","));
    refused::<Preprocessor>(&with(12, &long), "at most 64 blur weights");
    refused::<Preprocessor>(
        r#"{"width":160,"height":120,"cols":12,"rows":9,"threshold":0,"black_level":64,"blur":[],"distance":"Chebyshev","combine":"Max"}"#,
        "`threshold`",
    );
    let loaded: Preprocessor = serde_json::from_str(&with(12, "[1.0,0.66,0.33]")).unwrap();
    assert_eq!(loaded, Preprocessor::vsam());
    round_trip(
        &Preprocessor::builder()
            .cell_distance(CellDistance::Manhattan)
            .combine(robot_model::BlurCombine::SumCapped)
            .build()
            .unwrap(),
    );
}

#[test]
fn sensor_and_scene_files_are_checked() {
    refused::<Tactile>(r#"{"angle":0,"reach":0,"half_width":0.1}"#, "`reach`");
    refused::<Tactile>(r#"{"angle":0,"reach":1,"half_width":-1}"#, "`half_width`");
    round_trip(&Tactile::front_left());
    let sonar = |rays: &str, min: &str| {
        format!(r#"{{"angle":0,"half_cone":0.2,"rays":{rays},"noise":3,"min_range":{min}}}"#)
    };
    refused::<Ultrasonic>(&sonar("0", "3"), "`rays`");
    refused::<Ultrasonic>(&sonar("1099511627776", "3"), "1024 rays");
    refused::<Ultrasonic>(&sonar("5", "300"), "`min_range`");
    round_trip(&Ultrasonic::nxt());
    // The specular limit passes the builder's check too (a NaN would silence the sonar).
    let specular = |limit: &str| {
        format!(
            r#"{{"angle":0,"half_cone":0.2,"rays":5,"noise":3,"min_range":3,"specular_limit":{limit}}}"#
        )
    };
    refused::<Ultrasonic>(&specular("-0.5"), "`max_incidence`");
    refused::<Ultrasonic>(&specular("1.6"), "`max_incidence`");
    round_trip(&Ultrasonic::builder().specular_limit(0.6).build().unwrap());
    refused::<Infrared>(r#"{"angle":0,"curve":[[1,5],[2,3]],"noise":0}"#, "`curve`");
    refused::<Infrared>(r#"{"angle":0,"curve":[[0,5]],"noise":0}"#, "`curve`");
    refused::<Infrared>(
        r#"{"angle":0,"curve":[[0,5],[0,3]],"noise":0}"#,
        "strictly increasing",
    );
    refused::<Infrared>(
        r#"{"angle":0,"curve":[[0,1e300],[1,-1e300]],"noise":0}"#,
        "`curve reading`",
    );
    refused::<Infrared>(r#"{"angle":0,"curve":[[0,5],[1,3]],"noise":-1}"#, "`noise`");
    round_trip(&Infrared::sharp(0.5).unwrap());
    refused::<ScalarField>(r#"{"base":1e300,"regions":[]}"#, "`base`");
    refused::<ScalarField>(
        r#"{"base":0,"regions":[[{"vertices":[[0,0],[1,0],[0,1]]},1,-2]]}"#,
        "`falloff`",
    );
    refused::<ScalarField>(
        r#"{"base":0,"regions":[[{"vertices":[[0,0],[1,0]]},1,2]]}"#,
        "fewer than 3",
    );
    let field = ScalarField::new(20.0)
        .unwrap()
        .with_region(Polygon::rectangle(0.0, 0.0, 5.0, 5.0).unwrap(), 3.0, 1.0)
        .unwrap();
    round_trip(&field);
    let scene = |band: &str, wall: &str| {
        format!(
            r#"{{"band_height":{band},"wall_height":{wall},"floor":230,"band":0,"wall":180,"above":120}}"#
        )
    };
    refused::<Scene>(&scene("50", "40"), "`band_height`");
    refused::<Scene>(&scene("-1", "40"), "`band_height`");
    refused::<Scene>(&scene("5", "0"), "`wall_height`");
    round_trip(&Scene::vsam());
    assert_eq!(
        serde_json::from_str::<Scene>(&scene("5", "40")).unwrap(),
        Scene::vsam()
    );
}
