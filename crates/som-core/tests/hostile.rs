//! Inputs a careless or hostile user gives: values near the float type's limits, radii that
//! underflow, lattices with sides beyond 2^31, crafted accumulator parts, PCA on huge
//! dimensions. Each call gives finite results or a typed error that leaves the map unchanged.

use som_core::{
    BatchAccumulator, Dataset, Error, FixedPointScale, Float, Gaussian, Lattice, Linear,
    MexicanHat, Neighborhood, Som,
};
use somrl_traits::{Constant, Exponential};

fn gaussian(alpha: f64, sigma: f64) -> Gaussian {
    Gaussian::new(
        Constant::new(alpha).unwrap().into(),
        Constant::new(sigma).unwrap().into(),
    )
}

fn all_finite<T: Float, N>(som: &Som<T, N>) -> bool {
    som.weights_flat().iter().all(|v| v.is_finite_value())
}

/// A step either keeps every weight finite or fails and changes nothing.
fn step_is_finite_or_refused<T: Float>(som: &mut Som<T>, x: &[T], t: u64) {
    let before = som.weights_flat().into_owned();
    match som.step(x, t) {
        Ok(_) => assert!(
            all_finite(som),
            "a step from finite values made {:?}",
            som.weights_flat()
        ),
        Err(e) => {
            assert!(matches!(e, Error::NonFiniteUpdate { .. }), "{e}");
            assert_eq!(
                som.weights_flat()[..],
                before[..],
                "a refused step changed the map"
            );
        }
    }
}

#[test]
fn f64_steps_toward_the_extremes_never_make_nan() {
    let big = f64::MAX;
    for start in [0.0, 1.0, -big / 2.0, big] {
        let mut som = Som::<f64>::with_weights(
            Lattice::rectangular(2, 2).unwrap(),
            2,
            gaussian(0.5, 1.0).into(),
            &[start; 8],
        )
        .unwrap();
        for t in 0..20 {
            let x = if t % 2 == 0 { [big, -big] } else { [-big, big] };
            step_is_finite_or_refused(&mut som, &x, t);
        }
        assert!(all_finite(&som));
    }
}

#[test]
fn f32_steps_toward_3e38_never_make_inf_also_in_training() {
    let mut som = Som::<f32>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        gaussian(0.9, 2.0).into(),
    )
    .unwrap();
    som.set_weights(&[-3e38f32; 18]).unwrap();
    for t in 0..10 {
        step_is_finite_or_refused(&mut som, &[3e38, -3e38], t);
    }
    // The fused training path: it stops at the first refused step, the earlier ones applied.
    let flat = [3e38f32, -3e38, -3e38, 3e38, 1.0, 2.0];
    let data = Dataset::new(&flat, 2).unwrap();
    let mut trained = Som::<f32>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        gaussian(0.9, 2.0).into(),
    )
    .unwrap();
    trained.set_weights(&[-3e38f32; 18]).unwrap();
    let result = trained.train_ordered(&data, 60);
    assert!(all_finite(&trained), "{result:?}");
}

#[test]
fn an_update_with_an_enormous_h_is_refused_and_changes_nothing() {
    // A custom neighbourhood may return any h; h = 1e300 overflows.
    struct Huge;
    impl Neighborhood for Huge {
        fn kernel(&self, _: u64) -> impl Fn(f64) -> f64 {
            |d2| if d2 == 0.0 { 1e300 } else { 0.0 }
        }
    }
    let mut som =
        Som::<f64, Huge>::with_weights(Lattice::rectangular(1, 2).unwrap(), 1, Huge, &[0.0, 5.0])
            .unwrap();
    assert!(matches!(
        som.step(&[1e10], 0),
        Err(Error::NonFiniteUpdate { unit: 1, .. })
    ));
    assert_eq!(som.weights_flat()[..], [0.0, 5.0]);
    // A small one is fine, and its result is exactly w + h (x - w).
    som.step(&[-1.0], 0).unwrap();
    assert_eq!(som.weights_flat()[..], [-1e300, 5.0]);
}

#[test]
fn a_linear_radius_whose_inverse_overflows_moves_the_winner_only() {
    let n = Linear::new(Constant::new(0.5).unwrap(), Constant::new(1e-310).unwrap());
    {
        let h = n.kernel(0);
        assert_eq!(h(0.0), 0.5, "the N_c = 0 limit, not inf");
        assert_eq!(h(1.0), 0.0);
    }
    let mut som =
        Som::with_weights(Lattice::rectangular(1, 2).unwrap(), 1, n, &[0.0f64, 4.0]).unwrap();
    som.step(&[1.0], 0).unwrap();
    assert_eq!(som.weights_flat()[..], [0.5, 4.0]);
}

