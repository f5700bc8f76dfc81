//! The large workloads of the comparison: MNIST-shaped data on a 30 x 30 map, and the
//! nearest-unit search (`Som::quantize_all`) of many samples.

use crate::files::{Meta, read_f32, write_f32, write_u32};
use som_core::{Dataset, Gaussian, Lattice, Som};
use std::path::Path;
use std::time::Instant;

/// The large workload: 60,000 MNIST-shaped images (`somrl_benches::digits`) on a 30 x 30 map,
/// its neighbourhood as wide against the map as the small workload's (sigma 3 on 20 x 20).
pub const LARGE: Meta = Meta {
    samples: 60_000,
    dim: somrl_benches::digits::DIM,
    rows: 30,
    cols: 30,
    sigma: 4.5,
};

/// The nearest-unit search of 100-d data: 100,000 samples of the small workload's generator
/// (its first 10,000 are the small workload's data) against its 20 x 20 map.
pub const NN100: Meta = Meta {
    samples: 100_000,
    dim: 100,
    rows: 20,
    cols: 20,
    sigma: 3.0,
};

/// Samples the PCA initialization of the large map looks at: the exact PCA forms the
/// covariance in O(n dim^2), 18 G multiply-adds for all 60,000 images, against 0.6 G for these
/// (about 200 of each class; 4.7 s with the eigenvectors, against 20 s for 10,000 samples, on
/// the loaded 2-core VM).
const PCA_SAMPLES: usize = 2_000;

/// Batch epochs that train the codebooks the nearest-unit search quantizes against (a trained
/// map is what a quantizer uses; the winners of a map on the PCA plane are not typical): the
/// small workload's 10, and 3 for the large map (an epoch takes seconds there).
const TRAIN_EPOCHS: u64 = 10;
const TRAIN_EPOCHS_LARGE: u64 = 3;

/// A map of `meta`'s shape with the given weights and MiniSom's Gaussian over `steps` steps.
pub fn map(meta: &Meta, weights: &[f32], steps: u64) -> Som<f32> {
    Som::<f32>::with_weights(
        Lattice::rectangular(meta.rows, meta.cols).expect("valid"),
        meta.dim,
        Gaussian::minisom(meta.sigma, 0.5, steps)
            .expect("valid")
            .into(),
        weights,
    )
    .expect("weights of the map's shape")
}

/// The PCA-initialized map of `meta`'s shape for `data`, its neighbourhood over `steps` steps.
pub fn pca_map(meta: &Meta, data: &Dataset<'_, f32>, steps: u64) -> Som<f32> {
    let mut som = map(meta, &vec![0.0; meta.units() * meta.dim], steps);
    som.init_pca(data).expect("PCA");
    som
}

/// Trains a copy of `som` for `epochs` batch epochs and returns its weights.
fn trained(som: &Som<f32>, meta: &Meta, data: &Dataset<'_, f32>, epochs: u64) -> Vec<f32> {
    let mut som = map(meta, &som.weights_flat(), epochs);
    som.train_batch(data, epochs).expect("training");
    som.weights_flat().into_owned()
}

/// `compare_somrl write-large OUT`: writes OUT/large (the MNIST-shaped data, the PCA weights of
/// the 30 x 30 map as `weights.f32`, the map after batch training as `trained.f32`) and
/// OUT/nn100 (100,000 samples of 100-d data and the trained 20 x 20 map); each with its
/// meta.json. Prints what each part took on stderr.
pub fn write_large(out: &Path) {
    let clock = Instant::now();
    let lap = |what: &str| {
        eprintln!(
            "  write-large: {what} at {:.1} s",
            clock.elapsed().as_secs_f64()
        )
    };
    let dir = out.join("large");
    std::fs::create_dir_all(&dir).expect("create the data directory");
    let (flat, _classes) = somrl_benches::digits::mnist_like(LARGE.samples, 42);
    lap("images drawn");
    let data = Dataset::new(&flat, LARGE.dim).expect("valid data");
    let som = pca_map(
        &LARGE,
        &data.slice(0..PCA_SAMPLES).expect("enough samples"),
        1,
    );
    lap("PCA");
    write_f32(&dir.join("data.f32"), &flat);
    write_f32(&dir.join("weights.f32"), &som.weights_flat());
    write_f32(
        &dir.join("trained.f32"),
        &trained(&som, &LARGE, &data, TRAIN_EPOCHS_LARGE),
    );
    lap("trained and written");
    LARGE.write(
        &dir,
        &format!(", \"pca_samples\": {PCA_SAMPLES}, \"trained_epochs\": {TRAIN_EPOCHS_LARGE}"),
    );
    drop(flat);

    let dir = out.join("nn100");
    std::fs::create_dir_all(&dir).expect("create the data directory");
    let flat = somrl_benches::som_data(NN100.samples, NN100.dim, 42);
    let data = Dataset::new(&flat, NN100.dim).expect("valid data");
    let small = data.slice(0..10_000).expect("enough samples");
    let som = pca_map(&NN100, &small, 1);
    write_f32(&dir.join("data.f32"), &flat);
    write_f32(
        &dir.join("trained.f32"),
        &trained(&som, &NN100, &small, TRAIN_EPOCHS),
    );
    NN100.write(&dir, &format!(", \"trained_epochs\": {TRAIN_EPOCHS}"));
    lap("nn100 written");
}

/// `compare_somrl quantize DIR THREADS REPS`: `Som::quantize_all` of DIR's data against its
/// trained map in a pool of THREADS threads, REPS times; prints the times and writes the
/// winners to DIR/winners_somrl_tTHREADS.u32.
pub fn quantize(dir: &Path, threads: usize, reps: u64) {
    let meta = Meta::read(dir);
    let flat = read_f32(&dir.join("data.f32"));
    let data = Dataset::new(&flat, meta.dim).expect("valid data");
    let som = map(&meta, &read_f32(&dir.join("trained.f32")), 1);
    let pool = crate::rayon_pool(threads);
    let mut winners = Vec::new();
    let runs: Vec<f64> = (0..reps)
        .map(|_| {
            let t = Instant::now();
            winners = pool.install(|| som.quantize_all(&data)).expect("quantize");
            t.elapsed().as_secs_f64()
        })
        .collect();
    let as_u32: Vec<u32> = winners
        .iter()
        .map(|&u| u32::try_from(u).expect("a unit index"))
        .collect();
    write_u32(&dir.join(format!("winners_somrl_t{threads}.u32")), &as_u32);
    crate::print("median_s", &runs);
}

/// The process's peak resident memory in bytes (VmHWM in /proc/self/status), where Linux gives
/// it.
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}
