//! Batch training's winners are the direct winners: the unit `best_matching_unit` returns (the
//! direct sum of squared differences, ties to the lowest index) for every sample, whatever the
//! offset of the data from zero, in `f32` and `f64`.

use proptest::prelude::*;
use som_core::{BatchAccumulator, Dataset, FixedPointScale, Float, Gaussian, Lattice, Som};
use somrl_traits::Constant;

fn gaussian() -> Gaussian {
    Gaussian::new(
        Constant::new(0.5).unwrap().into(),
        Constant::new(1.0).unwrap().into(),
    )
}

/// The accumulator's counts and sums against those of the direct winners.
fn assert_batch_winners_are_direct<T: Float>(som: &Som<T>, data: &Dataset<'_, T>) {
    let (acc, direct) = assert_batch_counts_are_direct(som, data);
    // The same winners, not only the same counts: each sample alone goes to its direct winner.
    for (i, x) in data.samples().enumerate().take(200) {
        let single = Dataset::new(x, som.dim()).unwrap();
        let mut a = BatchAccumulator::new(som, acc.scale().clone()).unwrap();
        a.accumulate(som, &single).unwrap();
        assert_eq!(a.counts()[direct[i]], 1, "sample {i}");
    }
}

/// The accumulator's counts against those of the direct winners, and `quantize_all` against
/// `best_matching_unit` sample by sample; the accumulator and the winners.
fn assert_batch_counts_are_direct<T: Float>(
    som: &Som<T>,
    data: &Dataset<'_, T>,
) -> (BatchAccumulator, Vec<usize>) {
    let mut acc = BatchAccumulator::new(som, FixedPointScale::from_data(data)).unwrap();
    acc.accumulate(som, data).unwrap();
    let direct = som.quantize_all(data).unwrap();
    let mut counts = vec![0u64; som.n_units()];
    for (i, &c) in direct.iter().enumerate() {
        counts[c] += 1;
        assert_eq!(c, som.best_matching_unit(data.sample(i)).unwrap());
    }
    assert_eq!(
        acc.counts(),
        &counts[..],
        "batch counts against the direct winners"
    );
    (acc, direct)
}

#[test]
fn the_minimal_f32_case_goes_to_the_nearer_unit() {
    let som = Som::<f32>::with_weights(
        Lattice::rectangular(1, 2).unwrap(),
        1,
        gaussian().into(),
        &[10001.5, 9999.0],
    )
    .unwrap();
    let x = [10000.0f32];
    assert_eq!(som.best_matching_unit(&x).unwrap(), 1);
    let data = Dataset::new(&x, 1).unwrap();
    let mut acc = BatchAccumulator::new(&som, FixedPointScale::from_data(&data)).unwrap();
    acc.accumulate(&som, &data).unwrap();
    assert_eq!(acc.counts(), &[0, 1]);
}

#[test]
fn sonar_like_f32_data_at_an_offset_of_1000_gets_direct_winners() {
    // 20 x 20 units, dimension 8, values in 1000..1001: the 64% wrong case.
    let (units, dim) = (400, 8);
    let mut s = 12345u64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 33) as f64 / (1u64 << 31) as f64) as f32
    };
    let w: Vec<f32> = (0..units * dim).map(|_| 1000.0 + next()).collect();
    let x: Vec<f32> = (0..2000 * dim).map(|_| 1000.0 + next()).collect();
    let som = Som::<f32>::with_weights(
        Lattice::rectangular(20, 20).unwrap(),
        dim,
        gaussian().into(),
        &w,
    )
    .unwrap();
    assert_batch_winners_are_direct(&som, &Dataset::new(&x, dim).unwrap());
}

#[test]
fn values_near_the_largest_float_fall_back_to_the_direct_scan() {
    let w = [3e38f32, -3e38, 1.0, 2.0];
    let som = Som::<f32>::with_weights(
        Lattice::rectangular(2, 1).unwrap(),
        2,
        gaussian().into(),
        &w,
    )
    .unwrap();
    let x = [3e38f32, -3e38, 2e38, 1.0, -1.0, 0.5];
    assert_batch_winners_are_direct(&som, &Dataset::new(&x, 2).unwrap());
}

/// Units and samples at `offset`, on a coarse grid (`step`) so that ties are frequent: duplicate
/// units, duplicate samples, samples half way between units.
fn map_and_data(
    offset: f64,
) -> impl Strategy<Value = (usize, usize, usize, Vec<f64>, Vec<f64>, f64)> {
    (
        1usize..5,
        1usize..5,
        1usize..5,
        1usize..40,
        prop_oneof![Just(0.5f64), Just(1e-3), Just(7.25)],
    )
        .prop_flat_map(move |(rows, cols, dim, n, step)| {
            let w = proptest::collection::vec(-8i32..8, rows * cols * dim);
            let x = proptest::collection::vec(-9i32..9, n * dim);
            (Just(rows), Just(cols), Just(dim), w, x, Just(step)).prop_map(
                move |(r, c, d, w, x, step)| {
                    let f = |v: Vec<i32>| v.into_iter().map(|k| offset + k as f64 * step).collect();
                    (r, c, d, f(w), f(x), step)
                },
            )
        })
}

