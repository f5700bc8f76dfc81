//! som-core on the reference workload: a 20 x 20 map, 100-dimensional f32 data, 10,000 samples.
//!
//! `cargo bench -p somrl-benches --bench som` (the `floor_160kb` group: the memory floors of a step)

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use som_core::{Dataset, Gaussian, Lattice, MaskedDataset, Som};
use std::hint::black_box;

const ROWS: usize = 20;
const COLS: usize = 20;
const DIM: usize = 100;
const N: usize = 10_000;

fn map(data: &Dataset<'_, f32>) -> Som<f32> {
    let mut som = Som::<f32>::new(
        Lattice::rectangular(ROWS, COLS).unwrap(),
        DIM,
        Gaussian::minisom(3.0, 0.5, 10_000).unwrap().into(),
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
    // The same step on samples with 10% of their components missing (at random, the same
    // mask for a sample every time): the masked winner search and update.
    let mut rng = <rand::rngs::StdRng as rand::SeedableRng>::seed_from_u64(7);
    let present: Vec<bool> = (0..N * DIM)
        .map(|_| rand::RngExt::random::<f64>(&mut rng) >= 0.1)
        .collect();
    let masked = MaskedDataset::new(&flat, &present, DIM, 0.5).unwrap();
    g.bench_function("online_step_masked_10pct_missing", |b| {
        let mut s = som.clone();
        let mut t = 0u64;
        b.iter(|| {
            t += 1;
            let x = masked.sample(t as usize % N);
            black_box(s.step_masked(&x, t % 10_000).unwrap())
        })
    });
    // Online training, where each update is fused with the next sample's winner search: the
    // time of 1,000 ordered steps from the PCA-initialized map (divide by 1,000 for a step).
    g.throughput(Throughput::Elements(1000));
    g.bench_function("online_train_ordered_1000_steps", |b| {
        b.iter_batched_ref(
            || som.clone(),
            |s| s.train_ordered(&data, 1000).unwrap(),
            BatchSize::LargeInput,
        )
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

/// The machine's floors for one online step's memory traffic, on a buffer the size of the
/// codebook (400 x 100 f32, 160 KB): one read pass (the winner search reads every weight once)
/// and one read-modify-write pass (the update), with the same instruction set the kernels use.
/// Bare loops with no distances, so a step cannot be faster than the two together.
fn floors(c: &mut Criterion) {
    #[cfg(target_arch = "x86_64")]
    {
        if !std::arch::is_x86_feature_detected!("avx512f") {
            return;
        }
        let mut g = c.benchmark_group("floor_160kb");
        // 64-byte aligned storage, 16 spare floats so that a 16-byte offset stays in bounds.
        let mut buf = vec![floor::Line([0.5; 16]); 40_000 / 16 + 1];
        let x = [0.25f32; 112];
        for offset in [0usize, 4] {
            let name = if offset == 0 {
                "aligned"
            } else {
                "offset_16_bytes"
            };
            g.bench_function(format!("read_pass_{name}"), |b| {
                // SAFETY: AVX-512F was detected above.
                b.iter(|| unsafe { floor::read_pass(black_box(&buf), offset) })
            });
            let mut h = 1e-3f32;
            g.bench_function(format!("read_modify_write_pass_{name}"), |b| {
                b.iter(|| {
                    // Alternate the sign so the weights oscillate instead of converging.
                    h = -h;
                    // SAFETY: AVX-512F was detected above.
                    unsafe { floor::rmw_pass(black_box(&mut buf), offset, &x, h) }
                })
            });
        }
        g.finish();
    }
}

#[cfg(target_arch = "x86_64")]
mod floor {
    use std::arch::x86_64::*;

    #[derive(Clone, Copy)]
    #[repr(C, align(64))]
    pub struct Line(pub [f32; 16]);

    /// The sum of 40,000 floats from `offset` floats into `buf`, eight accumulators.
    #[target_feature(enable = "avx512f")]
    pub fn read_pass(buf: &[Line], offset: usize) -> f32 {
        let p = buf.as_ptr().cast::<f32>();
        let mut acc = [_mm512_setzero_ps(); 8];
        let mut i = 0;
        while i + 128 <= 40_000 {
            for (k, a) in acc.iter_mut().enumerate() {
                // SAFETY: offset + i + 16 k + 16 <= 4 + 40,000 floats, within buf.
                *a = _mm512_add_ps(*a, unsafe { _mm512_loadu_ps(p.add(offset + i + 16 * k)) });
            }
            i += 128;
        }
        let s = acc
            .iter()
            .fold(_mm512_setzero_ps(), |s, a| _mm512_add_ps(s, *a));
        _mm512_reduce_add_ps(s)
    }

    /// w += h (x - w) over 40,000 floats from `offset` floats into `buf`.
    #[target_feature(enable = "avx512f")]
    pub fn rmw_pass(buf: &mut [Line], offset: usize, x: &[f32; 112], h: f32) {
        let p = buf.as_mut_ptr().cast::<f32>();
        let hv = _mm512_set1_ps(h);
        let mut i = 0;
        while i + 16 <= 40_000 {
            // SAFETY: as in read_pass; x holds 112 floats and i % 96 + 16 <= 112.
            unsafe {
                let w = _mm512_loadu_ps(p.add(offset + i));
                let d = _mm512_sub_ps(_mm512_loadu_ps(x.as_ptr().add(i % 96)), w);
                _mm512_storeu_ps(p.add(offset + i), _mm512_add_ps(w, _mm512_mul_ps(hv, d)));
            }
            i += 16;
        }
    }
}

criterion_group!(som_benches, benches, floors);
criterion_main!(som_benches);
