//! Missing values: the plain path's bits when nothing is missing, exact masked winners far
//! from zero, deterministic masked batch training, and what a map trained with gaps is worth.

use crate::{Dataset, Error, Gaussian, Lattice, MaskedDataset, MaskedSample, Som};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// `n` samples of dimension 6 on a curved two-dimensional sheet, plus a little noise.
fn sheet(n: usize, rng: &mut StdRng) -> Vec<f64> {
    (0..n)
        .flat_map(|_| {
            let (u, v): (f64, f64) = (rng.random(), rng.random());
            let e = 0.02;
            [
                u,
                v,
                (3.0 * u).sin(),
                (3.0 * v).cos(),
                u * v,
                u - v + e * (rng.random::<f64>() - 0.5),
            ]
        })
        .collect()
}

/// The values with a fraction `frac` of them replaced by NaN at random (never a whole row).
fn remove(values: &[f64], dim: usize, frac: f64, rng: &mut StdRng) -> Vec<f64> {
    let mut out = values.to_vec();
    for row in out.chunks_exact_mut(dim) {
        for v in row.iter_mut() {
            if rng.random::<f64>() < frac {
                *v = f64::NAN;
            }
        }
        if row.iter().all(|v| v.is_nan()) {
            row[0] = values[0];
        }
    }
    out
}

fn map(rows: usize, dim: usize, steps: u64) -> Som<f64> {
    let g = Gaussian::minisom(2.0, 0.5, steps).unwrap();
    Som::new(Lattice::rectangular(rows, rows).unwrap(), dim, g.into()).unwrap()
}

#[test]
fn nothing_missing_gives_the_plain_bits() {
    let mut rng = StdRng::seed_from_u64(1);
    for dim in [6usize, 20] {
        let flat: Vec<f64> = (0..200 * dim).map(|_| rng.random::<f64>() * 1e4).collect();
        let data = Dataset::new(&flat, dim).unwrap();
        let masked = MaskedDataset::from_nan(&flat, dim, 0.3).unwrap();
        assert_eq!(masked.n_missing(), 0);
        let mut plain = map(4, dim, 1000);
        plain.init_pca(&data).unwrap();
        let mut with = plain.clone();
        plain.train_ordered(&data, 1000).unwrap();
        with.train_ordered_masked(&masked, 1000).unwrap();
        assert_eq!(
            plain.weights_flat(),
            with.weights_flat(),
            "ordered, dim {dim}"
        );
        let (mut r1, mut r2) = (StdRng::seed_from_u64(5), StdRng::seed_from_u64(5));
        plain.train_shuffled(&data, 700, &mut r1).unwrap();
        with.train_shuffled_masked(&masked, 700, &mut r2).unwrap();
        assert_eq!(
            plain.weights_flat(),
            with.weights_flat(),
            "shuffled, dim {dim}"
        );
        assert_eq!(
            plain.quantize_all(&data).unwrap(),
            with.quantize_all_masked(&masked).unwrap()
        );
        assert_eq!(
            plain.quantization_error(&data).unwrap().to_bits(),
            with.quantization_error_masked(&masked).unwrap().to_bits()
        );
        for i in 0..5 {
            let x = masked.sample(i);
            assert_eq!(
                plain.masked_distance(&x, 3).unwrap(),
                plain
                    .distance()
                    .between(data.sample(i), plain.unit_weights(3).unwrap())
            );
            assert_eq!(plain.impute(&x).unwrap(), data.sample(i));
        }
        // Batch: the masked accumulator (per-component counts) gives the plain epoch's bits.
        let mut b1 = plain.clone();
        let mut b2 = plain.clone();
        b1.train_batch(&data, 5).unwrap();
        b2.train_batch_masked(&masked, 5).unwrap();
        assert_eq!(b1.weights_flat(), b2.weights_flat(), "batch, dim {dim}");
    }
}

