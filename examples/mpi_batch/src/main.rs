//! Kohonen's batch map on a data set split across MPI ranks, as docs/scaling.md designs it.
//!
//! Every rank holds only its part of the samples. Per epoch each rank accumulates its part
//! (`BatchAccumulator::accumulate`), one `MPI_Allreduce` sums the accumulators of all ranks, and
//! every rank applies the same update, so all ranks hold the same codebook for the next epoch.
//! The sums are 128-bit fixed-point integers; MPI has no 128-bit type, so each travels as
//! integer limbs in 64-bit words that MPI's built-in sum adds exactly (see `limbs`: two words a
//! sum when the number of samples allows, four with `--wide`), and the limbs' totals are
//! recombined. Integer sums do not depend on the order MPI adds them in, so the trained map is
//! the same, bit for bit, for any number of ranks, and the same as training on the whole data
//! set in one process, which `--check` verifies on rank 0.
//!
//! ```text
//! mpirun -n 4 examples/mpi_batch/target/release/mpi_batch [--workload clusters|mnist]
//!     [--samples N] [--epochs E] [--wide] [--check]
//! ```
//!
//! Rank 0 prints each epoch's time split into accumulate (this rank's compute, and the slowest
//! rank's; wall clock and this thread's CPU time), wait (a barrier: the other ranks finishing
//! their accumulation), pack (the sums into limbs and back), allreduce (the communication, with
//! its bytes) and apply (the update, which every rank repeats; wall and CPU).

mod limbs;
mod workload;

use limbs::Limbs;
use mpi::collective::SystemOperation;
use mpi::traits::*;
use rand::{RngExt, SeedableRng, rngs::StdRng};
use som_core::{BatchAccumulator, Dataset, FixedPointScale};
use std::time::Instant;
use workload::Workload;

/// The largest magnitude of each dimension of `data`.
fn max_abs(data: &Dataset<'_, f32>) -> Vec<f64> {
    let mut m = vec![0.0f64; data.dim()];
    for x in data.samples() {
        for (m, v) in m.iter_mut().zip(x) {
            *m = m.max(f64::from(v.abs()));
        }
    }
    m
}

struct Args {
    workload: Workload,
    samples: u64,
    epochs: u64,
    wide: bool,
    check: bool,
}

const USAGE: &str = "usage: mpirun -n P mpi_batch [--workload clusters|mnist] [--samples N] \
[--epochs E] [--wide] [--check]
  --workload  clusters: 16-d data on a 10 x 10 hexagonal map (default, 40,000 samples);
              mnist: 784-d MNIST-shaped data on a 30 x 30 rectangular map (60,000 samples)
  --wide      send each sum as four 32-bit limbs (32 bytes) instead of the fewest words
  --check     rank 0 also trains in one process on all the data and compares bit for bit";