#[test]
fn init_uniform_over_data_spanning_the_whole_range_is_finite() {
    use rand::SeedableRng;
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let flat = [1e308f64, -1e308, -1e308, 1e308, f64::MAX, -f64::MAX];
    let mut som = Som::<f64>::new(
        Lattice::rectangular(4, 4).unwrap(),
        2,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    som.init_uniform(&Dataset::new(&flat, 2).unwrap(), &mut rng)
        .unwrap();
    assert!(all_finite(&som), "{:?}", som.weights_flat());
    let flat32 = [f32::MAX, -f32::MAX];
    let mut s32 = Som::<f32>::new(
        Lattice::rectangular(4, 4).unwrap(),
        1,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    s32.init_uniform(&Dataset::new(&flat32, 1).unwrap(), &mut rng)
        .unwrap();
    assert!(all_finite(&s32), "{:?}", s32.weights_flat());
}

#[test]
fn init_pca_over_data_at_1e300_is_finite_or_refused() {
    let flat = [
        1e300f64, -1e300, -1e300, 1e300, 1e300, 1e300, 0.0, 0.0, -5e299, 3e299,
    ];
    let data = Dataset::new(&flat, 2).unwrap();
    let mut som = Som::<f64>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    som.init_pca(&data).unwrap();
    assert!(all_finite(&som), "{:?}", som.weights_flat());
    som.init_pca_subspace(&data, 30).unwrap();
    assert!(all_finite(&som), "{:?}", som.weights_flat());
    // f32 data across its whole range: the plane reaches beyond f32::MAX, so it is refused.
    let flat32 = [3e38f32, -3e38, -3e38, 3e38, 3e38, 3e38, -3e38, -3e38];
    let mut s32 = Som::<f32>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    let before = s32.weights_flat().into_owned();
    match s32.init_pca(&Dataset::new(&flat32, 2).unwrap()) {
        Ok(()) => assert!(all_finite(&s32)),
        Err(e) => {
            assert!(matches!(e, Error::NonFiniteUpdate { .. }), "{e}");
            assert_eq!(s32.weights_flat()[..], before[..]);
        }
    }
}

#[test]
fn a_sigma_whose_square_underflows_moves_the_winner_alone_online() {
    // Exponential::new(2.0, 100.0) is 2e-162 at step 37,361: 2 sigma^2 underflows there.
    let sigma = Exponential::new(2.0, 100.0).unwrap();
    let g = Gaussian::new(Constant::new(0.5).unwrap(), sigma);
    let h = g.kernel(40_000);
    assert_eq!(h(0.0), 0.5);
    assert_eq!(h(1.0), 0.0);
    let hat = MexicanHat::new(Constant::new(0.5).unwrap(), sigma);
    assert_eq!(hat.kernel(40_000)(0.0), 0.5);
    assert_eq!(hat.kernel(40_000)(1.0), 0.0);
    // sigma^2 subnormal but not 0: d^2 / sigma^2 overflows, the hat must still be 0, not NaN.
    let thin = MexicanHat::new(Constant::new(0.5).unwrap(), Constant::new(1e-160).unwrap());
    assert_eq!(thin.kernel(0)(1.0), 0.0);
    assert_eq!(thin.kernel(0)(0.0), 0.5);
    for lattice in [
        Lattice::rectangular(3, 3).unwrap(),
        Lattice::hexagonal(3, 3).unwrap(),
    ] {
        let mut som = Som::with_weights(lattice, 1, g.clone(), &[0.0f64; 9]).unwrap();
        som.step(&[2.0], 40_000).unwrap();
        let w = som.weights_flat();
        assert_eq!(w[0], 1.0, "the winner moves half way");
        assert!(w[1..].iter().all(|v| *v == 0.0), "{w:?}");
    }
}

#[test]
fn a_sigma_whose_square_underflows_is_sigma_zero_in_batch_training() {
    let flat: Vec<f64> = (0..40).map(|i| (i as f64 * 0.61).sin() * 4.0).collect();
    let data = Dataset::new(&flat, 2).unwrap();
    let l = Lattice::rectangular(3, 3).unwrap();
    let w: Vec<f64> = (0..18).map(|i| (i as f64 * 0.37).cos() * 3.0).collect();
    let mut zero = Som::<f64>::with_weights(l, 2, gaussian(0.5, 0.0).into(), &w).unwrap();
    let mut tiny = Som::<f64>::with_weights(l, 2, gaussian(0.5, 1e-170).into(), &w).unwrap();
    zero.batch_epoch(&data, 0).unwrap();
    tiny.batch_epoch(&data, 0).unwrap();
    assert_eq!(tiny.weights_flat(), zero.weights_flat());
    assert_ne!(tiny.weights_flat()[..], w[..], "the winners moved");
}

#[test]
fn lattice_distances_stay_exact_beyond_2_to_the_31_units_a_side() {
    let side = 1usize << 32;
    let l = Lattice::rectangular(1, side).unwrap();
    let far = ((side - 1) as f64).powi(2);
    assert_eq!(l.squared_distance(0, side - 1), far);
    assert_eq!(l.squared_distance(side - 1, 0), far);
    let tall = Lattice::rectangular(side, 1).unwrap();
    assert_eq!(tall.squared_distance(0, side - 1), far);
    let half = 1usize << 31;
    let torus = Lattice::new(
        2,
        half,
        som_core::Topology::Rectangular,
        som_core::Boundary::Toroidal,
    )
    .unwrap();
    assert_eq!(
        torus.squared_distance(0, half / 2),
        ((half / 2) as f64).powi(2)
    );
    let hex = Lattice::new(
        2,
        half,
        som_core::Topology::Hexagonal,
        som_core::Boundary::Planar,
    )
    .unwrap();
    let d = hex.squared_distance(0, half - 1);
    assert!(
        d > 0.0 && (d - ((half - 1) as f64).powi(2)).abs() <= 1e-6 * d,
        "{d}"
    );
    let hex_torus = Lattice::new(
        2,
        half,
        som_core::Topology::Hexagonal,
        som_core::Boundary::Toroidal,
    )
    .unwrap();
    assert_eq!(
        hex_torus.squared_distance(0, half - 1),
        1.0,
        "neighbours across the seam"
    );
}

#[test]
fn accumulator_counts_that_overflow_are_refused() {
    let som = Som::<f64>::new(
        Lattice::rectangular(1, 2).unwrap(),
        1,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    let scale = FixedPointScale::from_max_abs(&[1.0]).unwrap();
    let err = BatchAccumulator::from_raw_parts(&som, scale.clone(), vec![0, 0], vec![u64::MAX, 2])
        .unwrap_err();
    assert!(err.to_string().contains("2^64"), "{err}");
    let mut a =
        BatchAccumulator::from_raw_parts(&som, scale.clone(), vec![0, 0], vec![u64::MAX - 1, 0])
            .unwrap();
    let b = BatchAccumulator::from_raw_parts(&som, scale, vec![0, 0], vec![0, 2]).unwrap();
    let before = a.clone();
    assert!(a.merge(&b).is_err(), "the total would overflow");
    assert_eq!(a, before);
    assert_eq!(a.n_samples(), u64::MAX - 1);
}

#[test]
fn crafted_sums_whose_mean_overflows_f32_are_refused_by_apply_batch() {
    let mut som = Som::<f32>::new(
        Lattice::rectangular(1, 2).unwrap(),
        1,
        gaussian(0.5, 0.0).into(),
    )
    .unwrap();
    // A grid for values up to 1e30: i128::MAX on it is about 4.6e49, beyond f32.
    let scale = FixedPointScale::from_max_abs(&[1e30]).unwrap();
    let acc =
        BatchAccumulator::from_raw_parts(&som, scale, vec![i128::MAX, 0], vec![1, 0]).unwrap();
    let err = som.apply_batch(&acc, 0).unwrap_err();
    assert!(
        matches!(err, Error::NonFiniteUpdate { unit: 0, .. }),
        "{err}"
    );
    assert_eq!(som.weights_flat()[..], [0.0, 0.0], "the map is unchanged");
}

/// Several units' means overflow: the error names the first of them in unit order (and its
/// first failing component) for any thread count, and the map stays as it was. The update
/// runs its rows over the threads, so this pins the order of its report.
#[test]
fn the_first_overflowing_unit_is_reported_for_any_thread_count() {
    let (side, dim) = (12usize, 3usize);
    let units = side * side;
    let som = Som::<f32>::new(
        Lattice::rectangular(side, side).unwrap(),
        dim,
        gaussian(0.5, 0.0).into(),
    )
    .unwrap();
    let scale = FixedPointScale::from_max_abs(&[1e30; 3]).unwrap();
    let mut sums = vec![0i128; units * dim];
    // Units 37, 38 and 140 overflow f32 (i128::MAX on this grid is about 4.6e49); unit 37 in
    // its component 2 only, the others in every component.
    sums[37 * dim + 2] = i128::MAX;
    for k in [38usize, 140] {
        sums[k * dim..(k + 1) * dim].fill(i128::MAX);
    }
    let counts = vec![1u64; units];
    let acc = BatchAccumulator::from_raw_parts(&som, scale, sums, counts).unwrap();
    for threads in [1usize, 2, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut s = som.clone();
        let err = pool.install(|| s.apply_batch(&acc, 0)).unwrap_err();
        assert!(
            matches!(
                err,
                Error::NonFiniteUpdate {
                    unit: 37,
                    index: 2,
                    ..
                }
            ),
            "{threads} threads: {err}"
        );
        assert_eq!(s.weights_flat(), som.weights_flat(), "the map is unchanged");
    }
}

/// A bubble neighbourhood on a 1024 x 1024 map whose every unit won something needs a table of
/// 2^40 values of h (8 TiB): a typed error, not an aborted process (the table was reserved
/// with `Vec::with_capacity`), and the map unchanged.
#[test]
fn a_pairwise_table_beyond_memory_is_refused() {
    let side = 1024usize;
    let units = side * side;
    let som = Som::<f32, _>::new(
        Lattice::rectangular(side, side).unwrap(),
        1,
        som_core::Bubble::new(Constant::new(0.5).unwrap(), Constant::new(2.0).unwrap()),
    )
    .unwrap();
    let scale = FixedPointScale::from_max_abs(&[1.0]).unwrap();
    let acc =
        BatchAccumulator::from_raw_parts(&som, scale, vec![0; units], vec![1; units]).unwrap();
    let mut s = som.clone();
    let err = s.apply_batch(&acc, 0).unwrap_err();
    assert!(
        matches!(err, Error::NeighborhoodTableTooLarge { units: u, hits: h } if u == units && h == units),
        "{err}"
    );
    assert_eq!(s.weights_flat(), som.weights_flat(), "the map is unchanged");
}

#[test]
fn exact_pca_on_a_huge_dimension_is_refused_before_allocating() {
    let dim = 1usize << 20;
    let mut som = Som::<f32>::new(
        Lattice::rectangular(1, 2).unwrap(),
        dim,
        gaussian(0.5, 1.0).into(),
    )
    .unwrap();
    let flat: Vec<f32> = (0..2 * dim).map(|i| (i % 7) as f32).collect();
    let data = Dataset::new(&flat, dim).unwrap();
    let err = som.init_pca(&data).unwrap_err();
    assert!(err.to_string().contains("PCA_MAX_DIM"), "{err}");
    // The scalable method handles it: O(n dim) per iteration.
    som.init_pca_subspace(&data, 3).unwrap();
    assert!(all_finite(&som));
    assert!(som.init_pca_subspace(&data, 0).is_err());
    assert!(som.init_pca_subspace(&data, usize::MAX).is_err());
}

#[test]
fn subspace_pca_agrees_with_the_exact_pca() {
    // Five dimensions with clearly separated variances (9, 4, 1, 0.25, 0.01), rotated.
    let mut s = 99u64;
    let mut uniform = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let scales = [3.0, 2.0, 1.0, 0.5, 0.1];
    let mut flat = Vec::new();
    for _ in 0..500 {
        let z: Vec<f64> = scales.iter().map(|k| k * uniform() * 3.4).collect();
        // A fixed rotation mixing the axes, plus an offset of 1e4.
        for i in 0..5 {
            let v: f64 = (0..5)
                .map(|j| z[j] * ((i * 5 + j) as f64 * 0.7).cos())
                .sum();
            flat.push(1e4 + v);
        }
    }
    let data = Dataset::new(&flat, 5).unwrap();
    for (rows, cols) in [(5, 4), (1, 6), (3, 1)] {
        let l = Lattice::rectangular(rows, cols).unwrap();
        let mut exact = Som::<f64>::new(l, 5, gaussian(0.5, 1.0).into()).unwrap();
        exact.init_pca(&data).unwrap();
        let mut power = exact.clone();
        power.init_zeros();
        power.init_pca_subspace(&data, 200).unwrap();
        for (a, b) in exact.weights_flat().iter().zip(power.weights_flat().iter()) {
            assert!((a - b).abs() < 1e-8, "{a} against {b}");
        }
    }
}
