//! Regressions from the review of the batch epoch's neighbourhood sums and of `quantize_all`:
//! sums beyond the float type's largest value whose means are not, a Gaussian's learning rate at
//! any magnitude, units whose h is subnormal, codebooks far from their data, and data one sample
//! past a block of winners.

use som_core::{
    BatchAccumulator, Dataset, FixedPointScale, Float, Gaussian, Lattice, Neighborhood, Som,
};
use somrl_traits::Constant;

fn gaussian(alpha: f64, sigma: f64) -> Gaussian {
    Gaussian::new(
        Constant::new(alpha).unwrap().into(),
        Constant::new(sigma).unwrap().into(),
    )
}

/// Two samples at `f64::MAX` sum to 2 x `f64::MAX`; their mean is `f64::MAX`, and a batch epoch
/// must give it, not refuse it as a non-finite update.
#[test]
fn a_batch_epoch_on_two_samples_at_f64_max_gives_their_mean() {
    let big = f64::MAX;
    for lattice in [Lattice::rectangular(1, 1), Lattice::hexagonal(1, 1)] {
        let mut som =
            Som::<f64>::with_weights(lattice.unwrap(), 1, gaussian(0.5, 1.0).into(), &[0.0])
                .unwrap();
        som.batch_epoch(&Dataset::new(&[big, big], 1).unwrap(), 0)
            .unwrap();
        assert_eq!(som.weights_flat()[..], [big]);
    }
}

/// The same raw sums on a grid for values up to `f64::MAX` and on one for values 2^600 times
/// smaller: the means differ by exactly 2^600 (a power of two commutes with every rounding), on
/// the separable (rectangular) and on the pairwise (hexagonal) path, although most units' sums,
/// in data units, lie beyond `f64::MAX`.
#[test]
fn apply_batch_near_f64_max_is_the_scaled_result_of_smaller_data() {
    let big = f64::MAX;
    let down = 2f64.powi(-600);
    let (units, dim) = (6usize, 2usize);
    let counts: Vec<u64> = vec![2, 1, 3, 0, 2, 4];
    // Each unit's mean about 0.9 x the largest value.
    let near_top = (0.9 * (1u64 << 62) as f64) as i128;
    let sums: Vec<i128> = (0..units * dim)
        .map(|i| near_top * counts[i / dim] as i128 - (i as i128) * 1_000_003)
        .collect();
    for lattice in [Lattice::rectangular(2, 3), Lattice::hexagonal(2, 3)] {
        let lattice = lattice.unwrap();
        let run = |top: f64| {
            let mut som =
                Som::<f64>::with_weights(lattice, dim, gaussian(0.5, 1.3).into(), &[0.0; 12])
                    .unwrap();
            let scale = FixedPointScale::from_max_abs(&[top, top]).unwrap();
            let acc = BatchAccumulator::from_raw_parts(&som, scale, sums.clone(), counts.clone())
                .unwrap();
            som.apply_batch(&acc, 0)
                .map(|()| som.weights_flat().into_owned())
        };
        let small = run(big * down).unwrap();
        let large = run(big).expect("means below f64::MAX are finite");
        let scaled: Vec<f64> = small.iter().map(|v| v / down).collect();
        assert_eq!(large, scaled, "{lattice:?}");
        assert!(
            large.iter().all(|v| *v > 0.8 * big && *v < big),
            "{large:?}"
        );
    }
}

