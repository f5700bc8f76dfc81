//! Kohonen's batch map on a data set split across MPI ranks, as docs/scaling.md designs it.
//!
//! Every rank holds only its part of the samples. Per epoch each rank accumulates its part
//! (`BatchAccumulator::accumulate`), one `MPI_Allreduce` sums the accumulators of all ranks, and
//! every rank applies the same update, so all ranks hold the same codebook for the next epoch.
//! The sums are 128-bit fixed-point integers; MPI has no 128-bit type, so each travels as four
//! 32-bit limbs in 64-bit words, which MPI's built-in integer sum adds exactly (it cannot
//! overflow below 2^32 ranks); the limbs' totals are then recombined modulo 2^128. Integer sums
//! do not depend on the order MPI adds them in, so the trained map is the same, bit for bit, for
//! any number of ranks, and the same as training on the whole data set in one process, which
//! `--check` verifies on rank 0.
//!
//! ```text
//! mpirun -n 4 examples/mpi_batch/target/release/mpi_batch [--samples N] [--epochs E] [--check]
//! ```

use mpi::collective::SystemOperation;
use mpi::traits::*;
use rand::{RngExt, SeedableRng, rngs::StdRng};
use som_core::{BatchAccumulator, Dataset, FixedPointScale, Gaussian, Lattice, Som};
use somrl_traits::{Constant, LinearDecay};

const DIM: usize = 16;
const CLUSTERS: u64 = 8;
const SEED: u64 = 2026;

/// Sample `i` of the global data set: one of eight Gaussian-ish clusters in 16 dimensions. A
/// function of (seed, i) only, so each rank makes just its own part, and rank 0 can remake the
/// whole for `--check`.
fn sample(i: u64, out: &mut [f32]) {
    let mut centre = StdRng::seed_from_u64(SEED ^ (i % CLUSTERS));
    let mut noise = StdRng::seed_from_u64(SEED.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i);
    for v in out.iter_mut() {
        let c = centre.random_range(-5.0f32..5.0);
        let e: f32 = (0..4).map(|_| noise.random_range(-0.5f32..0.5)).sum();
        *v = c + e;
    }
}

/// Samples `from..to` of the global data set, row by row.
fn part(from: u64, to: u64) -> Vec<f32> {
    let mut flat = vec![0.0; (to - from) as usize * DIM];
    for (i, row) in (from..to).zip(flat.chunks_exact_mut(DIM)) {
        sample(i, row);
    }
    flat
}

/// A map whose neighbourhood radius shrinks from 3 to 0.5 over `epochs` epochs.
fn map(epochs: u64) -> Result<Som<f32, Gaussian<Constant, LinearDecay>>, som_core::Error> {
    let g = Gaussian::new(Constant::new(1.0)?, LinearDecay::new(3.0, 0.5, epochs)?);
    Som::new(Lattice::hexagonal(10, 10)?, DIM, g)
}

/// The largest magnitude of each dimension of `data`.
fn max_abs(data: &Dataset<'_, f32>) -> Vec<f64> {
    let mut m = vec![0.0f64; DIM];
    for x in data.samples() {
        for (m, v) in m.iter_mut().zip(x) {
            *m = m.max(f64::from(v.abs()));
        }
    }
    m
}

/// Each i128 as four 32-bit limbs (least significant first), each in a u64.
fn to_limbs(sums: &[i128]) -> Vec<u64> {
    sums.iter()
        .flat_map(|s| {
            let u = *s as u128;
            [0, 32, 64, 96].map(|k| ((u >> k) as u32) as u64)
        })
        .collect()
}

/// The inverse of [`to_limbs`] for sums of limbs: sum_k limb_k 2^(32 k), modulo 2^128.
fn from_limbs(limbs: &[u64]) -> Vec<i128> {
    limbs
        .chunks_exact(4)
        .map(|l| {
            l.iter()
                .zip([0, 32, 64, 96])
                .fold(0u128, |acc, (v, k)| acc.wrapping_add(u128::from(*v) << k))
                as i128
        })
        .collect()
}