fn args() -> Result<Args, String> {
    let mut workload = Workload::Clusters;
    let (mut samples, mut epochs, mut wide, mut check) = (None, 10, false, false);
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        let number = |name: &str, v: String| {
            v.parse::<u64>()
                .map_err(|_| format!("{name} needs a whole number, not {v:?}"))
        };
        match flag.as_str() {
            "--workload" => workload = Workload::parse(&value("--workload")?)?,
            "--samples" => samples = Some(number("--samples", value("--samples")?)?),
            "--epochs" => epochs = number("--epochs", value("--epochs")?)?,
            "--wide" => wide = true,
            "--check" => check = true,
            "--help" | "-h" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    let samples = samples.unwrap_or(workload.default_samples());
    if samples == 0 || epochs == 0 {
        return Err("--samples and --epochs must be at least 1".into());
    }
    // Each rank's part is allocated whole; keep it addressable.
    if samples
        .checked_mul(workload.dim() as u64 * 4)
        .is_none_or(|b| b > 1 << 40)
    {
        return Err(format!(
            "--samples {samples} is more data than this example makes (1 TiB)"
        ));
    }
    Ok(Args {
        workload,
        samples,
        epochs,
        wide,
        check,
    })
}

/// The CPU time this thread has used, in seconds: unlike the wall clock, it does not count the
/// time the thread waited for a core that other processes held.
fn thread_cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec to write; CLOCK_THREAD_CPUTIME_ID exists on Linux.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    if ok {
        t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

/// A wall clock and a CPU clock started together.
struct Clocks(Instant, f64);

impl Clocks {
    fn start() -> Self {
        Self(Instant::now(), thread_cpu_seconds())
    }
    /// (wall, cpu) seconds since the start.
    fn read(&self) -> (f64, f64) {
        (
            self.0.elapsed().as_secs_f64(),
            thread_cpu_seconds() - self.1,
        )
    }
}

/// One epoch's times on this rank, in seconds.
#[derive(Clone, Copy, Default)]
struct EpochTimes {
    accumulate: f64,
    accumulate_cpu: f64,
    wait: f64,
    /// Encoding the sums into limbs and decoding the totals.
    pack: f64,
    allreduce: f64,
    apply: f64,
    apply_cpu: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args()?;
    let universe = mpi::initialize().ok_or("MPI could not be initialized")?;
    let world = universe.world();
    let (rank, size) = (world.rank() as u64, world.size() as u64);
    let root = world.process_at_rank(0);
    let w = args.workload;
    let dim = w.dim();

    // This rank's contiguous share of the samples.
    let (from, to) = (args.samples * rank / size, args.samples * (rank + 1) / size);
    let flat = w.part(from, to);
    let local = Dataset::new(&flat, dim)?;

    // The same initial codebook everywhere, whatever the number of ranks: rank 0 draws units
    // from the whole data set (samples are a function of their index) and sends them.
    let mut som = w.map(args.epochs)?;
    let mut weights = vec![0.0f32; som.weights_flat().len()];
    if rank == 0 {
        let mut rng = StdRng::seed_from_u64(2026);
        for unit in weights.chunks_exact_mut(dim) {
            w.sample(rng.random_range(0..args.samples), unit);
        }
    }
    root.broadcast_into(&mut weights[..]);
    som.set_weights(&weights)?;
    let initial = weights;

    // One fixed-point grid for all ranks, from the largest magnitude per dimension (max is exact).
    let mut global_max = vec![0.0f64; dim];
    world.all_reduce_into(
        &max_abs(&local)[..],
        &mut global_max[..],
        SystemOperation::max(),
    );
    let scale = FixedPointScale::from_max_abs(&global_max)?;
    let limbs = if args.wide {
        Limbs::wide()
    } else {
        Limbs::narrow(args.samples, size)?
    };
    let units = som.n_units();
    // The sums' limbs, then the counts, in one allreduce.
    let payload = units * dim * limbs.words() + units;
    let mut send = Vec::with_capacity(payload);
    let mut received = vec![0u64; payload];

    let mut times = vec![EpochTimes::default(); args.epochs as usize];
    let start = Instant::now();
    for (epoch, t) in (0..args.epochs).zip(times.iter_mut()) {
        let clock = Clocks::start();
        let mut acc = BatchAccumulator::new(&som, scale.clone())?;
        acc.accumulate(&som, &local)?;
        (t.accumulate, t.accumulate_cpu) = clock.read();

        let clock = Instant::now();
        world.barrier();
        t.wait = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        send.clear();
        limbs.encode(acc.raw_sums(), &mut send);
        send.extend_from_slice(acc.counts());
        t.pack = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        world.all_reduce_into(&send[..], &mut received[..], SystemOperation::sum());
        t.allreduce = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let (sums, counts) = received.split_at(units * dim * limbs.words());
        let sums = limbs.decode(sums);
        let merged = BatchAccumulator::from_raw_parts(&som, scale.clone(), sums, counts.to_vec())?;
        t.pack += clock.elapsed().as_secs_f64();

        let clock = Clocks::start();
        som.apply_batch(&merged, epoch)?;
        (t.apply, t.apply_cpu) = clock.read();
    }
    let elapsed = start.elapsed();
    // The slowest rank's accumulation in each epoch (after the timed loop).
    let mine: Vec<f64> = times.iter().map(|t| t.accumulate).collect();
    let mut slowest = vec![0.0f64; mine.len()];
    world.all_reduce_into(&mine[..], &mut slowest[..], SystemOperation::max());

    if rank == 0 {
        let (rows, cols, hexagonal) = w.lattice();
        let shape = if hexagonal {
            "hexagonal"
        } else {
            "rectangular"
        };
        println!(
            "{size} ranks, {} samples of {dim} values ({} on rank 0), {} epochs of a {rows} x {cols} {shape} map: {:.1} ms",
            args.samples,
            to - from,
            args.epochs,
            elapsed.as_secs_f64() * 1e3
        );
        let zeros = flat.iter().filter(|v| **v == 0.0).count() as f64 / flat.len() as f64;
        let mean = flat.iter().map(|v| f64::from(*v)).sum::<f64>() / flat.len() as f64;
        println!(
            "rank 0's samples: {:.1}% of the values zero, mean {mean:.4}",
            zeros * 100.0
        );
        let bytes = payload * 8;
        println!(
            "allreduce payload {bytes} bytes a rank an epoch ({} words a sum, and the counts); a ring allreduce sends 2 (k - 1) / k of it",
            limbs.words()
        );
        println!(
            "epoch  accumulate ms: wall (cpu) slowest rank's wall  wait ms  pack ms  allreduce ms  apply ms: wall (cpu)"
        );
        for (e, (t, s)) in times.iter().zip(&slowest).enumerate() {
            println!(
                "{e:5}  {:8.1} ({:8.1}) {:8.1}  {:9.1}  {:7.1}  {:12.1}  {:8.1} ({:6.1})",
                t.accumulate * 1e3,
                t.accumulate_cpu * 1e3,
                s * 1e3,
                t.wait * 1e3,
                t.pack * 1e3,
                t.allreduce * 1e3,
                t.apply * 1e3,
                t.apply_cpu * 1e3
            );
        }
        let med = |f: fn(&EpochTimes) -> f64| median(times.iter().map(f).collect()) * 1e3;
        println!(
            "median  accumulate {:.1} ms (cpu {:.1}, slowest rank {:.1}), wait {:.1} ms, pack {:.1} ms, allreduce {:.3} ms ({:.2} GB/s of payload), apply {:.1} ms (cpu {:.1})",
            med(|t| t.accumulate),
            med(|t| t.accumulate_cpu),
            median(slowest.clone()) * 1e3,
            med(|t| t.wait),
            med(|t| t.pack),
            med(|t| t.allreduce),
            bytes as f64 / med(|t| t.allreduce) / 1e6,
            med(|t| t.apply),
            med(|t| t.apply_cpu)
        );
        if args.check {
            let all = w.part(0, args.samples);
            let data = Dataset::new(&all, dim)?;
            let mut alone = w.map(args.epochs)?;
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
