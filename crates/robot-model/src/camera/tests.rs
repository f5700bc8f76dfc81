//! The render against the one it replaced (issue 22), bit for bit: one ray cast (segment by
//! segment) and three binary searches per column, then the column's pixels one by one.

use super::*;
use crate::geometry::{Point, Polygon, Vector};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// The render before issue 22, kept as it was: the reference the fast one must equal.
fn reference_render(cam: &Camera, arena: &Arena, pose: &Pose, scene: &Scene) -> GrayImage {
    let mut img = GrayImage::new(cam.width, cam.height, 77).unwrap();
    let origin = pose.position() + pose.heading() * cam.forward;
    let range = 2.0 * (arena.width() + arena.height());
    let (w, h) = (cam.width, cam.height);
    let pixels = img.pixels_mut();
    for u in 0..w {
        let wall = reference_ray_cast(
            arena,
            &origin,
            &direction(pose.theta + cam.azimuth[u]),
            range,
        )
        .unwrap_or(range);
        let slopes: Vec<f64> = (0..h).map(|v| slope_at(cam, u, v)).collect();
        let h0 = cam.cam_height;
        let above = slopes.partition_point(|s| h0 + wall * s >= scene.wall_height);
        let wall_end = slopes.partition_point(|s| h0 + wall * s >= scene.band_height);
        let band_end = slopes.partition_point(|s| !(*s < 0.0 && h0 <= -s * wall));
        let runs = [
            (0, above, scene.above),
            (above, wall_end.max(above), scene.wall),
            (
                wall_end.max(above),
                band_end.max(wall_end).max(above),
                scene.band,
            ),
            (band_end.max(wall_end).max(above), h, scene.floor),
        ];
        for (start, end, value) in runs {
            for v in start..end {
                pixels[v * w + u] = value;
            }
        }
    }
    img
}

/// The slope of the ray of column `u`, row `v`, in either layout of the camera's table.
fn slope_at(cam: &Camera, u: usize, v: usize) -> f64 {
    if cam.monotone {
        cam.slope[v * cam.width + u]
    } else {
        cam.slope[u * cam.height + v]
    }
}

/// `Arena::ray_cast` and `Segment::ray_hit` before issue 22, kept as they were.
fn reference_ray_cast(arena: &Arena, origin: &Point, dir: &Vector, max_range: f64) -> Option<f64> {
    let ray_hit = |s: &crate::Segment| {
        let e = s.b - s.a;
        let denom = dir.x * e.y - dir.y * e.x;
        if denom == 0.0 {
            return None;
        }
        let w = s.a - origin;
        let t = (w.x * e.y - w.y * e.x) / denom;
        let u = (w.x * dir.y - w.y * dir.x) / denom;
        (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
    };
    let mut best = max_range;
    let mut hit = false;
    for s in arena.segments() {
        if let Some(t) = ray_hit(s)
            && t <= best
        {
            best = t;
            hit = true;
        }
    }
    hit.then_some(best)
}

/// Poses over the whole of `arena` and beyond it: on the walls, a few mm from them, in the
/// corners, in the middle, outside; headings along the axes, the diagonals and 19 others.
pub(crate) fn poses(arena: &Arena) -> Vec<Pose> {
    let along = |side: f64| {
        let near = [0.0, 0.004, 0.3, 2.0, 10.0];
        let inside = [0.25, 0.5, 0.75, 0.9].map(|f| f * side);
        let far = [side - 2.0, side - 0.3, side - 0.004, side, side + 3.0, -1.0];
        near.into_iter()
            .chain(inside)
            .chain(far)
            .collect::<Vec<f64>>()
    };
    let mut headings = vec![0.0, FRAC_PI_2, PI, -FRAC_PI_2, FRAC_PI_4, -3.0 * FRAC_PI_4];
    headings.extend((0..19).map(|k| k as f64 * TAU / 19.0 + 0.01));
    let mut poses = Vec::new();
    for x in along(arena.width()) {
        for y in along(arena.height()) {
            for theta in &headings {
                poses.push(Pose::new(x, y, *theta).unwrap());
            }
        }
    }
    poses
}

/// The VSAM arena, and one with a box and a triangle in it.
pub(crate) fn arenas() -> Vec<Arena> {
    let with_obstacles = Arena::new(90.0, 180.0)
        .unwrap()
        .with_obstacle(Polygon::rectangle(40.0, 80.0, 50.0, 100.0).unwrap())
        .unwrap()
        .with_obstacle(
            Polygon::new(vec![
                Point::new(10.0, 130.0),
                Point::new(30.0, 135.0),
                Point::new(15.0, 160.0),
            ])
            .unwrap(),
        )
        .unwrap();
    vec![Arena::new(90.0, 180.0).unwrap(), with_obstacles]
}

pub(crate) fn cameras() -> Vec<Camera> {
    let b = Camera::builder;
    let mut searched = Camera::vsam().unwrap();
    // The binary-search path, which a camera whose slopes do not fall would take (its table
    // column by column).
    searched.slope = (0..searched.width * searched.height)
        .map(|i| slope_at(&searched, i / searched.height, i % searched.height))
        .collect();
    searched.monotone = false;
    vec![
        Camera::vsam().unwrap(),
        searched,
        // Several blocks of columns, the last one partial; a wide, low, barely tilted lens.
        b().resolution(200, 50)
            .hfov(90f64.to_radians())
            .tilt(5f64.to_radians())
            .mounting_height(10.0)
            .forward(0.0)
            .build()
            .unwrap(),
        // At the wall's height, steeply down, tall and narrow.
        b().resolution(33, 60)
            .mounting_height(40.0)
            .tilt(35f64.to_radians())
            .build()
            .unwrap(),
        // More rows than a byte counts (the run ends held in 32-bit words), two blocks.
        b().resolution(70, 300)
            .hfov(30f64.to_radians())
            .tilt(10f64.to_radians())
            .build()
            .unwrap(),
        // Above the wall, looking down.
        b().resolution(1, 2)
            .mounting_height(60.0)
            .tilt(0.6)
            .build()
            .unwrap(),
    ]
}

#[test]
fn the_block_render_equals_the_column_by_column_reference() {
    let scenes = [
        Scene::vsam(),
        Scene::new(0.0, 10.0, [1, 2, 3, 4]).unwrap(),
        Scene::new(40.0, 40.0, [9, 0, 255, 30]).unwrap(),
    ];
    let mut renders = 0;
    let cams = cameras();
    // The two layouts of the table hold the same slopes.
    for i in 0..cams[0].width * cams[0].height {
        let (u, v) = (i % cams[0].width, i / cams[0].width);
        assert_eq!(slope_at(&cams[0], u, v), slope_at(&cams[1], u, v));
        assert_eq!(cams[0].slope[i], cams[1].slope[u * cams[0].height + v]);
    }
    for (c, cam) in cams.iter().enumerate() {
        assert!(cam.monotone || c == 1, "camera {c}'s slopes do not fall");
        for arena in &arenas() {
            // Every pose with the paper's camera, every 5th with the others.
            let step = if c == 0 { 1 } else { 5 };
            for (p, pose) in poses(arena).iter().enumerate().step_by(step) {
                let scene = &scenes[p % scenes.len()];
                let fast = cam.render(arena, pose, scene).unwrap();
                assert_eq!(
                    fast,
                    reference_render(cam, arena, pose, scene),
                    "camera {c}, pose {pose:?}"
                );
                renders += 1;
            }
        }
    }
    assert!(renders > 7000, "{renders}");
}