struct Args {
    samples: u64,
    epochs: u64,
    check: bool,
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        samples: 40_000,
        epochs: 10,
        check: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut number = |name: &str| -> Result<u64, String> {
            it.next()
                .and_then(|v| v.parse().ok())
                .ok_or(format!("{name} needs a whole number"))
        };
        match flag.as_str() {
            "--samples" => a.samples = number("--samples")?,
            "--epochs" => a.epochs = number("--epochs")?,
            "--check" => a.check = true,
            "--help" | "-h" => {
                return Err(
                    "usage: mpirun -n P mpi_batch [--samples N] [--epochs E] [--check]".into(),
                );
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    if a.samples == 0 || a.epochs == 0 {
        return Err("--samples and --epochs must be at least 1".into());
    }
    Ok(a)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args()?;
    let universe = mpi::initialize().ok_or("MPI could not be initialized")?;
    let world = universe.world();
    let (rank, size) = (world.rank() as u64, world.size() as u64);
    let root = world.process_at_rank(0);

    // This rank's contiguous share of the samples.
    let (from, to) = (args.samples * rank / size, args.samples * (rank + 1) / size);
    let flat = part(from, to);
    let local = Dataset::new(&flat, DIM)?;

    // The same initial codebook everywhere, whatever the number of ranks: rank 0 draws units
    // from the whole data set (samples are a function of their index) and sends them.
    let mut som = map(args.epochs)?;
    let mut w = vec![0.0f32; som.weights_flat().len()];
    if rank == 0 {
        let mut rng = StdRng::seed_from_u64(SEED);
        for unit in w.chunks_exact_mut(DIM) {
            sample(rng.random_range(0..args.samples), unit);
        }
    }
    root.broadcast_into(&mut w[..]);
    som.set_weights(&w)?;
    let initial = w;

    // One fixed-point grid for all ranks, from the largest magnitude per dimension (max is exact).
    let mut global_max = vec![0.0f64; DIM];
    world.all_reduce_into(
        &max_abs(&local)[..],
        &mut global_max[..],
        SystemOperation::max(),
    );
    let scale = FixedPointScale::from_max_abs(&global_max)?;

    let start = std::time::Instant::now();
    for epoch in 0..args.epochs {
        let mut acc = BatchAccumulator::new(&som, scale.clone())?;
        acc.accumulate(&som, &local)?;
        let limbs = to_limbs(acc.raw_sums());
        let mut limb_sums = vec![0u64; limbs.len()];
        world.all_reduce_into(&limbs[..], &mut limb_sums[..], SystemOperation::sum());
        let mut counts = vec![0u64; acc.counts().len()];
        world.all_reduce_into(acc.counts(), &mut counts[..], SystemOperation::sum());
        let merged =
            BatchAccumulator::from_raw_parts(&som, scale.clone(), from_limbs(&limb_sums), counts)?;
        som.apply_batch(&merged, epoch)?;
    }
    let elapsed = start.elapsed();

    if rank == 0 {
        println!(
            "{} ranks, {} samples ({} on rank 0), {} epochs of a 10 x 10 map: {:.1} ms",
            size,
            args.samples,
            to - from,
            args.epochs,
            elapsed.as_secs_f64() * 1e3
        );
        if args.check {
            let all = part(0, args.samples);
            let data = Dataset::new(&all, DIM)?;
            let mut alone = map(args.epochs)?;
            alone.set_weights(&initial)?;
            alone.train_batch(&data, args.epochs)?;
            let same = alone.weights_flat() == som.weights_flat();
            println!(
                "quantization error {:.6}; the same weights, bit for bit, as one process on all the data: {}",
                som.quantization_error(&data)?,
                if same { "yes" } else { "NO" }
            );
            if !same {
                return Err("the distributed map differs from the one-process map".into());
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limbs_add_like_i128() {
        let a = [i128::MAX / 3, -7, i128::MIN / 5, 0, 1 << 100];
        let b = [12345, -(1 << 90), 99, -1, -(1 << 100)];
        let (la, lb) = (to_limbs(&a), to_limbs(&b));
        let sum: Vec<u64> = la.iter().zip(&lb).map(|(x, y)| x + y).collect();
        let want: Vec<i128> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
        assert_eq!(from_limbs(&sum), want);
    }
}
