//! The somrl side of the side-by-side comparison (benches/compare/run): each workload timed on
//! its own, printed as JSON. The data and the initial weights are written to files so that the
//! other libraries train on exactly the same.
//!
//! `cargo run --release -p somrl-benches --bin compare_somrl -- WORKLOAD ARGS...`
//!
//! With `SOMRL_COMPARE_DEBUG=1`, `som-online` prints one JSON object a round to stderr: the
//! buffers' addresses, the scheduler's counters and two probes of the core (see probe.rs).

mod files;
mod large;

use files::{Meta, read_f32, write_f32};
use large::map;
use rand::SeedableRng;
use som_core::Dataset;
use std::time::Instant;

mod phases;
mod size_sweep;
mod vsam_loop;

/// The small workload: 10,000 samples of 100-d uniform data on a 20 x 20 map.
const SMALL: Meta = Meta {
    samples: 10_000,
    dim: 100,
    rows: 20,
    cols: 20,
    sigma: 3.0,
};

/// How many times a gated online round runs at most (SOMRL_CORE_GATE).
const GATE_ATTEMPTS: usize = 5;

fn usage() -> ! {
    eprintln!(
        "usage: compare_somrl write-data DIR | write-large OUT | som-online DIR STEPS REPS \
         | som-batch DIR EPOCHS REPS THREADS | quantize DIR THREADS REPS | qlearn UPDATES REPS \
         | camera FRAMES REPS [fused] | sweep DIR | size-sweep | batch-phases DIR \
         | vsam-write DIR | vsam-loop DIR STEPS REPS | vsam-check DIR STEPS \
         | core-probe | spin pause|adds|rmw SECONDS [KB]"
    );
    std::process::exit(2)
}

/// A workload's shape, data and initial weights, as `write-data` / `write-large` wrote them.
fn load(d: &std::path::Path) -> (Meta, Vec<f32>, Vec<f32>) {
    let meta = Meta::read(d);
    let flat = read_f32(&d.join("data.f32"));
    let w = read_f32(&d.join("weights.f32"));
    (meta, flat, w)
}

