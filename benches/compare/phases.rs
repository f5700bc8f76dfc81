//! Where a batch epoch's time goes, with 1 and 2 threads (`compare_somrl batch-phases DIR`):
//! the winners and sums ([`som_core::BatchAccumulator::accumulate`]) and the update
//! ([`som_core::Som::apply_batch`]: the neighbourhood sums and the new weights) timed apart,
//! epoch by epoch from the workload's initial map, the two thread counts alternating 7 times (each time
//! one untimed epoch, then 5); medians in ms, printed as one JSON object a thread count.
//!
//! The accumulation is the public `accumulate`, which per call also passes over the data once
//! for its range check and centre and starts a fresh scratch: more than a `train_batch` epoch
//! spends on it (once per training), so the two phases add up to a little more than an epoch.

use super::{Meta, load, median, rayon_pool};
use som_core::{BatchAccumulator, Dataset, FixedPointScale};
use std::time::Instant;

/// Prints `{"threads", "accumulate_ms", "apply_ms", "epoch_ms"}` for 1 and 2 threads.
pub fn run(dir: &std::path::Path) {
    let (meta, flat, w): (Meta, _, _) = load(dir);
    let data = Dataset::new(&flat, meta.dim).expect("valid data");
    let scale = FixedPointScale::from_data(&data);
    let pools = [rayon_pool(1), rayon_pool(2)];
    let mut times = [[Vec::new(), Vec::new()], [Vec::new(), Vec::new()]];
    for _ in 0..7 {
        for (pool, [acc_t, apply_t]) in pools.iter().zip(times.iter_mut()) {
            let mut som = super::map(&meta, &w, 10);
            pool.install(|| {
                for e in 0..6 {
                    let mut acc = BatchAccumulator::new(&som, scale.clone()).expect("shape");
                    let t = Instant::now();
                    acc.accumulate(&som, &data).expect("in range");
                    let mid = Instant::now();
                    som.apply_batch(&acc, e).expect("finite");
                    if e > 0 {
                        acc_t.push((mid - t).as_secs_f64() * 1e3);
                        apply_t.push(mid.elapsed().as_secs_f64() * 1e3);
                    }
                }
            });
        }
    }
    for (threads, [acc_t, apply_t]) in [1, 2].into_iter().zip(&times) {
        let (a, b) = (median(acc_t), median(apply_t));
        println!(
            "{{\"threads\": {threads}, \"accumulate_ms\": {a:.3}, \"apply_ms\": {b:.3}, \"epoch_ms\": {:.3}}}",
            a + b
        );
    }
}
