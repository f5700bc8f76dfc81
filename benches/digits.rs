//! MNIST-shaped synthetic data: images of pen strokes, not uniform noise, so that a large SOM
//! workload has the structure of the data users train on (classes, mostly blank pixels,
//! correlated neighbouring pixels).
//!
//! Each image is one of ten class prototypes: polylines and arcs in the unit square shaped
//! roughly like the digits 0 to 9, inside the central 20 x 20 pixels of a 28 x 28 grid as
//! MNIST's digits are. Each sample deforms its prototype: a random affine map (rotation within
//! +-0.25 rad, scale 0.85 to 1.10 along each axis, slant -0.3 to 0.3, shift within +-2 pixels),
//! then a smooth elastic displacement (one sine wave along each axis, amplitude up to 0.7
//! pixels). It draws the strokes with a pen of half-width 0.7 to 1.5 pixels and a one-pixel
//! linear edge, at a pressure 0.8 to 1, adds uniform noise of +-0.08 to the inked pixels and
//! sets about one blank pixel in a thousand to a faint speck (up to 0.3), all clamped to
//! [0, 1]. About four pixels in five stay exactly 0 (MNIST: 81%). Every sample draws from its
//! own generator seeded from the seed and its index, so the data are the same for any number
//! of threads.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// The side of an image in pixels.
pub const SIDE: usize = 28;
/// The number of pixels of an image (the data's dimension).
pub const DIM: usize = SIDE * SIDE;
/// The number of classes.
pub const CLASSES: usize = 10;

type Point = [f32; 2];

/// `n` images and their classes (0 to 9, drawn uniformly), from `seed`.
pub fn mnist_like(n: usize, seed: u64) -> (Vec<f32>, Vec<u8>) {
    let prototypes: Vec<Vec<Vec<Point>>> = (0..CLASSES).map(prototype).collect();
    let mut pixels = vec![0.0f32; n * DIM];
    let mut classes = vec![0u8; n];
    pixels
        .par_chunks_mut(DIM)
        .zip(classes.par_iter_mut())
        .enumerate()
        .for_each(|(i, (image, class))| {
            let mut rng =
                StdRng::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let c = rng.random_range(0..CLASSES);
            *class = c as u8;
            draw(&prototypes[c], &mut rng, image);
        });
    (pixels, classes)
}

/// Points of an arc of the ellipse with centre `c` and radii `r` from angle `a0` to `a1`
/// (degrees, y pointing down, so -90 is the top).
fn arc(c: Point, r: Point, a0: f32, a1: f32) -> Vec<Point> {
    let steps = (((a1 - a0).abs() / 15.0).ceil() as usize).max(2);
    (0..=steps)
        .map(|k| {
            let a = (a0 + (a1 - a0) * k as f32 / steps as f32).to_radians();
            [c[0] + r[0] * a.cos(), c[1] + r[1] * a.sin()]
        })
        .collect()
}

/// The strokes (polylines in the unit square, y down) of class `c`.
fn prototype(c: usize) -> Vec<Vec<Point>> {
    match c {
        0 => vec![arc([0.5, 0.5], [0.2, 0.3], 0.0, 360.0)],
        1 => vec![vec![[0.42, 0.28], [0.52, 0.19], [0.52, 0.81]]],
        2 => {
            let mut s = arc([0.5, 0.36], [0.18, 0.16], 190.0, 380.0);
            s.extend([[0.3, 0.8], [0.72, 0.8]]);
            vec![s]
        }
        3 => vec![
            arc([0.48, 0.34], [0.17, 0.15], 200.0, 450.0),
            arc([0.48, 0.65], [0.19, 0.16], -90.0, 160.0),
        ],
        4 => vec![vec![[0.62, 0.82], [0.62, 0.18], [0.28, 0.62], [0.76, 0.62]]],
        5 => {
            let mut s = vec![[0.7, 0.2], [0.36, 0.2], [0.34, 0.5]];
            s.extend(arc([0.5, 0.63], [0.18, 0.17], -140.0, 150.0));
            vec![s]
        }
        6 => vec![
            vec![[0.64, 0.18], [0.46, 0.3], [0.36, 0.48], [0.34, 0.64]],
            arc([0.5, 0.65], [0.16, 0.15], 0.0, 360.0),
        ],
        7 => vec![vec![[0.3, 0.2], [0.72, 0.2], [0.45, 0.82]]],
        8 => vec![
            arc([0.5, 0.34], [0.14, 0.14], 0.0, 360.0),
            arc([0.5, 0.65], [0.17, 0.16], 0.0, 360.0),
        ],
        _ => vec![
            arc([0.5, 0.36], [0.16, 0.15], 0.0, 360.0),
            vec![[0.66, 0.37], [0.62, 0.82]],
        ],
    }
}