pub(crate) fn median(runs: &[f64]) -> f64 {
    let mut v = runs.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The median and the runs in the order they ran (compare.py takes the last, warm one).
pub(crate) fn print(key: &str, runs: &[f64]) {
    let m = median(runs);
    println!("{{\"{key}\": {m}, \"runs\": {runs:?}}}");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let num = |i: usize| -> u64 {
        args.get(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or_else(|| usage())
    };
    let dir = |i: usize| std::path::PathBuf::from(args.get(i).unwrap_or_else(|| usage()));
    match args.first().map(String::as_str) {
        Some("write-data") => {
            let d = dir(1);
            std::fs::create_dir_all(&d).expect("create the data directory");
            let flat = somrl_benches::som_data(SMALL.samples, SMALL.dim, 42);
            let data = Dataset::new(&flat, SMALL.dim).expect("valid data");
            let som = large::pca_map(&SMALL, &data, 1);
            write_f32(&d.join("data.f32"), &flat);
            write_f32(&d.join("weights.f32"), &som.weights_flat());
            SMALL.write(&d, "");
        }
        Some("write-large") => large::write_large(&dir(1)),
        Some("quantize") => {
            let (d, threads, reps) = (dir(1), num(2) as usize, num(3));
            large::quantize(&d, threads, reps);
        }
        Some("som-online") => {
            let (d, steps, reps) = (dir(1), num(2), num(3));
            let (meta, flat, w) = load(&d);
            let data = Dataset::new(&flat, meta.dim).expect("valid data");
            let debug = std::env::var_os("SOMRL_COMPARE_DEBUG").is_some();
            // SOMRL_CORE_GATE=ADDS_PER_NS (compare.py sets it): each round starts when the core
            // probe reads at least that (waiting up to 2 s), and counts only if it still does
            // just after it, else it runs again (at most GATE_ATTEMPTS times, the last kept):
            // see probe.rs and compare.py.
            let gate: Option<f64> = std::env::var("SOMRL_CORE_GATE")
                .ok()
                .and_then(|v| v.parse().ok());
            let mut attempts = Vec::new();
            let mut probes = Vec::new();
            let runs: Vec<f64> = (0..reps)
                .map(|round| {
                    let mut attempt = 0;
                    loop {
                        attempt += 1;
                        let mut som = map(&meta, &w, steps);
                        let before = gate.map(probe::wait_for_core);
                        let snapshot = debug.then(probe::Snapshot::take);
                        let t = Instant::now();
                        som.train_ordered(&data, steps).expect("training");
                        let s = t.elapsed().as_secs_f64() / steps as f64;
                        let after = gate.map(|_| probe::core_probe());
                        if let Some(snapshot) = snapshot {
                            let codebook = som.weights().as_ptr() as usize;
                            let data_at = flat.as_ptr() as usize;
                            eprintln!(
                                "{{\"round\": {round}, \"attempt\": {attempt}, \"step_s\": {s}, \"codebook\": {codebook}, \"data\": {data_at}, \"stack\": {}, {}}}",
                                probe::stack_address(),
                                snapshot.since()
                            );
                        }
                        let shared = matches!((gate, before, after),
                            (Some(g), Some(b), Some(a)) if b < g || a < g);
                        if !shared || attempt == GATE_ATTEMPTS {
                            attempts.push(attempt);
                            probes.push([before.unwrap_or(f64::NAN), after.unwrap_or(f64::NAN)]);
                            break s;
                        }
                    }
                })
                .collect();
            if gate.is_some() {
                let m = median(&runs);
                println!(
                    "{{\"median_s\": {m}, \"runs\": {runs:?}, \"attempts\": {attempts:?}, \"probes\": {probes:?}}}"
                );
            } else {
                print("median_s", &runs);
            }
        }
        Some("som-batch") => {
            let (d, epochs, reps, threads) = (dir(1), num(2), num(3), num(4) as usize);
            let (meta, flat, w) = load(&d);
            let data = Dataset::new(&flat, meta.dim).expect("valid data");
            let pool = rayon_pool(threads);
            let runs: Vec<f64> = (0..reps)
                .map(|_| {
                    let mut som = map(&meta, &w, epochs);
                    let t = Instant::now();
                    pool.install(|| som.train_batch(&data, epochs))
                        .expect("training");
                    t.elapsed().as_secs_f64()
                })
                .collect();
            // The peak resident memory of the whole process (the data, the weights read, the
            // map, training's buffers): what the large workload's memory row reports.
            let peak = large::peak_rss_bytes().map_or("null".to_string(), |b| b.to_string());
            println!(
                "{{\"median_s\": {}, \"runs\": {runs:?}, \"peak_rss_bytes\": {peak}}}",
                median(&runs)
            );
        }
        Some("qlearn") => {
            let (updates, reps) = (num(1), num(2));
            let runs: Vec<f64> = (0..reps)
                .map(|_| {
                    let mut env = somrl_benches::grid::world();
                    let mut agent = somrl_benches::grid::random_agent();
                    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
                    let t = Instant::now();
                    std::hint::black_box(somrl_benches::grid::learn(
                        &mut env, &mut agent, updates, &mut rng,
                    ));
                    updates as f64 / t.elapsed().as_secs_f64()
                })
                .collect();
            print("per_s", &runs);
        }
        Some("camera") => {
            let (frames, reps) = (num(1), num(2));
            // `fused`: the features counted from the render's runs (Camera::render_features).
            let fused = args.get(3).is_some_and(|a| a == "fused");
            let arena = robot_model::Arena::new(90.0, 180.0).expect("valid");
            let cam = robot_model::Camera::vsam().expect("valid");
            let scene = robot_model::Scene::vsam();
            let pre = robot_model::Preprocessor::vsam();
            let mut img = robot_model::GrayImage::new(160, 120, 0).expect("valid");
            let runs: Vec<f64> = (0..reps)
                .map(|_| {
                    let t = Instant::now();
                    for i in 0..frames {
                        let pose = robot_model::Pose::new(
                            45.0,
                            30.0 + (i % 120) as f64,
                            (i % 628) as f64 / 100.0,
                        )
                        .expect("valid");
                        if fused {
                            std::hint::black_box(
                                cam.render_features(&arena, &pose, &scene, &pre, &mut img)
                                    .expect("render"),
                            );
                        } else {
                            cam.render_into(&arena, &pose, &scene, &mut img)
                                .expect("render");
                            std::hint::black_box(pre.features(&img).expect("preprocess"));
                        }
                    }
                    frames as f64 / t.elapsed().as_secs_f64()
                })
                .collect();
            print("per_s", &runs);
        }
        Some("core-probe") => {
            println!("{{\"adds_per_ns\": {}}}", probe::core_probe());
        }
        Some("spin") => {
            let seconds = args
                .get(2)
                .and_then(|a| a.parse().ok())
                .unwrap_or_else(|| usage());
            let kb = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(1024);
            let mode = args.get(1).map(String::as_str).unwrap_or("");
            let work = probe::spin(mode, seconds, kb).unwrap_or_else(|| usage());
            println!("{{\"spin\": \"{mode}\", \"rounds\": {work}}}");
        }
        Some("size-sweep") => size_sweep::run(),
        Some("batch-phases") => phases::run(&dir(1)),
        Some("sweep") => {
            // Batch epoch time against samples (20 x 20 map) and against units (10,000 samples),
            // with 1 and 2 threads, and the BLAS-style floor is measured on the Python side.
            let d = dir(1);
            let (meta, flat, _) = load(&d);
            let mut out = Vec::new();
            let pools = [rayon_pool(1), rayon_pool(2)];
            let mut push = |leg, n, units, times: [f64; 2]| {
                for (threads, t) in [1usize, 2].into_iter().zip(times) {
                    out.push((leg, threads, n, units, t));
                }
            };
            for n in [1_000usize, 2_500, 5_000, 10_000] {
                let data = Dataset::new(&flat[..n * meta.dim], meta.dim).expect("valid");
                push("samples", n, 400, epoch_times(&pools, &data, 20));
            }
            for side in [5usize, 10, 15, 20, 30] {
                let data = Dataset::new(&flat, meta.dim).expect("valid");
                push(
                    "units",
                    10_000,
                    side * side,
                    epoch_times(&pools, &data, side),
                );
            }
            let rows: Vec<String> = out
                .iter()
                .map(|(leg, t, n, u, s)| {
                    format!(
                        "{{\"leg\": \"{leg}\", \"threads\": {t}, \"samples\": {n}, \"units\": {u}, \"epoch_s\": {s}}}"
                    )
                })
                .collect();
            println!("[{}]", rows.join(", "));
        }
        Some("vsam-write" | "vsam-loop" | "vsam-check") if args.len() >= 2 => {
            vsam_loop::main(&args).unwrap_or_else(|e| panic!("{}: {e}", args[0]))
        }
        _ => usage(),
    }
}

mod probe;

pub(crate) fn rayon_pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .expect("a thread pool")
}

/// The median time of a batch epoch from the same PCA-initialized map with 1 and with 2
/// threads, the two alternating (7 times each, each time one warm-up epoch, then the mean of 3),
/// so that both see the same moments of a shared machine.
fn epoch_times(pools: &[rayon::ThreadPool; 2], data: &Dataset<'_, f32>, side: usize) -> [f64; 2] {
    let meta = Meta {
        rows: side,
        cols: side,
        ..SMALL
    };
    let som = large::pca_map(&meta, data, 10);
    let mut runs = [Vec::new(), Vec::new()];
    for _ in 0..7 {
        for (pool, times) in pools.iter().zip(runs.iter_mut()) {
            let mut s = som.clone();
            pool.install(|| {
                // One epoch untimed first: a pool idle while the other ran has its threads
                // asleep, and waking a halted vCPU of this VM takes long enough to hide the
                // second thread in a single epoch.
                s.batch_epoch(data, 0).expect("epoch");
                let t = Instant::now();
                for e in 1..=3 {
                    s.batch_epoch(data, e).expect("epoch");
                }
                times.push(t.elapsed().as_secs_f64() / 3.0);
            });
        }
    }
    runs.map(|r| median(&r))
}