#[test]
fn masked_winners_are_exact_far_from_zero() {
    // f32 data at an offset of 1e4: the masked scan must find the unit a direct f64
    // computation over the present components finds, wherever the two nearest are apart.
    let mut rng = StdRng::seed_from_u64(2);
    let (dim, units) = (40, 30);
    let weights: Vec<f32> = (0..units * dim)
        .map(|_| 1e4 + rng.random::<f32>() * 4.0)
        .collect();
    let g = Gaussian::minisom(1.0, 0.5, 10).unwrap();
    let som =
        Som::<f32>::with_weights(Lattice::rectangular(5, 6).unwrap(), dim, g.into(), &weights)
            .unwrap();
    let mut checked = 0;
    for _ in 0..300 {
        let x: Vec<f32> = (0..dim).map(|_| 1e4 + rng.random::<f32>() * 4.0).collect();
        let present: Vec<bool> = (0..dim).map(|_| rng.random::<f64>() > 0.3).collect();
        let Ok(s) = MaskedSample::new(&x, &present, 0.6) else {
            continue;
        };
        let mut d: Vec<(f64, usize)> = (0..units)
            .map(|j| {
                let w = som.unit_weights(j).unwrap();
                let sum = (0..dim)
                    .filter(|k| present[*k])
                    .map(|k| (f64::from(x[k]) - f64::from(w[k])).powi(2))
                    .sum::<f64>();
                (sum, j)
            })
            .collect();
        d.sort_by(|a, b| a.partial_cmp(b).unwrap());
        if d[1].0 - d[0].0 > 1e-3 * d[0].0 {
            assert_eq!(som.best_matching_unit_masked(&s).unwrap(), d[0].1);
            checked += 1;
        }
    }
    assert!(checked > 200, "only {checked} samples were clear-cut");
}

