//! The data sets and maps the example trains. Every sample is a function of (seed, index) only,
//! so each rank makes just its own part, and rank 0 can remake the whole for `--check`.

use rand::{RngExt, SeedableRng, rngs::StdRng};
use som_core::{Gaussian, Lattice, Som};
use somrl_traits::{Constant, LinearDecay};
use std::sync::OnceLock;

const SEED: u64 = 2026;

/// The map the example trains: a Gaussian neighbourhood whose radius decays linearly.
pub type Map = Som<f32, Gaussian<Constant, LinearDecay>>;

/// What to train on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Workload {
    /// Eight Gaussian-ish clusters in 16 dimensions on a 10 x 10 hexagonal map.
    Clusters,
    /// MNIST-shaped: 28 x 28 = 784 values in [0, 1], mostly zeros, ten smooth stroke
    /// prototypes deformed per sample, on a 30 x 30 rectangular map.
    Mnist,
}

impl Workload {
    /// The workload named `name` (`clusters` or `mnist`).
    pub fn parse(name: &str) -> Result<Self, String> {
        match name {
            "clusters" => Ok(Self::Clusters),
            "mnist" => Ok(Self::Mnist),
            other => Err(format!(
                "unknown workload {other:?}: clusters (the default) or mnist"
            )),
        }
    }

    /// The dimension of a sample.
    pub fn dim(self) -> usize {
        match self {
            Self::Clusters => 16,
            Self::Mnist => SIDE * SIDE,
        }
    }

    /// The number of samples when `--samples` is not given.
    pub fn default_samples(self) -> u64 {
        match self {
            Self::Clusters => 40_000,
            Self::Mnist => 60_000,
        }
    }

    /// The lattice's shape, rows x cols, and whether it is hexagonal.
    pub fn lattice(self) -> (usize, usize, bool) {
        match self {
            Self::Clusters => (10, 10, true),
            Self::Mnist => (30, 30, false),
        }
    }

    /// The map, with the neighbourhood radius shrinking over `epochs` epochs (from 3 to 0.5 on
    /// the 10 x 10 map, from 10 to 1 on the 30 x 30 one).
    pub fn map(self, epochs: u64) -> Result<Map, som_core::Error> {
        let (rows, cols, hexagonal) = self.lattice();
        let (from, to) = match self {
            Self::Clusters => (3.0, 0.5),
            Self::Mnist => (10.0, 1.0),
        };
        let g = Gaussian::new(Constant::new(1.0)?, LinearDecay::new(from, to, epochs)?);
        let lattice = if hexagonal {
            Lattice::hexagonal(rows, cols)?
        } else {
            Lattice::rectangular(rows, cols)?
        };
        Som::new(lattice, self.dim(), g)
    }

    /// Sample `i` of the global data set, written into `out` (`dim()` values).
    pub fn sample(self, i: u64, out: &mut [f32]) {
        match self {
            Self::Clusters => cluster_sample(i, out),
            Self::Mnist => mnist_sample(i, out),
        }
    }

    /// Samples `from..to` of the global data set, row by row.
    pub fn part(self, from: u64, to: u64) -> Vec<f32> {
        let dim = self.dim();
        let mut flat = vec![0.0; (to - from) as usize * dim];
        for (i, row) in (from..to).zip(flat.chunks_exact_mut(dim)) {
            self.sample(i, row);
        }
        flat
    }
}

/// One of eight Gaussian-ish clusters in 16 dimensions.
fn cluster_sample(i: u64, out: &mut [f32]) {
    const CLUSTERS: u64 = 8;
    let mut centre = StdRng::seed_from_u64(SEED ^ (i % CLUSTERS));
    let mut noise = StdRng::seed_from_u64(SEED.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i);
    for v in out.iter_mut() {
        let c = centre.random_range(-5.0f32..5.0);
        let e: f32 = (0..4).map(|_| noise.random_range(-0.5f32..0.5)).sum();
        *v = c + e;
    }
}

/// The side of an MNIST-shaped image.
const SIDE: usize = 28;
/// Values below this after deformation are set to zero, as MNIST's background is.
const BACKGROUND: f32 = 0.1;

