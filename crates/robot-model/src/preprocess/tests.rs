//! The cells and the blur against the ones they replaced (issue 22), bit for bit: each image
//! row counted cell by cell, and the blur's square visited whole.

use super::*;
use crate::camera::tests::{arenas, cameras, poses};
use crate::{Camera, Pose, Scene};
use rand::{RngExt, SeedableRng};

/// The cells before issue 22, kept as they were.
fn reference_cells(pre: &Preprocessor, img: &GrayImage) -> Vec<u8> {
    let (w, h, c, r) = (pre.width, pre.height, pre.cols, pre.rows);
    let mut black = vec![0usize; c * r];
    let bounds: Vec<(usize, usize)> = (0..c).map(|i| (i * w / c, (i + 1) * w / c)).collect();
    for (y, row) in img.pixels().chunks_exact(w).enumerate() {
        let cy = y * r / h;
        let counts = &mut black[cy * c..(cy + 1) * c];
        for (count, (x0, x1)) in counts.iter_mut().zip(&bounds) {
            *count += row[*x0..*x1]
                .iter()
                .filter(|p| **p <= pre.black_level)
                .count();
        }
    }
    let span = |i: usize, n: usize, cells: usize| (i + 1) * n / cells - i * n / cells;
    black
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let total = span(i % c, w, c) * span(i / c, h, r);
            u8::from(*b as f64 >= pre.threshold * total as f64)
        })
        .collect()
}

/// The blur before issue 22, kept as it was.
fn reference_blur(pre: &Preprocessor, cells: &[u8]) -> Vec<f32> {
    let (c, r) = (pre.cols as i64, pre.rows as i64);
    let reach = (pre.blur.len() as i64 - 1).min(c.max(r) - 1);
    let mut out = vec![0.0f32; cells.len()];
    for (i, v) in cells.iter().enumerate() {
        if *v == 0 {
            continue;
        }
        let (x0, y0) = (i as i64 % c, i as i64 / c);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (x, y) = (x0 + dx, y0 + dy);
                if x < 0 || y < 0 || x >= c || y >= r {
                    continue;
                }
                let d = match pre.distance {
                    CellDistance::Chebyshev => dx.abs().max(dy.abs()),
                    CellDistance::Manhattan => dx.abs() + dy.abs(),
                };
                let Some(w) = pre.blur.get(d as usize) else {
                    continue;
                };
                let o = &mut out[(y * c + x) as usize];
                *o = match pre.combine {
                    BlurCombine::Max => o.max(*w),
                    BlurCombine::SumCapped => (*o + w).min(1.0),
                };
            }
        }
    }
    out
}

/// Asserts that `pre` gives `img` the reference's cells and features, bit for bit.
fn assert_same(pre: &Preprocessor, img: &GrayImage, what: &str) {
    let cells = pre.cells(img).unwrap();
    assert_eq!(cells, reference_cells(pre, img), "cells, {what}");
    let fast: Vec<u32> = pre
        .features(img)
        .unwrap()
        .iter()
        .map(|v| v.to_bits())
        .collect();
    let reference: Vec<u32> = reference_blur(pre, &cells)
        .iter()
        .map(|v| v.to_bits())
        .collect();
    assert_eq!(fast, reference, "features, {what}");
}

/// Every blur variant on the paper's grid, and thresholds that fall on whole pixel counts.
fn preprocessors(width: usize, height: usize, cols: usize, rows: usize) -> Vec<Preprocessor> {
    let b = || {
        Preprocessor::builder()
            .image(width, height)
            .cells(cols, rows)
    };
    vec![
        b().build().unwrap(),
        b().cell_distance(CellDistance::Manhattan)
            .combine(BlurCombine::SumCapped)
            .threshold(0.5)
            .build()
            .unwrap(),
        b().combine(BlurCombine::SumCapped)
            .blur(vec![0.9, 0.4, 0.3, 0.2, 0.1])
            .threshold(1.0)
            .build()
            .unwrap(),
        // The nearest-cell blur with the 4 neighbours, a weight repeated, one zero.
        b().cell_distance(CellDistance::Manhattan)
            .blur(vec![1.0, 0.5, 0.5, 0.0])
            .build()
            .unwrap(),
        b().blur(vec![])
            .black_level(0)
            .threshold(0.05)
            .build()
            .unwrap(),
    ]
}

#[test]
fn the_column_count_cells_and_the_clipped_blur_equal_the_reference_on_rendered_frames() {
    let cam = Camera::vsam().unwrap();
    let scene = Scene::vsam();
    let pres = preprocessors(160, 120, 12, 9);
    let mut frames = 0;
    for arena in &arenas() {
        for (p, pose) in poses(arena).iter().enumerate() {
            let img = cam.render(arena, pose, &scene).unwrap();
            // The paper's preprocessing on every frame, the variants on every 4th.
            for pre in pres.iter().take(if p % 4 == 0 { pres.len() } else { 1 }) {
                assert_same(pre, &img, &format!("{pose:?}"));
            }
            frames += 1;
        }
    }
    assert!(frames > 10_000, "{frames}");
}