#[test]
fn masked_batch_is_the_same_for_any_thread_count_and_split() {
    let mut rng = StdRng::seed_from_u64(3);
    let flat = sheet(700, &mut rng);
    let gaps = remove(&flat, 6, 0.2, &mut rng);
    let data = MaskedDataset::from_nan(&gaps, 6, 0.9).unwrap();
    let mut base = map(5, 6, 10);
    base.init_pca(data.filled()).unwrap();
    let runs: Vec<Vec<f64>> = [1, 2, 3]
        .iter()
        .map(|&t| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap();
            pool.install(|| {
                let mut s = base.clone();
                s.train_batch_masked(&data, 6).unwrap();
                s.weights_flat().into_owned()
            })
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
    assert_eq!(runs[0], runs[2]);
    // Two halves accumulated apart and merged: the same epoch.
    let scale = crate::FixedPointScale::from_data(data.filled());
    let half = |r: std::ops::Range<usize>| {
        let v = &gaps[r.start * 6..r.end * 6];
        MaskedDataset::from_nan(v, 6, 0.9).unwrap()
    };
    let mut a = crate::BatchAccumulator::new(&base, scale.clone()).unwrap();
    let mut b = crate::BatchAccumulator::new(&base, scale).unwrap();
    a.accumulate_masked(&base, &half(0..300)).unwrap();
    b.accumulate_masked(&base, &half(300..700)).unwrap();
    a.merge(&b).unwrap();
    let mut split = base.clone();
    split.apply_batch(&a, 0).unwrap();
    let mut once = base.clone();
    once.batch_epoch_masked(&data, 0).unwrap();
    assert_eq!(split.weights_flat(), once.weights_flat());
    // A component nobody has keeps a unit's weight; the counts say which.
    let counts = a.component_counts().unwrap();
    assert_eq!(counts.len(), 25 * 6);
    let total: u64 = counts.iter().sum();
    assert_eq!(total as usize, 700 * 6 - data.n_missing());
}

#[test]
fn masked_step_moves_only_present_components() {
    let nb = crate::Bubble::new(
        somrl_traits::Constant::new(0.25).unwrap(),
        somrl_traits::Constant::new(0.5).unwrap(),
    );
    let w = [1.0, 2.0, 3.0, 10.0, 10.0, 10.0];
    let mut som =
        Som::<f64, _>::with_weights(Lattice::rectangular(1, 2).unwrap(), 3, nb, &w).unwrap();
    let x = MaskedSample::from_nan(&[5.0, f64::NAN, -1.0], 0.5).unwrap();
    // Unit 0: (5-1)^2 + (-1-3)^2 = 32; unit 1: 25 + 121 = 146 -> unit 0, distance sqrt(3/2 * 32).
    assert_eq!(som.masked_distance(&x, 0).unwrap(), (1.5f64 * 32.0).sqrt());
    assert_eq!(som.step_masked(&x, 0).unwrap(), 0);
    assert_eq!(som.unit_weights(0).unwrap(), &[2.0, 2.0, 2.0]);
    assert_eq!(som.unit_weights(1).unwrap(), &[10.0, 10.0, 10.0]);
}

#[test]
fn bad_masks_are_refused() {
    let nan = f64::NAN;
    assert!(matches!(
        MaskedSample::new(&[1.0, 2.0], &[true], 0.5),
        Err(Error::MaskShape { values: 2, mask: 1 })
    ));
    assert!(matches!(
        MaskedSample::from_nan(&[nan, nan, 1.0], 0.5),
        Err(Error::TooManyMissing {
            missing: 2,
            dim: 3,
            ..
        })
    ));
    assert!(matches!(
        MaskedSample::from_nan(&[f64::INFINITY, 1.0], 0.5),
        Err(Error::NonFinite(_))
    ));
    assert!(matches!(
        MaskedSample::from_nan(&[1.0], 1.0),
        Err(Error::InvalidParameter(_))
    ));
    assert!(matches!(
        MaskedSample::from_nan(&[1.0], f64::NAN),
        Err(Error::InvalidParameter(_))
    ));
    assert!(matches!(
        MaskedDataset::from_nan(&[1.0, 2.0, nan, nan], 2, 0.5),
        Err(Error::TooManyMissing { sample: 1, .. })
    ));
    assert!(matches!(
        MaskedDataset::from_nan(&[1.0, 2.0, 3.0], 2, 0.5),
        Err(Error::PartialRow { .. })
    ));
    // A present NaN through an explicit mask is still an error.
    assert!(matches!(
        MaskedDataset::new(&[1.0, nan], &[true, true], 2, 0.5),
        Err(Error::NonFinite(_))
    ));
    // Max fraction 0 (kohonen's default): any gap is refused.
    assert!(MaskedDataset::from_nan(&[1.0, nan], 2, 0.0).is_err());
    let som = map(2, 3, 10);
    let v = [1.0, nan];
    let x = MaskedSample::from_nan(&v, 0.5).unwrap();
    assert!(matches!(
        som.best_matching_unit_masked(&x),
        Err(Error::DimensionMismatch { .. })
    ));
    let v = [1.0, nan, 2.0];
    let x = MaskedSample::from_nan(&v, 0.5).unwrap();
    assert!(matches!(
        som.impute_into(&x, &mut [0.0; 2]),
        Err(Error::DimensionMismatch { .. })
    ));
}

/// The quantization error on the complete data of a map trained with 20% of the values
/// removed, relative to a map trained on the complete data; and the imputation error of the
/// removed values, by the map and by each column's mean. Over `seeds` seeds.
pub(super) fn gaps_experiment(seeds: u64) -> Vec<(f64, f64, f64)> {
    let (n, dim, steps) = (600, 6, 6000);
    (0..seeds)
        .map(|seed| {
            let mut rng = StdRng::seed_from_u64(100 + seed);
            let flat = sheet(n, &mut rng);
            let complete = Dataset::new(&flat, dim).unwrap();
            let gaps = remove(&flat, dim, 0.2, &mut rng);
            let masked = MaskedDataset::from_nan(&gaps, dim, 0.9).unwrap();
            let mut full = map(8, dim, steps);
            full.init_pca(&complete).unwrap();
            let mut holed = map(8, dim, steps);
            holed.init_pca(masked.filled()).unwrap();
            full.train_shuffled(&complete, steps, &mut StdRng::seed_from_u64(seed))
                .unwrap();
            holed
                .train_shuffled_masked(&masked, steps, &mut StdRng::seed_from_u64(seed))
                .unwrap();
            let ratio = holed.quantization_error(&complete).unwrap()
                / full.quantization_error(&complete).unwrap();
            // Column means of the present values.
            let mut mean = vec![(0.0, 0usize); dim];
            for (k, v) in gaps.iter().enumerate() {
                if !v.is_nan() {
                    mean[k % dim].0 += v;
                    mean[k % dim].1 += 1;
                }
            }
            let (mut som_se, mut mean_se, mut m) = (0.0, 0.0, 0);
            for i in 0..n {
                let x = masked.sample(i);
                let filled = holed.impute(&x).unwrap();
                for k in 0..dim {
                    if !x.present()[k] {
                        let truth = flat[i * dim + k];
                        som_se += (filled[k] - truth).powi(2);
                        mean_se += (mean[k].0 / mean[k].1 as f64 - truth).powi(2);
                        m += 1;
                    }
                }
            }
            let rmse = |se: f64| (se / m as f64).sqrt();
            (ratio, rmse(som_se), rmse(mean_se))
        })
        .collect()
}

#[test]
fn a_map_trained_with_gaps_is_nearly_as_good_and_imputes_well() {
    // The figures: `cargo test -p som-core --all-features gaps -- --nocapture`.
    let runs = gaps_experiment(3);
    for (seed, (ratio, som, mean)) in runs.iter().enumerate() {
        println!(
            "seed {seed}: QE(trained with 20% removed) / QE(trained complete) = {ratio:.4}; \
             imputation RMSE: map {som:.4}, column mean {mean:.4} (ratio {:.3})",
            som / mean
        );
        assert!(*ratio <= 1.10, "seed {seed}: ratio {ratio}");
        assert!(som / mean <= 0.5, "seed {seed}: map {som} vs mean {mean}");
    }
}

#[test]
fn a_masked_step_is_the_plain_update_on_the_present_components() {
    // Dimension 40: padded rows (stride 48), the masked form read whole from scratch.
    let mut rng = StdRng::seed_from_u64(6);
    let dim = 40;
    let flat: Vec<f32> = (0..50 * dim).map(|_| 1e4 + rng.random::<f32>()).collect();
    let data = Dataset::new(&flat, dim).unwrap();
    let g = Gaussian::minisom(1.5, 0.5, 100).unwrap();
    let mut som = Som::<f32>::new(Lattice::hexagonal(4, 5).unwrap(), dim, g.into()).unwrap();
    som.init_pca(&data).unwrap();
    for t in 0..30u64 {
        let x = data.sample(t as usize);
        let present: Vec<bool> = (0..dim).map(|_| rng.random::<f64>() > 0.25).collect();
        let Ok(s) = MaskedSample::new(x, &present, 0.9) else {
            continue;
        };
        let c = som.best_matching_unit_masked(&s).unwrap();
        let mut plain = som.clone();
        plain.update(x, c, t).unwrap();
        let before = som.clone();
        assert_eq!(som.step_masked(&s, t).unwrap(), c);
        for j in 0..som.n_units() {
            let (got, upd, old) = (
                som.unit_weights(j).unwrap(),
                plain.unit_weights(j).unwrap(),
                before.unit_weights(j).unwrap(),
            );
            for k in 0..dim {
                let want = if present[k] { upd[k] } else { old[k] };
                assert_eq!(got[k].to_bits(), want.to_bits(), "unit {j} component {k}");
            }
        }
    }
}

/// [`gaps_experiment`] over 20 seeds, with means and 95% intervals (Student's t, 19 degrees
/// of freedom): `cargo test --release -p som-core --lib gaps_over_seeds -- --ignored
/// --nocapture`.
#[test]
#[ignore = "20 trainings: run in release with --ignored"]
fn gaps_over_seeds() {
    let runs = gaps_experiment(20);
    let stat = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        let v: Vec<f64> = runs.iter().map(f).collect();
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        (
            mean,
            2.093 * sd / n.sqrt(),
            v.iter().copied().fold(f64::MIN, f64::max),
        )
    };
    let (q, qh, qmax) = stat(&|r| r.0);
    let (s, sh, _) = stat(&|r| r.1);
    let (m, mh, _) = stat(&|r| r.2);
    let (ratio, rh, rmax) = stat(&|r| r.1 / r.2);
    println!("QE ratio {q:.4} +- {qh:.4} (max {qmax:.4})");
    println!("imputation RMSE: map {s:.4} +- {sh:.4}, column mean {m:.4} +- {mh:.4}");
    println!("RMSE ratio map / column mean {ratio:.3} +- {rh:.3} (max {rmax:.3})");
    assert!(qmax <= 1.10 && rmax <= 0.5);
}

