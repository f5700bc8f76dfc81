//! The render against the one it replaced (issue 22), bit for bit: one ray cast (segment by
//! segment) and three binary searches per column, then the column's pixels one by one.

use super::*;
use crate::geometry::{Point, Polygon, Vector};
use rand::SeedableRng;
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

/// Headings that put a column's ray along an axis or a diagonal (exactly, within an ulp or a
/// little more), from positions at the walls, in the corners, beside them and in the middle.
fn poses_along_the_axes(cam: &Camera, arena: &Arena, rng: &mut impl rand::Rng) -> Vec<Pose> {
    use rand::RngExt;
    let (w, h) = (arena.width(), arena.height());
    let mut poses = Vec::new();
    for k in -4..4 {
        let axis = f64::from(k) * FRAC_PI_4;
        let u = rng.random_range(0..cam.width);
        let along = axis - cam.azimuth[u];
        for theta in [
            along,
            along.next_up(),
            along.next_down(),
            along + 1e-15,
            along - 1e-12,
            along + 1e-9,
            axis,
        ] {
            let x = [0.0, 1e-9, w / 2.0, w - 1e-9, w, rng.random_range(0.0..w)];
            let y = [0.0, 1e-9, h / 3.0, h - 1e-9, h, rng.random_range(0.0..h)];
            let (i, j) = (rng.random_range(0..x.len()), rng.random_range(0..y.len()));
            poses.push(Pose::new(x[i], y[j], theta).unwrap());
            // The diagonal through a corner, where two walls meet at the same distance.
            poses.push(Pose::new(w / 2.0, w / 2.0, theta).unwrap());
        }
    }
    poses
}

#[test]
fn the_directions_from_the_angle_sum_render_the_library_directions_image() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(22);
    let scenes = [Scene::vsam(), Scene::new(0.0, 10.0, [1, 2, 3, 4]).unwrap()];
    let (mut frames, mut columns, mut library, mut library_wide) = (0, 0, 0, 0);
    for (c, cam) in cameras().iter().enumerate() {
        for arena in &arenas() {
            let mut all = poses_along_the_axes(cam, arena, &mut rng);
            all.extend(
                poses(arena)
                    .into_iter()
                    .step_by(if c == 0 { 3 } else { 17 }),
            );
            for (p, pose) in all.iter().enumerate() {
                let scene = &scenes[p % scenes.len()];
                let reference = reference_render(cam, arena, pose, scene);
                let (fast, n) = rays::tests::with_slack(None, || cam.render(arena, pose, scene));
                assert_eq!(fast.unwrap(), reference, "camera {c}, {pose:?}");
                // A slack 2^28 times wider: bounds as sure, many more columns sent to the
                // library's direction (the path that must give the same image).
                let (wide, n_wide) =
                    rays::tests::with_slack(Some(1.0 / 4096.0), || cam.render(arena, pose, scene));
                assert_eq!(wide.unwrap(), reference, "camera {c}, {pose:?}, wide slack");
                (library, library_wide) = (library + n, library_wide + n_wide);
                frames += 1;
                columns += cam.width;
            }
        }
    }
    eprintln!(
        "{frames} frames, {columns} columns: {library} to the library, {library_wide} with the wide slack"
    );
    // The bounds tell nearly every column; the wide slack sends many to the library.
    assert!(frames > 2_000, "{frames}");
    assert!(library * 100 < columns, "{library} of {columns}");
    assert!(
        library_wide > 10 * library.max(100),
        "{library_wide} {library}"
    );
}

#[test]
fn the_wall_bounds_hold_the_library_directions_distance_and_the_vector_copies_equal_the_portable_body()
 {
    use rand::RngExt;
    let mut rng = rand::rngs::StdRng::seed_from_u64(40);
    let slack = rays::DIRECTION_SLACK;
    let (mut told, mut rays_cast) = (0, 0);
    for arena in &arenas() {
        let range = 2.0 * (arena.width() + arena.height());
        // Origins at the walls, in the corners, beside them, outside; rays at every angle and
        // at those of the corners and the obstacles' vertices, where a piece's end is on the ray.
        let mut origins: Vec<Point> = poses(arena)
            .iter()
            .step_by(25)
            .map(|p| p.position())
            .collect();
        origins.extend(
            (0..40)
                .map(|_| Point::new(rng.random_range(-5.0..95.0), rng.random_range(-5.0..185.0))),
        );
        // On each piece's line beyond its ends and on the piece, where rays run along it.
        for s in arena.segments() {
            let e = s.b - s.a;
            origins.extend([s.a - e * 0.25, s.b + e * 0.5, s.a + e * 0.5, s.a + e * 1e-9]);
        }
        let ends: Vec<Point> = arena.segments().iter().map(|s| s.a).collect();
        for origin in &origins {
            let mut angles: Vec<f64> = ends
                .iter()
                .map(|p| (p.y - origin.y).atan2(p.x - origin.x))
                .collect();
            angles.extend(arena.segments().iter().flat_map(|s| {
                let a = (s.b.y - s.a.y).atan2(s.b.x - s.a.x);
                [a, a + PI, a.next_up(), a - 1e-13]
            }));
            angles.extend((0..24).map(|_| rng.random_range(-PI..PI)));
            let (mut dx, mut dy, mut adx, mut ady) = (vec![], vec![], vec![], vec![]);
            for a in angles {
                let d = direction(a);
                // The library's direction, and one up to the slack from it.
                let off = |rng: &mut rand::rngs::StdRng| match rng.random_range(0..4) {
                    0 => 0.0,
                    1 => slack,
                    2 => -slack,
                    _ => rng.random_range(-slack..slack),
                };
                dx.push(d.x);
                dy.push(d.y);
                adx.push(d.x + off(&mut rng));
                ady.push(d.y + off(&mut rng));
            }
            let n = dx.len();
            let mut exact = vec![0.0; n];
            arena.ray_cast_many(origin, &dx, &dy, range, &mut exact);
            let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
            rays::wall_bounds(arena, origin, &adx, &ady, range, &mut lo, &mut hi);
            // The vector copies (AVX-512 or AVX2 where the CPU has them) and the portable body:
            // the same bits.
            let (mut plo, mut phi) = (vec![0.0; n], vec![0.0; n]);
            rays::tests::portable(|| {
                rays::wall_bounds(arena, origin, &adx, &ady, range, &mut plo, &mut phi)
            });
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
            assert_eq!(bits(&lo), bits(&plo), "{origin:?}");
            assert_eq!(bits(&hi), bits(&phi), "{origin:?}");
            for i in 0..n {
                rays_cast += 1;
                if lo[i].is_nan() {
                    continue;
                }
                told += 1;
                assert!(
                    lo[i] <= exact[i] && exact[i] <= hi[i],
                    "{origin:?} ({}, {}): {} not in [{}, {}]",
                    dx[i],
                    dy[i],
                    exact[i],
                    lo[i],
                    hi[i]
                );
            }
        }
    }
    // Many rays are told (the random ones), not those through a piece's end or along it.
    assert!(told * 4 > rays_cast, "{told} of {rays_cast}");
    assert!(told < rays_cast, "{told} of {rays_cast}");
}