/// A batch epoch's learning rate cancels (module docs): on a hexagonal lattice, whose Gaussian
/// sums run pairwise, too, whatever its magnitude. A power of two gives the bits of alpha = 1;
/// any other value the same weights to rounding, down to the smallest subnormal.
#[test]
fn a_gaussians_learning_rate_cancels_on_a_hexagonal_lattice_at_any_magnitude() {
    let flat: Vec<f64> = (0..90 * 3)
        .map(|i| ((i * 37) % 101) as f64 / 10.0 - 5.0)
        .collect();
    let data = Dataset::new(&flat, 3).unwrap();
    let run = |alpha: f64| {
        let mut som = Som::<f64>::new(
            Lattice::hexagonal(3, 4).unwrap(),
            3,
            gaussian(alpha, 1.2).into(),
        )
        .unwrap();
        som.init_pca(&data).unwrap();
        som.batch_epoch(&data, 0).unwrap();
        som.weights_flat().into_owned()
    };
    let reference = run(1.0);
    for alpha in [
        2f64.powi(-1074),
        2f64.powi(-1060),
        2f64.powi(-1000),
        2f64.powi(900),
    ] {
        assert_eq!(run(alpha), reference, "alpha {alpha:e}");
    }
    for alpha in [4.9e-322, 1e-310, 3e-300, 0.3, 1e300] {
        let w = run(alpha);
        assert!(
            w.iter()
                .zip(&reference)
                .all(|(a, b)| (a - b).abs() <= 1e-13),
            "alpha {alpha:e}: {w:?} vs {reference:?}"
        );
    }
}

/// `quantize_all` (its filter centred on the codebook's mean) against `best_matching_unit`
/// sample by sample.
fn assert_quantize_all_is_direct<T: Float>(som: &Som<T>, flat: &[T]) {
    let data = Dataset::new(flat, som.dim()).unwrap();
    let fast = som.quantize_all(&data).unwrap();
    for (i, x) in data.samples().enumerate() {
        assert_eq!(fast[i], som.best_matching_unit(x).unwrap(), "sample {i}");
    }
}

/// A codebook near 0 and data at offsets of 1e4 (f32) and 1e8 (f64) from it, with near ties;
/// then codebooks and data spread over the whole range of the float type.
#[test]
fn quantize_all_is_direct_for_codebooks_far_from_their_data() {
    let (units, dim) = (12usize, 5usize);
    let lattice = || Lattice::rectangular(3, 4).unwrap();
    let w: Vec<f64> = (0..units * dim)
        .map(|i| ((i * 7919) % 23) as f64 * 0.125 - 1.5)
        .collect();
    let mut x: Vec<f64> = (0..800 * dim)
        .map(|i| ((i * 104_729) % 31) as f64 * 0.0625)
        .collect();
    for offset in [1e4, -1e4, 1e8] {
        let shifted: Vec<f64> = x.iter().map(|v| v + offset).collect();
        let som = Som::<f64>::with_weights(lattice(), dim, gaussian(0.5, 1.0).into(), &w).unwrap();
        assert_quantize_all_is_direct(&som, &shifted);
        if offset.abs() <= 1e4 {
            let w32: Vec<f32> = w.iter().map(|v| *v as f32).collect();
            let x32: Vec<f32> = shifted.iter().map(|v| *v as f32).collect();
            let som =
                Som::<f32>::with_weights(lattice(), dim, gaussian(0.5, 1.0).into(), &w32).unwrap();
            assert_quantize_all_is_direct(&som, &x32);
        }
    }
    // Samples half way between units at 1e8: the direct kernel's rounding decides.
    x.clear();
    for i in 0..300 {
        let (a, b) = ((i * 5) % units, (i * 11 + 1) % units);
        x.extend((0..dim).map(|k| 1e8 + (w[a * dim + k] + w[b * dim + k]) / 2.0));
    }
    let moved: Vec<f64> = w.iter().map(|v| v + 1e8).collect();
    let som = Som::<f64>::with_weights(lattice(), dim, gaussian(0.5, 1.0).into(), &moved).unwrap();
    assert_quantize_all_is_direct(&som, &x);
    // The whole range: centred values and norms overflow, the filter steps aside.
    let wide = |top: f64| -> Vec<f64> {
        (0..units * dim)
            .map(|i| top * (((i * 37) % 19) as f64 / 9.0 - 1.0))
            .collect()
    };
    let som = Som::<f64>::with_weights(lattice(), dim, gaussian(0.5, 1.0).into(), &wide(f64::MAX))
        .unwrap();
    let xs: Vec<f64> = wide(f64::MAX).iter().map(|v| -v * 0.75).collect();
    assert_quantize_all_is_direct(&som, &xs);
    let top32 = f64::from(f32::MAX);
    let w32: Vec<f32> = wide(top32).iter().map(|v| *v as f32).collect();
    let x32: Vec<f32> = wide(top32).iter().map(|v| (-v * 0.75) as f32).collect();
    let som = Som::<f32>::with_weights(lattice(), dim, gaussian(0.5, 1.0).into(), &w32).unwrap();
    assert_quantize_all_is_direct(&som, &x32);
}