/// The cost of a masked online step with 10% of the components missing against a plain
/// step, interleaved in blocks of 20 steps so that a shared machine's load falls on both alike
/// (the reference workload of benches/som.rs: 20 x 20 map, dimension 100, f32). A timing, so
/// release-only and ignored: `cargo test --release -p som-core --lib masked_step_cost --
/// --ignored --nocapture`.
#[test]
#[ignore = "a timing: run in release with --ignored"]
fn masked_step_cost_against_plain_step() {
    let mut rng = StdRng::seed_from_u64(42);
    let (n, dim) = (2000, 100);
    let flat: Vec<f32> = (0..n * dim).map(|_| rng.random::<f32>()).collect();
    let data = Dataset::new(&flat, dim).unwrap();
    let present: Vec<bool> = (0..n * dim).map(|_| rng.random::<f64>() >= 0.1).collect();
    let masked = MaskedDataset::new(&flat, &present, dim, 0.5).unwrap();
    let g = Gaussian::minisom(3.0, 0.5, 10_000).unwrap();
    let mut a = Som::<f32>::new(Lattice::rectangular(20, 20).unwrap(), dim, g.into()).unwrap();
    a.init_pca(&data).unwrap();
    let mut b = a.clone();
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    for r in 0..400u64 {
        let t0 = std::time::Instant::now();
        for t in r * 20..(r + 1) * 20 {
            std::hint::black_box(a.step(data.sample(t as usize % n), t % 10_000).unwrap());
        }
        let t1 = std::time::Instant::now();
        for t in r * 20..(r + 1) * 20 {
            let x = masked.sample(t as usize % n);
            std::hint::black_box(b.step_masked(&x, t % 10_000).unwrap());
        }
        let t2 = std::time::Instant::now();
        ta.push((t1 - t0).as_secs_f64() / 20.0);
        tb.push((t2 - t1).as_secs_f64() / 20.0);
    }
    ta.sort_by(f64::total_cmp);
    tb.sort_by(f64::total_cmp);
    let ratio = tb[200] / ta[200];
    println!(
        "median step: plain {:.2} us, masked (10% missing) {:.2} us, ratio {ratio:.3}",
        ta[200] * 1e6,
        tb[200] * 1e6
    );
    assert!(ratio <= 1.5, "a masked step costs {ratio:.2} plain steps");
}

