//! The rendered image against the pinhole formula, and the VSAM preprocessing by hand.

use robot_model::{
    Arena, BlurCombine, Camera, CellDistance, Error, GrayImage, Pose, Preprocessor, Scene,
};
use std::f64::consts::FRAC_PI_2;

/// The image row (continuous, from the top) at which a point `depth` cm ahead along the optical
/// axis's azimuth, at height `z`, appears: the pinhole formula for a camera at height `h` pitched
/// down by `tilt`, focal length `f`, `rows` rows.
fn pinhole_row(f: f64, rows: usize, h: f64, tilt: f64, depth: f64, z: f64) -> f64 {
    let below_axis = ((h - z) / depth).atan() - tilt;
    rows as f64 / 2.0 + f * below_axis.tan()
}

#[test]
fn the_band_sits_where_the_pinhole_formula_puts_it() {
    let cam = Camera::vsam().unwrap();
    let scene = Scene::vsam();
    let f = cam.focal_length();
    let arena = Arena::new(90.0, 180.0).unwrap();
    // Facing the far wall (y = 180) from several distances, and at angles to it: along the
    // centre column's ray the wall is (distance / cos angle) away.
    for (y, angle_deg) in [
        (100.0, 0.0f64),
        (130.0, 0.0),
        (150.0, 0.0),
        (120.0, 20.0),
        (140.0, -30.0),
    ] {
        let angle = angle_deg.to_radians();
        let pose = Pose::new(45.0, y, FRAC_PI_2 + angle).unwrap();
        let img = cam.render(&arena, &pose, &scene).unwrap();
        let camera_y = y + 5.0 * (FRAC_PI_2 + angle).sin();
        let along = (180.0 - camera_y) / angle.cos();
        // The centre column of an even width is between two columns: use column 80, whose
        // azimuth is half a pixel off centre, and allow a pixel for it.
        let col: Vec<u8> = (0..120).map(|v| img.get(80, v).unwrap()).collect();
        let band: Vec<usize> = (0..120).filter(|v| col[*v] == scene.band()).collect();
        assert!(!band.is_empty(), "no band at y {y}, angle {angle_deg}");
        let (top, bottom) = (
            *band.first().unwrap() as f64,
            *band.last().unwrap() as f64 + 1.0,
        );
        let expect_top = pinhole_row(f, 120, 20.0, cam.tilt(), along, 5.0);
        let expect_bottom = pinhole_row(f, 120, 20.0, cam.tilt(), along, 0.0);
        assert!(
            (top - expect_top).abs() <= 1.0,
            "top {top} vs {expect_top} at y {y}, {angle_deg} deg"
        );
        assert!(
            (bottom - expect_bottom.min(120.0)).abs() <= 1.0,
            "bottom {bottom} vs {expect_bottom} at y {y}, {angle_deg} deg"
        );
        // Above the band the wall, below it the floor.
        assert_eq!(col[top as usize - 1], scene.wall());
        if (bottom as usize) < 120 {
            assert_eq!(col[bottom as usize], scene.floor());
        }
    }
}

#[test]
fn a_camera_that_cannot_see_the_floor_is_refused() {
    // Tilted up so far that no pixel looks down.
    assert!(matches!(
        Camera::builder().hfov(1.0).forward(0.0).tilt(-1.0).build(),
        Err(Error::CameraCannotSeeFloor(_))
    ));
    assert!(
        Camera::builder()
            .hfov(1.0)
            .forward(0.0)
            .tilt(1.4)
            .build()
            .is_err(),
        "rows looking backward"
    );
    assert!(
        Camera::builder()
            .resolution(0, 120)
            .hfov(1.0)
            .forward(0.0)
            .tilt(0.1)
            .build()
            .is_err()
    );
    assert!(
        Camera::builder()
            .hfov(3.2)
            .forward(0.0)
            .tilt(0.1)
            .build()
            .is_err()
    );
    assert!(
        Camera::builder()
            .hfov(1.0)
            .mounting_height(-20.0)
            .forward(0.0)
            .tilt(0.1)
            .build()
            .is_err()
    );
    let cam = Camera::vsam().unwrap();
    let mut wrong = GrayImage::new(80, 60, 0).unwrap();
    assert!(matches!(
        cam.render_into(
            &Arena::new(90.0, 180.0).unwrap(),
            &Pose::new(45.0, 90.0, 0.0).unwrap(),
            &Scene::vsam(),
            &mut wrong
        ),
        Err(Error::ImageSize { .. })
    ));
}

