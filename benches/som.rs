//! som-core on the reference workload: a 20 x 20 map, 100-dimensional f32 data, 10,000 samples.
//!
//! `cargo bench -p somrl-benches --bench som`

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use som_core::{Dataset, Gaussian, Lattice, Som};
use std::hint::black_box;

const ROWS: usize = 20;
const COLS: usize = 20;
const DIM: usize = 100;
const N: usize = 10_000;

fn map(data: &Dataset<'_, f32>) -> Som<f32> {
    let mut som = Som::<f32>::new(
        Lattice::rectangular(ROWS, COLS).unwrap(),
        DIM,
        Gaussian::minisom(0.5, 3.0, 10_000).unwrap().into(),
    )
    .unwrap();
    som.init_pca(data).unwrap();
    som
}

fn benches(c: &mut Criterion) {
    let flat = somrl_benches::som_data(N, DIM, 42);
    let data = Dataset::new(&flat, DIM).unwrap();
    let som = map(&data);

    let mut g = c.benchmark_group("som_20x20_d100");
    g.throughput(Throughput::Elements(1));
    g.bench_function("best_matching_unit", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(som.best_matching_unit(data.sample(i)).unwrap())
        })
    });
    g.bench_function("online_step_gaussian_all_units", |b| {
        let mut s = som.clone();
        let mut t = 0u64;
        b.iter(|| {
            t += 1;
            black_box(s.step(data.sample(t as usize % N), t % 10_000).unwrap())
        })
    });
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(20);
    g.bench_function("batch_epoch_10000", |b| {
        b.iter_batched_ref(
            || som.clone(),
            |s| s.batch_epoch(&data, 0).unwrap(),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(som_benches, benches);
criterion_main!(som_benches);