/// Regression (review): the masked cosine summed the squares directly, so weights near 1e200
/// or beyond gave NaN (inf / inf) for every unit, and the winner was unit 0 whatever the
/// sample; it must be the plain cosine of the present components, which rescales them.
#[test]
fn masked_cosine_at_extreme_magnitudes_is_that_of_the_present_components() {
    use crate::{Distance, Touzet};
    let dirs = [1.0, 0.0, 5.0, 0.0, 1.0, 5.0, -1.0, 0.0, 5.0];
    for scale in [1.0, 1e-200, 1e200, 1e300, f64::MAX / 5.0] {
        let w: Vec<f64> = dirs.iter().map(|v| v * scale).collect();
        let som = Som::<f64>::with_weights(
            Lattice::rectangular(1, 3).unwrap(),
            3,
            Touzet::default().into(),
            &w,
        )
        .unwrap()
        .with_distance(Distance::Cosine);
        let values = [0.0, scale, f64::NAN];
        let x = MaskedSample::from_nan(&values, 0.5).unwrap();
        assert_eq!(
            som.best_matching_unit_masked(&x).unwrap(),
            1,
            "scale {scale:e}"
        );
        for j in 0..3 {
            let d = som.masked_distance(&x, j).unwrap();
            let present = Distance::Cosine.between(&values[..2], &w[3 * j..3 * j + 2]);
            assert!(
                (d - present).abs() <= 1e-12,
                "scale {scale:e} unit {j}: {d} vs {present}"
            );
        }
    }
}

