//! Shared workloads of the criterion benches and the comparison harness, so that both measure
//! the same thing.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The SOM workload of the benchmarks: `n` samples of dimension `dim`, uniform in [0, 1), f32,
/// row by row, from a fixed seed.
pub fn som_data(n: usize, dim: usize, seed: u64) -> Vec<f32> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n * dim).map(|_| rng.random::<f32>()).collect()
}