/// Ten prototype images, 28 x 28 in [0, 1]: each a smooth pen stroke along a Catmull-Rom
/// curve through six random points of the central 16 x 16 pixels.
fn prototypes() -> &'static [[f32; SIDE * SIDE]; 10] {
    static PROTOTYPES: OnceLock<[[f32; SIDE * SIDE]; 10]> = OnceLock::new();
    PROTOTYPES.get_or_init(|| {
        let mut all = [[0.0f32; SIDE * SIDE]; 10];
        for (class, image) in all.iter_mut().enumerate() {
            let mut rng = StdRng::seed_from_u64(SEED ^ 0x5eed_d161 ^ class as u64);
            let points: Vec<(f32, f32)> = (0..6)
                .map(|_| (rng.random_range(6.0..22.0), rng.random_range(6.0..22.0)))
                .collect();
            // A pen of radius ~1.3 px stamped along the curve; the brightest stamp wins.
            let sigma2 = 2.0 * 1.3f32 * 1.3;
            for seg in 0..points.len() - 1 {
                let p = |k: isize| points[(seg as isize + k).clamp(0, 5) as usize];
                let (p0, p1, p2, p3) = (p(-1), p(0), p(1), p(2));
                for step in 0..40 {
                    let t = step as f32 / 40.0;
                    let cr = |a: f32, b: f32, c: f32, d: f32| {
                        0.5 * (2.0 * b
                            + (c - a) * t
                            + (2.0 * a - 5.0 * b + 4.0 * c - d) * t * t
                            + (3.0 * b - a - 3.0 * c + d) * t * t * t)
                    };
                    let (cx, cy) = (cr(p0.0, p1.0, p2.0, p3.0), cr(p0.1, p1.1, p2.1, p3.1));
                    for (px, v) in image.iter_mut().enumerate() {
                        let (x, y) = ((px % SIDE) as f32, (px / SIDE) as f32);
                        let d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
                        *v = v.max((-d2 / sigma2).exp());
                    }
                }
            }
        }
        all
    })
}

/// The prototype `image` at (x, y), bilinearly interpolated, zero outside.
fn bilinear(image: &[f32; SIDE * SIDE], x: f32, y: f32) -> f32 {
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let at = |xi: f32, yi: f32| {
        if xi < 0.0 || yi < 0.0 || xi >= SIDE as f32 || yi >= SIDE as f32 {
            0.0
        } else {
            image[yi as usize * SIDE + xi as usize]
        }
    };
    (1.0 - fy) * ((1.0 - fx) * at(x0, y0) + fx * at(x0 + 1.0, y0))
        + fy * ((1.0 - fx) * at(x0, y0 + 1.0) + fx * at(x0 + 1.0, y0 + 1.0))
}

/// A deformed prototype: a random class, a random affine map about the centre (rotation up to
/// 0.3 rad, scale 0.85-1.15, shear up to 0.2, shift up to 2 px), a smooth sinusoidal warp of up
/// to 1 px, a stroke-thickness exponent 0.6-1.4, a gain 0.8-1, 10% multiplicative noise on the
/// stroke, and the faint background set to zero.
fn mnist_sample(i: u64, out: &mut [f32]) {
    let mut rng = StdRng::seed_from_u64(SEED.wrapping_mul(0xd1b5_4a32_d192_ed03) ^ i);
    let image = &prototypes()[rng.random_range(0..10usize)];
    let angle: f32 = rng.random_range(-0.3..0.3);
    let scale: f32 = rng.random_range(0.85..1.15);
    let shear: f32 = rng.random_range(-0.2..0.2);
    let (tx, ty): (f32, f32) = (rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
    let (ax, ay): (f32, f32) = (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    let (phx, phy): (f32, f32) = (
        rng.random_range(0.0..std::f32::consts::TAU),
        rng.random_range(0.0..std::f32::consts::TAU),
    );
    let thickness: f32 = rng.random_range(0.6..1.4);
    let gain: f32 = rng.random_range(0.8..1.0);
    let (sin, cos) = angle.sin_cos();
    let c = (SIDE as f32 - 1.0) / 2.0;
    let wave = std::f32::consts::TAU / SIDE as f32;
    for (px, v) in out.iter_mut().enumerate() {
        let (u, w) = ((px % SIDE) as f32 - c - tx, (px / SIDE) as f32 - c - ty);
        // The inverse map: where in the prototype this pixel comes from.
        let x = (cos * u + sin * w) / scale + shear * w + ax * (wave * w + phx).sin();
        let y = (-sin * u + cos * w) / scale + ay * (wave * u + phy).sin();
        let p = bilinear(image, x + c, y + c);
        *v = if p < BACKGROUND {
            0.0
        } else {
            let noise = 1.0 + rng.random_range(-0.1f32..0.1);
            (gain * p.powf(thickness) * noise).clamp(0.0, 1.0)
        };
        if *v < BACKGROUND {
            *v = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The MNIST-shaped data is in [0, 1], mostly zeros (MNIST itself: about 81%), varied, and
    /// a function of the index only.
    #[test]
    fn mnist_shaped() {
        let w = Workload::Mnist;
        let flat = w.part(0, 500);
        assert!(flat.iter().all(|v| (0.0..=1.0).contains(v)));
        let zeros = flat.iter().filter(|v| **v == 0.0).count() as f64 / flat.len() as f64;
        assert!((0.6..0.95).contains(&zeros), "zero fraction {zeros}");
        assert!(flat.iter().any(|v| *v > 0.9));
        let rows: Vec<&[f32]> = flat.chunks_exact(784).collect();
        assert!(rows.windows(2).all(|p| p[0] != p[1]));
        // The same sample from a part that starts elsewhere.
        assert_eq!(&w.part(123, 124)[..], rows[123]);
    }
}