fn image_with_cells(cells: &[(usize, usize)]) -> GrayImage {
    let mut img = GrayImage::new(160, 120, 255).unwrap();
    for &(cx, cy) in cells {
        for y in cy * 120 / 9..(cy + 1) * 120 / 9 {
            for x in cx * 160 / 12..(cx + 1) * 160 / 12 {
                img.set(x, y, 0);
            }
        }
    }
    img
}

#[test]
fn cells_turn_on_at_twenty_percent_black() {
    let pre = Preprocessor::vsam();
    // Cell (0, 0) spans 13 x 13 = 169 pixels: 34 black pixels (20.1%) set it, 33 do not.
    for (black, expect) in [(33usize, 0u8), (34, 1)] {
        let mut img = GrayImage::new(160, 120, 255).unwrap();
        for i in 0..black {
            img.set(i % 13, i / 13, 10);
        }
        assert_eq!(pre.cells(&img).unwrap()[0], expect, "{black} black pixels");
    }
    // Gray above the black level does not count.
    let mut img = GrayImage::new(160, 120, 255).unwrap();
    for i in 0..169 {
        img.set(i % 13, i / 13, 65);
    }
    assert_eq!(pre.cells(&img).unwrap()[0], 0);
    assert!(pre.cells(&GrayImage::new(100, 100, 0).unwrap()).is_err());
}

#[test]
fn figure_2_two_shifted_lines_are_orthogonal_before_the_blur_and_not_after() {
    let pre = Preprocessor::vsam();
    // Two horizontal lines one cell apart: no cell in common.
    let a = image_with_cells(&(2..10).map(|x| (x, 4)).collect::<Vec<_>>());
    let b = image_with_cells(&(2..10).map(|x| (x, 5)).collect::<Vec<_>>());
    let (ca, cb) = (pre.cells(&a).unwrap(), pre.cells(&b).unwrap());
    let dot_cells: u32 = ca.iter().zip(&cb).map(|(x, y)| u32::from(x * y)).sum();
    assert_eq!(dot_cells, 0, "orthogonal before the blur");
    let (fa, fb) = (pre.features(&a).unwrap(), pre.features(&b).unwrap());
    let dot: f32 = fa.iter().zip(&fb).map(|(x, y)| x * y).sum();
    assert!(dot > 5.0, "similar after the blur: {dot}");
    let norm = |v: &[f32]| v.iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!(dot / (norm(&fa) * norm(&fb)) > 0.7);
}

#[test]
fn blur_weights_by_hand_and_the_other_rules() {
    let pre = Preprocessor::vsam();
    let mut cells = vec![0u8; 108];
    cells[4 * 12 + 5] = 1; // cell (5, 4)
    let v = pre.blur(&cells).unwrap();
    assert_eq!(v[4 * 12 + 5], 1.0);
    assert_eq!(v[5 * 12 + 6], 0.66); // diagonal: Chebyshev 1
    assert_eq!(v[4 * 12 + 7], 0.33);
    assert_eq!(v[6 * 12 + 7], 0.33);
    assert_eq!(v[4 * 12 + 8], 0.0);
    let man = Preprocessor::builder()
        .cell_distance(CellDistance::Manhattan)
        .combine(BlurCombine::Max)
        .build()
        .unwrap();
    let v = man.blur(&cells).unwrap();
    assert_eq!(v[5 * 12 + 6], 0.33); // diagonal: Manhattan 2
    assert_eq!(v[6 * 12 + 7], 0.0);
    // Overlaps: two 1-cells two apart, the middle gets 0.66 by max and 1 by capped sum.
    cells[4 * 12 + 7] = 1;
    assert_eq!(pre.blur(&cells).unwrap()[4 * 12 + 6], 0.66);
    let sum = Preprocessor::builder()
        .combine(BlurCombine::SumCapped)
        .build()
        .unwrap();
    assert_eq!(sum.blur(&cells).unwrap()[4 * 12 + 6], 1.0);
    assert!(pre.blur(&[0u8; 10]).is_err());
    assert!(
        Preprocessor::builder()
            .threshold(0.0)
            .blur(vec![1.0])
            .build()
            .is_err()
    );
    assert!(Preprocessor::builder().blur(vec![1.5]).build().is_err());
    assert!(
        Preprocessor::builder()
            .cells(200, 9)
            .blur(vec![1.0])
            .build()
            .is_err()
    );
}