fn check<T: Float>(rows: usize, cols: usize, dim: usize, w: &[f64], x: &[f64]) {
    let w: Vec<T> = w.iter().map(|v| T::of(*v)).collect();
    let x: Vec<T> = x.iter().map(|v| T::of(*v)).collect();
    let l = Lattice::rectangular(rows, cols).unwrap();
    let som = Som::<T>::with_weights(l, dim, gaussian().into(), &w).unwrap();
    assert_batch_winners_are_direct(&som, &Dataset::new(&x, dim).unwrap());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn f32_and_f64_at_offset_0((r, c, d, w, x, _) in map_and_data(0.0)) {
        check::<f32>(r, c, d, &w, &x);
        check::<f64>(r, c, d, &w, &x);
    }

    #[test]
    fn f32_and_f64_at_offset_100((r, c, d, w, x, _) in map_and_data(100.0)) {
        check::<f32>(r, c, d, &w, &x);
        check::<f64>(r, c, d, &w, &x);
    }

    #[test]
    fn f32_and_f64_at_offset_1e4((r, c, d, w, x, _) in map_and_data(1e4)) {
        check::<f32>(r, c, d, &w, &x);
        check::<f64>(r, c, d, &w, &x);
    }

    #[test]
    fn f64_at_offset_1e8((r, c, d, w, x, _) in map_and_data(1e8)) {
        check::<f64>(r, c, d, &w, &x);
    }

    #[test]
    fn f64_at_offset_minus_1e12((r, c, d, w, x, _) in map_and_data(-1e12)) {
        check::<f64>(r, c, d, &w, &x);
    }
}

/// Samples half way between two units, nudged by a few units in the last place: the direct
/// kernel's own rounding decides, and the batch must follow it.
fn near_ties<T: Float>(dim: usize, units: usize, offset: f64, seed: u64) {
    let (w, x) = near_tie_data::<T>(dim, units, offset, seed);
    check::<T>(1, units, dim, &w, &x);
}

/// The codebook (`units` random units at `offset`) and 300 samples of [`near_ties`].
fn near_tie_data<T: Float>(
    dim: usize,
    units: usize,
    offset: f64,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let w: Vec<f64> = (0..units * dim).map(|_| offset + next()).collect();
    let mut x = Vec::new();
    for i in 0..300 {
        let (a, b) = ((i * 7) % units, (i * 13 + 1) % units);
        for k in 0..dim {
            let mid = (w[a * dim + k] + w[b * dim + k]) / 2.0;
            let nudge = (next() - 0.5) * 8.0 * T::EPSILON * (offset.abs() + 1.0);
            x.push(mid + if i % 3 == 0 { 0.0 } else { nudge });
        }
    }
    (w, x)
}

/// Every dimension from 1 to 40 with 1 to 6 units, where the matrix product takes its edge
/// paths (fewer units than its kernels' rows, dimensions around its vector widths): near ties
/// at an offset of 1e4 in a full block of 256 samples and a partial one follow the direct
/// kernel, in `f32` and `f64`.
#[test]
fn every_small_shape_follows_the_direct_kernel() {
    for dim in 1..=40usize {
        for units in 1..=6usize {
            let seed = (dim * 8 + units) as u64;
            fn one<T: Float>(dim: usize, units: usize, seed: u64) {
                let (w, x) = near_tie_data::<T>(dim, units, 1e4, seed);
                let w: Vec<T> = w.iter().map(|v| T::of(*v)).collect();
                let x: Vec<T> = x.iter().map(|v| T::of(*v)).collect();
                let l = Lattice::rectangular(1, units).unwrap();
                let som = Som::<T>::with_weights(l, dim, gaussian().into(), &w).unwrap();
                assert_batch_counts_are_direct(&som, &Dataset::new(&x, dim).unwrap());
            }
            one::<f32>(dim, units, seed);
            one::<f64>(dim, units, seed);
        }
    }
}

#[test]
fn near_ties_in_higher_dimensions_follow_the_direct_kernel() {
    for dim in [1usize, 3, 16, 17, 40, 100, 300] {
        for (units, seed) in [(2usize, 1u64), (7, 2), (30, 3)] {
            for offset in [0.0, 100.0, 1e4] {
                near_ties::<f32>(dim, units, offset, seed);
                near_ties::<f64>(dim, units, offset, seed);
            }
            near_ties::<f64>(dim, units, 1e8, seed);
        }
    }
}

/// Near ties on maps of several panels of the AVX-512 tiles (48 units a panel, the last one 16
/// or 32 wide) and several blocks of dimensions (192 a block): the winners are still the direct
/// kernel's.
#[test]
fn near_ties_across_the_products_panels_and_blocks_follow_the_direct_kernel() {
    for (dim, units, seed) in [(200usize, 50usize, 4u64), (385, 97, 5), (400, 100, 6)] {
        for offset in [0.0, 100.0, 1e4] {
            near_ties::<f32>(dim, units, offset, seed);
        }
    }
}
