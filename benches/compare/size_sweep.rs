//! Batch epoch time against map size and dimension, up to the MNIST-shaped workload's 30 x 30
//! map of 784-d data (`compare_somrl size-sweep`): for each side in {10, 20, 30} and dimension
//! in {16, 100, 256, 784}, 10,000 samples of `somrl_benches::som_data`, the map initialized from
//! random samples (a PCA of 784-d data would cost more than the sweep), then with 1 and with 2
//! threads alternating (5 times each): one untimed epoch, then the mean of
//! 2 `train_batch` epochs; the median per point. Printed as JSON rows.

use rand::SeedableRng;
use som_core::{Dataset, Gaussian, Lattice, Som};
use std::time::Instant;

const SAMPLES: usize = 10_000;

/// The rows `{"side", "units", "dim", "threads", "epoch_s"}` as a JSON array.
pub fn run() {
    let pools = [super::rayon_pool(1), super::rayon_pool(2)];
    let mut rows = Vec::new();
    for dim in [16usize, 100, 256, 784] {
        let flat = somrl_benches::som_data(SAMPLES, dim, 7);
        let data = Dataset::new(&flat, dim).expect("valid data");
        for side in [10usize, 20, 30] {
            let mut som = Som::<f32>::new(
                Lattice::rectangular(side, side).expect("valid"),
                dim,
                Gaussian::minisom(3.0, 0.5, 10).expect("valid").into(),
            )
            .expect("valid");
            som.init_random_samples(&data, &mut rand::rngs::StdRng::seed_from_u64(7))
                .expect("samples");
            let mut times = [Vec::new(), Vec::new()];
            for _ in 0..5 {
                for (pool, t) in pools.iter().zip(times.iter_mut()) {
                    let mut s = som.clone();
                    pool.install(|| {
                        s.train_batch(&data, 1).expect("epoch");
                        let start = Instant::now();
                        s.train_batch_from(&data, 1, 2).expect("epochs");
                        t.push(start.elapsed().as_secs_f64() / 2.0);
                    });
                }
            }
            for (threads, t) in [1, 2].into_iter().zip(&times) {
                rows.push(format!(
                    "{{\"side\": {side}, \"units\": {}, \"dim\": {dim}, \"threads\": {threads}, \"epoch_s\": {}}}",
                    side * side,
                    super::median(t)
                ));
            }
        }
    }
    println!("[{}]", rows.join(", "));
}