/// Draws a deformed copy of `strokes` into the blank `image`.
fn draw(strokes: &[Vec<Point>], rng: &mut StdRng, image: &mut [f32]) {
    let side = SIDE as f32;
    let angle: f32 = rng.random_range(-0.25..0.25);
    let (sx, sy): (f32, f32) = (rng.random_range(0.85..1.1), rng.random_range(0.85..1.1));
    let slant: f32 = rng.random_range(-0.3..0.3);
    let shift: Point = [
        rng.random_range(-2.0..2.0) / side,
        rng.random_range(-2.0..2.0) / side,
    ];
    // A smooth displacement field: a sine wave along each axis, in unit-square coordinates.
    let wave: [f32; 6] = [
        rng.random_range(-0.7..0.7) / side,
        rng.random_range(1.0..3.0),
        rng.random_range(0.0..std::f32::consts::TAU),
        rng.random_range(-0.7..0.7) / side,
        rng.random_range(1.0..3.0),
        rng.random_range(0.0..std::f32::consts::TAU),
    ];
    let (sin, cos) = angle.sin_cos();
    let place = |p: Point| -> Point {
        let (x, y) = ((p[0] - 0.5) * sx, (p[1] - 0.5) * sy);
        let x = x - slant * y;
        let (x, y) = (cos * x - sin * y, sin * x + cos * y);
        let (x, y) = (x + 0.5 + shift[0], y + 0.5 + shift[1]);
        let dx = wave[0] * (std::f32::consts::PI * wave[1] * y + wave[2]).sin();
        let dy = wave[3] * (std::f32::consts::PI * wave[4] * x + wave[5]).sin();
        [(x + dx) * side, (y + dy) * side]
    };
    let half_width: f32 = rng.random_range(0.7..1.5);
    let pressure: f32 = rng.random_range(0.8..1.0);
    // The distance of each pixel's centre to the nearest stroke, over the pixels near a segment.
    let mut dist = [f32::INFINITY; DIM];
    let reach = half_width + 1.0;
    for stroke in strokes {
        let pts: Vec<Point> = stroke.iter().map(|&p| place(p)).collect();
        for seg in pts.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let lo = |u: f32, v: f32| ((u.min(v) - reach).floor().max(0.0)) as usize;
            let hi = |u: f32, v: f32| ((u.max(v) + reach).ceil().clamp(0.0, side)) as usize;
            for row in lo(a[1], b[1])..hi(a[1], b[1]) {
                for col in lo(a[0], b[0])..hi(a[0], b[0]) {
                    let p = [col as f32 + 0.5, row as f32 + 0.5];
                    let d = segment_distance(p, a, b);
                    let cell = &mut dist[row * SIDE + col];
                    *cell = cell.min(d);
                }
            }
        }
    }
    for (v, d) in image.iter_mut().zip(dist) {
        let ink = (half_width + 0.5 - d).clamp(0.0, 1.0);
        *v = if ink > 0.0 {
            (ink * pressure + rng.random_range(-0.08..0.08)).clamp(0.0, 1.0)
        } else if rng.random_range(0..1000) == 0 {
            rng.random_range(0.0..0.3)
        } else {
            0.0
        };
    }
}

/// The distance of `p` to the segment from `a` to `b`.
fn segment_distance(p: Point, a: Point, b: Point) -> f32 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (ap[0] - t * ab[0], ap[1] - t * ab[1]);
    (dx * dx + dy * dy).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn images_are_sparse_strokes_in_the_unit_interval_and_reproducible() {
        let (a, classes) = mnist_like(500, 7);
        assert_eq!(a.len(), 500 * DIM);
        assert!(a.iter().all(|v| (0.0..=1.0).contains(v)));
        let zero = a.iter().filter(|&&v| v == 0.0).count() as f64 / a.len() as f64;
        assert!((0.7..0.92).contains(&zero), "share of blank pixels {zero}");
        // Every class drawn, and every image has ink (a stroke inside the grid).
        assert!((0..CLASSES as u8).all(|c| classes.contains(&c)));
        assert!(
            a.chunks(DIM)
                .all(|img| img.iter().filter(|&&v| v > 0.5).count() > 20)
        );
        let (b, _) = mnist_like(500, 7);
        assert_eq!(a, b);
        let (c, _) = mnist_like(500, 8);
        assert_ne!(a, c);
    }

    #[test]
    fn classes_differ_more_than_samples_of_one_class() {
        // The mean image of each class is closer to its own samples than to another class's.
        let (a, classes) = mnist_like(2000, 3);
        let mut means = vec![[0.0f64; DIM]; CLASSES];
        let mut counts = [0usize; CLASSES];
        for (img, &c) in a.chunks(DIM).zip(&classes) {
            counts[c as usize] += 1;
            for (m, &v) in means[c as usize].iter_mut().zip(img) {
                *m += f64::from(v);
            }
        }
        for (m, &n) in means.iter_mut().zip(&counts) {
            m.iter_mut().for_each(|v| *v /= n as f64);
        }
        let d2 = |img: &[f32], m: &[f64; DIM]| -> f64 {
            img.iter()
                .zip(m)
                .map(|(&v, &u)| (f64::from(v) - u).powi(2))
                .sum()
        };
        let nearest_is_own = a
            .chunks(DIM)
            .zip(&classes)
            .filter(|&(img, &c)| {
                (0..CLASSES).min_by(|&i, &j| d2(img, &means[i]).total_cmp(&d2(img, &means[j])))
                    == Some(c as usize)
            })
            .count();
        assert!(
            nearest_is_own as f64 > 0.6 * 2000.0,
            "{nearest_is_own} of 2000"
        );
    }
}