/// Regression (review): a masked accumulator rebuilt from its raw parts (another machine's
/// sums) lost its component counts, so its epoch averaged each component over all the unit's
/// samples, the missing ones as 0; with the counts restored it gives the same weights.
#[test]
fn a_masked_accumulator_rebuilt_from_raw_parts_gives_the_same_epoch() {
    use crate::{BatchAccumulator, FixedPointScale};
    let nan = f64::NAN;
    let data = MaskedDataset::from_nan(&[1.0, 2.0, nan, 4.0, 3.0, nan, 5.0, 8.0], 2, 0.5).unwrap();
    let g = Gaussian::new(
        somrl_traits::Constant::new(1.0).unwrap(),
        somrl_traits::Constant::new(1.0).unwrap(),
    );
    let som = Som::with_weights(
        Lattice::rectangular(1, 2).unwrap(),
        2,
        g,
        &[0.0, 0.0, 6.0, 6.0],
    )
    .unwrap();
    let scale = FixedPointScale::from_data(data.filled());
    let mut acc = BatchAccumulator::new(&som, scale.clone()).unwrap();
    acc.accumulate_masked(&som, &data).unwrap();
    let raw = || {
        BatchAccumulator::from_raw_parts(
            &som,
            scale.clone(),
            acc.raw_sums().to_vec(),
            acc.counts().to_vec(),
        )
        .unwrap()
    };
    assert_ne!(
        raw(),
        acc,
        "the raw parts alone do not carry the component counts"
    );
    let counts = acc.component_counts().unwrap().to_vec();
    let copy = raw().with_component_counts(counts.clone()).unwrap();
    assert_eq!(copy, acc);
    let (mut a, mut b) = (som.clone(), som.clone());
    a.apply_batch(&acc, 0).unwrap();
    b.apply_batch(&copy, 0).unwrap();
    assert_eq!(a.weights_flat(), b.weights_flat());
    let mut c = som.clone();
    c.apply_batch(&raw(), 0).unwrap();
    assert_ne!(
        a.weights_flat(),
        c.weights_flat(),
        "missing values averaged as 0"
    );
    // Wrong counts are refused.
    assert!(raw().with_component_counts(counts[1..].to_vec()).is_err());
    let mut too_many = counts;
    too_many[0] = acc.counts()[0] + 1;
    assert!(matches!(
        raw().with_component_counts(too_many),
        Err(Error::AccumulatorMismatch(_))
    ));
}

/// Regression (review): the masked Euclidean distance and quantization error summed the
/// squares directly, so finite values of 1e300 gave inf; a sum beyond the float type's range is
/// recomputed scaled (the plain quantization error too, which the masked one equals when
/// nothing is missing).
#[test]
fn masked_euclidean_distances_of_huge_values_are_finite() {
    use crate::Touzet;
    for scale in [1e300, f64::MAX / 4.0, 1e-300] {
        let w = [0.0, 0.0, 0.0, scale, scale, scale];
        let som = Som::<f64>::with_weights(
            Lattice::rectangular(1, 2).unwrap(),
            3,
            Touzet::default().into(),
            &w,
        )
        .unwrap();
        let values = [-scale, f64::NAN, 0.0];
        let x = MaskedSample::from_nan(&values, 0.5).unwrap();
        // Present: (-s, 0) against (0, 0): sqrt(3 / 2 * s^2).
        let d = som.masked_distance(&x, 0).unwrap();
        assert!(
            (d / scale - 1.5f64.sqrt()).abs() < 1e-15,
            "scale {scale:e}: {d}"
        );
        let data = MaskedDataset::from_nan(&values, 3, 0.5).unwrap();
        let q = som.quantization_error_masked(&data).unwrap();
        assert!(
            (q / scale - 1.5f64.sqrt()).abs() < 1e-15,
            "scale {scale:e}: {q}"
        );
        let full = MaskedDataset::from_nan(&[-scale, 0.0, 0.0], 3, 0.5).unwrap();
        let plain = som.quantization_error(full.filled()).unwrap();
        assert_eq!(som.quantization_error_masked(&full).unwrap(), plain);
        assert_eq!(plain, scale, "scale {scale:e}");
    }
}