/// 65,536 samples fill one block of winners exactly; 65,537 leave one sample for a second. Each
/// unit's sums and counts are those of the samples whose direct winner it is, for every thread
/// count.
#[test]
fn accumulating_one_sample_past_a_block_of_winners_sums_the_direct_winners() {
    let dim = 3;
    let w: Vec<f32> = (0..4 * dim)
        .map(|i| 1e4 + ((i * 13) % 7) as f32 * 0.5)
        .collect();
    let som = Som::<f32>::with_weights(
        Lattice::rectangular(2, 2).unwrap(),
        dim,
        gaussian(0.5, 1.0).into(),
        &w,
    )
    .unwrap();
    for n in [65_536usize, 65_537] {
        let flat: Vec<f32> = (0..n * dim)
            .map(|i| 1e4 + ((i * 2_654_435_761) % 1_000) as f32 * 0.004)
            .collect();
        let data = Dataset::new(&flat, dim).unwrap();
        let scale = FixedPointScale::from_data(&data);
        // The samples grouped by direct winner: one accumulation per group.
        let mut groups = vec![Vec::new(); som.n_units()];
        for x in data.samples() {
            groups[som.best_matching_unit(x).unwrap()].extend_from_slice(x);
        }
        let mut expected = BatchAccumulator::new(&som, scale.clone()).unwrap();
        for g in groups.iter().filter(|g| !g.is_empty()) {
            expected
                .accumulate(&som, &Dataset::new(g, dim).unwrap())
                .unwrap();
        }
        let run = || {
            let mut acc = BatchAccumulator::new(&som, scale.clone()).unwrap();
            acc.accumulate(&som, &data).unwrap();
            acc
        };
        assert_eq!(run(), expected, "{n} samples");
        #[cfg(feature = "parallel")]
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            assert_eq!(
                pool.install(run),
                expected,
                "{n} samples, {threads} threads"
            );
        }
    }
}

/// One winner, unit 0 of a 1 x 40 lattice, its sample at 1.7; sigma such that unit 39's h is
/// about 1.4e-322, a subnormal of five bits. Every unit whose weighted count is positive moves
/// to 1.7, that unit too (it went to 1.714), on the separable and on the pairwise path.
#[test]
fn a_unit_whose_h_is_subnormal_moves_to_the_mean_not_near_it() {
    let sigma = (39.0f64 * 39.0 / (2.0 * 740.5)).sqrt();
    let w: Vec<f64> = (0..40).map(|i| 1.7 + 100.0 * i as f64).collect();
    let data = Dataset::new(&[1.7f64], 1).unwrap();
    for lattice in [Lattice::rectangular(1, 40), Lattice::hexagonal(1, 40)] {
        let lattice = lattice.unwrap();
        let n = gaussian(0.5, sigma);
        assert!(n.kernel(0)(39.0 * 39.0) > 0.0 && n.kernel(0)(39.0 * 39.0) < 1e-321);
        let mut som = Som::<f64>::with_weights(lattice, 1, n.into(), &w).unwrap();
        som.batch_epoch(&data, 0).unwrap();
        let got = som.weights_flat();
        for (j, v) in got.iter().enumerate() {
            assert!((v - 1.7).abs() <= 4e-16, "{lattice:?} unit {j}: {v}");
        }
    }
}