#[test]
fn the_column_count_cells_and_the_clipped_blur_equal_the_reference_on_random_images() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(22);
    // Sizes that divide evenly and not, one cell, one pixel per cell, and a cell row of more
    // rows than a byte counts (the per-column counts are flushed every 255 rows).
    let shapes = [
        (160, 120, 12, 9, 40),
        (17, 5, 4, 3, 40),
        (13, 29, 13, 29, 20),
        (1, 1, 1, 1, 5),
        (3, 1_100, 2, 2, 5),
        // Blocks of 64, 32 and 16 columns counted together, and columns left over.
        (64 + 32 + 16 + 5, 600, 5, 3, 20),
    ];
    for (w, h, c, r, n) in shapes {
        for pre in preprocessors(w, h, c, r) {
            for k in 0..n {
                // From almost no black pixels to almost all.
                let p_black = f64::from(k % 10) / 9.0;
                let pixels = (0..w * h)
                    .map(|_| {
                        if rng.random_bool(p_black) {
                            rng.random_range(0..=64)
                        } else {
                            rng.random_range(65..=255)
                        }
                    })
                    .collect();
                let img = GrayImage::from_pixels(w, h, pixels).unwrap();
                assert_same(&pre, &img, &format!("{w} x {h}, {c} x {r}, image {k}"));
            }
        }
    }
}

#[test]
fn the_nearest_cell_blur_equals_the_direct_one_where_it_is_taken() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(23);
    let (mut nearest, mut direct, mut small) = (0, 0, 0);
    for k in 0..3_000 {
        let (c, r) = (rng.random_range(1..=20), rng.random_range(1..=20));
        let len = rng.random_range(0..=if k % 10 == 0 { 64 } else { 6 });
        let mut blur: Vec<f32> = (0..len).map(|_| rng.random_range(0.0..=1.0f32)).collect();
        match k % 4 {
            // Falling weights (the nearest-cell blur with the maximum), some equal or zero.
            0 | 1 => {
                blur.sort_by(|a, b| b.total_cmp(a));
                if k % 8 == 1 && len > 1 {
                    blur[len / 2] = blur[len - 1];
                    blur[len - 1] = 0.0;
                }
            }
            // A -0 among falling weights: the direct blur.
            2 if len > 0 => {
                blur.sort_by(|a, b| b.total_cmp(a));
                blur[len - 1] = -0.0;
            }
            _ => {}
        }
        let pre = Preprocessor::builder()
            .image(c, r)
            .cells(c, r)
            .blur(blur)
            .cell_distance(if k % 3 == 0 {
                CellDistance::Manhattan
            } else {
                CellDistance::Chebyshev
            })
            .combine(if k % 7 == 0 {
                BlurCombine::SumCapped
            } else {
                BlurCombine::Max
            })
            .build()
            .unwrap();
        let p_set = rng.random_range(0.0..=0.3);
        let cells: Vec<u8> = (0..c * r)
            .map(|_| u8::from(rng.random_bool(p_set)))
            .collect();
        let bits = |v: Vec<f32>| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
        assert_eq!(
            bits(pre.blur(&cells).unwrap()),
            bits(reference_blur(&pre, &cells)),
            "{c} x {r}, {pre:?}, {cells:?}"
        );
        if pre.blur_is_nearest() {
            nearest += 1;
            // One bit a cell up to 128 cells, the chamfer passes beyond.
            small += usize::from(c * r <= 128);
        } else {
            direct += 1;
        }
    }
    assert!(
        nearest > 1_000 && direct > 700 && small > 300 && nearest - small > 300,
        "{nearest} {direct} {small}"
    );
}

#[test]
fn the_features_counted_from_the_runs_equal_those_of_the_rendered_image() {
    // Scenes in which the band alone is black, every run is, and the floor and the band.
    let scenes = [
        Scene::vsam(),
        Scene::new(0.0, 10.0, [1, 2, 3, 4]).unwrap(),
        Scene::new(40.0, 40.0, [9, 0, 255, 30]).unwrap(),
    ];
    let mut frames = 0;
    for (c, cam) in cameras().iter().enumerate() {
        let (w, h) = (cam.width(), cam.height());
        // The paper's grid where it fits, and one that divides neither side evenly.
        let grids = [(w.min(12), h.min(9)), (w.min(7), h.min(5))];
        let pres: Vec<Preprocessor> = grids
            .iter()
            .flat_map(|(cols, rows)| preprocessors(w, h, *cols, *rows))
            .collect();
        let mut img = GrayImage::new(w, h, 0).unwrap();
        for arena in &arenas() {
            let step = if c == 0 { 1 } else { 7 };
            for (p, pose) in poses(arena).iter().enumerate().step_by(step) {
                let scene = &scenes[p % scenes.len()];
                let pre = &pres[p % pres.len()];
                let fused = cam
                    .render_features(arena, pose, scene, pre, &mut img)
                    .unwrap();
                assert_eq!(img, cam.render(arena, pose, scene).unwrap(), "{c} {pose:?}");
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<u32>>();
                assert_eq!(
                    bits(&fused),
                    bits(&pre.features(&img).unwrap()),
                    "camera {c}, {pose:?}, {scene:?}, {pre:?}"
                );
                frames += 1;
            }
        }
    }
    assert!(frames > 4_000, "{frames}");
    // An image or a preprocessing of another size is refused.
    let (cam, arena, pose) = (
        Camera::vsam().unwrap(),
        &arenas()[0],
        Pose::new(45.0, 90.0, 0.0).unwrap(),
    );
    let other = Preprocessor::builder().image(80, 60).build().unwrap();
    let mut img = GrayImage::new(160, 120, 0).unwrap();
    assert!(matches!(
        cam.render_features(arena, &pose, &Scene::vsam(), &other, &mut img),
        Err(Error::ImageSize { .. })
    ));
    let mut small = GrayImage::new(80, 60, 0).unwrap();
    assert!(matches!(
        cam.render_features(
            arena,
            &pose,
            &Scene::vsam(),
            &Preprocessor::vsam(),
            &mut small
        ),
        Err(Error::ImageSize { .. })
    ));
}
