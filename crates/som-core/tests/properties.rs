//! Invariants over random inputs.

use proptest::prelude::*;
use som_core::{
    BatchAccumulator, Boundary, Dataset, Distance, FixedPointScale, Gaussian, Lattice, Linear, Som,
    Topology, Touzet,
};
use somrl_traits::Constant;

fn lattice_strategy() -> impl Strategy<Value = Lattice> {
    (1usize..7, 1usize..7, any::<bool>(), any::<bool>()).prop_map(|(r, c, hex, torus)| {
        let rows = if hex && torus { r.div_ceil(2) * 2 } else { r };
        Lattice::new(
            rows,
            c,
            if hex {
                Topology::Hexagonal
            } else {
                Topology::Rectangular
            },
            if torus {
                Boundary::Toroidal
            } else {
                Boundary::Planar
            },
        )
        .unwrap()
    })
}

/// Dimensions below one chunk of 16 (rows stored unpadded) and above it (rows padded).
fn map_and_sample() -> impl Strategy<Value = (Lattice, usize, Vec<f64>, Vec<f64>)> {
    (lattice_strategy(), prop_oneof![1usize..9, 15usize..40]).prop_flat_map(|(l, dim)| {
        (
            Just(l),
            Just(dim),
            prop::collection::vec(-100.0f64..100.0, l.n_units() * dim),
            prop::collection::vec(-100.0f64..100.0, dim),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The best-matching unit is the unit nearest by brute force, for every distance.
    #[test]
    fn bmu_is_the_brute_force_nearest_unit((lattice, dim, w, x) in map_and_sample(),
                                           which in 0usize..4) {
        let distance = [Distance::Euclidean, Distance::Manhattan, Distance::Chebyshev,
                        Distance::Cosine][which];
        let som = Som::<f64>::with_weights(lattice, dim, Touzet::default().into(), &w)
            .unwrap()
            .with_distance(distance);
        let c = som.best_matching_unit(&x).unwrap();
        let d = |j: usize| distance.between(&x, som.unit_weights(j).unwrap());
        for j in 0..som.n_units() {
            prop_assert!(d(c) <= d(j) + 1e-9 * d(j).abs().max(1.0), "unit {j} is nearer than {c}");
        }
        let (b1, b2) = som.best_two_units(&x).unwrap();
        prop_assert_eq!(b1, c);
        if som.n_units() > 1 {
            let b2 = b2.unwrap();
            prop_assert_ne!(b2, c);
            for j in (0..som.n_units()).filter(|j| *j != c) {
                prop_assert!(d(b2) <= d(j) + 1e-9 * d(j).abs().max(1.0));
            }
        } else {
            prop_assert!(b2.is_none());
        }
    }

    /// f32 maps (the vector kernels, padded rows from dimension 16 on): `best_matching_unit` is
    /// the first of `best_two_units`, `step` returns it, and `train_ordered` (which fuses each
    /// update with the next winner search) gives exactly the weights of `step` in turn.
    #[test]
    fn f32_winners_and_fused_training_agree((lattice, dim, w, x) in map_and_sample()) {
        let w32: Vec<f32> = w.iter().map(|v| *v as f32).collect();
        let x32: Vec<f32> = x.iter().map(|v| *v as f32).collect();
        let y32: Vec<f32> = x32.iter().rev().map(|v| v * 0.5).collect();
        let g = Gaussian::minisom(1.0, 0.5, 6).unwrap();
        let som = Som::<f32>::with_weights(lattice, dim, g.into(), &w32).unwrap();
        let c = som.best_matching_unit(&x32).unwrap();
        let d = |j: usize| -> f64 {
            let wj = som.unit_weights(j).unwrap();
            x32.iter().zip(wj).map(|(a, b)| f64::from(a - b).powi(2)).sum()
        };
        for j in 0..som.n_units() {
            prop_assert!(d(c) <= d(j) * (1.0 + 1e-5) + 1e-6, "unit {j} is nearer than {c}");
        }
        prop_assert_eq!(som.best_two_units(&x32).unwrap().0, c);
        let flat: Vec<f32> = x32.iter().chain(&y32).copied().collect();
        let data = Dataset::new(&flat, dim).unwrap();
        let mut stepped = som.clone();
        prop_assert_eq!(stepped.step(&x32, 0).unwrap(), c);
        for t in 1..6u64 {
            stepped.step(data.sample(t as usize % 2), t).unwrap();
        }
        let mut trained = som.clone();
        trained.train_ordered(&data, 6).unwrap();
        prop_assert_eq!(trained.weights_flat(), stepped.weights_flat());
    }

    /// With 0 < h <= 1 an online step moves every updated unit toward the sample, never past it.
    #[test]
    fn an_online_step_moves_toward_the_sample_and_never_past((lattice, dim, w, x) in map_and_sample(),
                                                             alpha in 0.01f64..1.0,
                                                             sigma in 0.0f64..4.0,
                                                             t in 0u64..1000) {
        let g = Gaussian::new(Constant::new(alpha).unwrap(), Constant::new(sigma).unwrap());
        let mut som = Som::<f64, _>::with_weights(lattice, dim, g, &w).unwrap();
        som.step(&x, t).unwrap();
        for j in 0..som.n_units() {
            let before = &w[j * dim..(j + 1) * dim];
            let after = som.unit_weights(j).unwrap();
            for k in 0..dim {
                let (b, a, s) = (before[k], after[k], x[k]);
                // a lies between b and s (inclusive): moved toward, not past.
                prop_assert!((a - b) * (s - b) >= -1e-12, "moved away: {b} -> {a}, sample {s}");
                prop_assert!((a - s).abs() <= (b - s).abs() + 1e-12, "past the sample");
            }
        }
    }

    /// The VSAM linear neighbourhood, clamped, keeps the same property.
    #[test]
    fn the_clamped_linear_neighborhood_never_overshoots((lattice, dim, w, x) in map_and_sample(),
                                                        alpha0 in 0.01f64..1.0, d0 in 1.0f64..6.0) {
        let n = Linear::vsam(alpha0, d0, 50).unwrap().clamped();
        let mut som = Som::<f64, _>::with_weights(lattice, dim, n, &w).unwrap();
        som.step(&x, 0).unwrap();
        for j in 0..som.n_units() {
            for k in 0..dim {
                let (b, a, s) = (w[j * dim + k], som.unit_weights(j).unwrap()[k], x[k]);
                prop_assert!((a - s).abs() <= (b - s).abs() + 1e-12);
            }
        }
    }

    /// Batch training over the data split into 1, 2 or 7 parts, merged, gives identical weights.
    #[test]
    fn batch_training_is_identical_for_any_split(lattice in lattice_strategy(), dim in 1usize..6,
                                                 n in 7usize..80, seed in any::<u64>()) {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let flat: Vec<f32> = (0..n * dim).map(|_| rng.random_range(-50.0f32..50.0)).collect();
        let data = Dataset::new(&flat, dim).unwrap();
        let g = Gaussian::new(Constant::new(0.5).unwrap(), Constant::new(1.2).unwrap());
        let mut base = Som::<f32, _>::new(lattice, dim, g).unwrap();
        base.init_random_samples(&data, &mut rng).unwrap();
        let scale = FixedPointScale::from_data(&data);
        let mut results = Vec::new();
        for parts in [1usize, 2, 7] {
            let mut som = base.clone();
            for epoch in 0..3 {
                let mut total = BatchAccumulator::new(&som, scale.clone()).unwrap();
                // Merge in reverse order, to show that the order does not matter either.
                for part in data.split(parts).unwrap().iter().rev() {
                    let mut acc = BatchAccumulator::new(&som, scale.clone()).unwrap();
                    acc.accumulate(&som, part).unwrap();
                    total.merge(&acc).unwrap();
                }
                prop_assert_eq!(total.n_samples(), n as u64);
                som.apply_batch(&total, epoch).unwrap();
            }
            results.push(som.weights_flat().iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        }
        prop_assert_eq!(&results[0], &results[1]);
        prop_assert_eq!(&results[0], &results[2]);
        let mut whole = base.clone();
        whole.train_batch(&data, 3).unwrap();
        let whole: Vec<u32> = whole.weights_flat().iter().map(|v| v.to_bits()).collect();
        prop_assert_eq!(&results[0], &whole);
    }

    /// Lattice distances are symmetric, zero only on the diagonal, and neighbours are at 1.
    #[test]
    fn lattice_distances_are_a_metric_on_units(lattice in lattice_strategy()) {
        for a in 0..lattice.n_units() {
            prop_assert_eq!(lattice.squared_distance(a, a), 0.0);
            for n in lattice.neighbors(a) {
                prop_assert_eq!(lattice.squared_distance(a, n), 1.0);
            }
            for b in 0..lattice.n_units() {
                prop_assert_eq!(lattice.squared_distance(a, b), lattice.squared_distance(b, a));
                if a != b {
                    prop_assert!(lattice.squared_distance(a, b) > 0.0);
                }
            }
        }
    }
}
