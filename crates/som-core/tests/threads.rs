//! Batch training gives the same bits for every thread count (feature `parallel`).
#![cfg(feature = "parallel")]

use som_core::{Dataset, Gaussian, Lattice, Som};

#[test]
fn batch_training_is_bit_identical_for_1_2_and_4_threads() {
    let flat: Vec<f32> = (0..3000 * 7)
        .map(|i| ((i as f32 * 0.618).fract() - 0.5) * 20.0)
        .collect();
    let data = Dataset::new(&flat, 7).unwrap();
    let train = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut som = Som::<f32>::new(
                Lattice::hexagonal(6, 5).unwrap(),
                7,
                Gaussian::minisom(2.0, 1.0, 5).unwrap().into(),
            )
            .unwrap();
            som.init_pca(&data).unwrap();
            som.train_batch(&data, 5).unwrap();
            som.weights_flat()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        })
    };
    let one = train(1);
    assert_eq!(one, train(2));
    assert_eq!(one, train(4));
}

/// The rectangular lattices take the separable neighbourhood sums (spread over threads by
/// lattice row) and `quantize_all` spreads blocks of samples: neither may depend on the number
/// of threads. The data sits at an offset of 1e4, so the winners need the exact recheck.
#[test]
fn separable_batch_and_quantize_all_are_bit_identical_for_1_2_and_4_threads() {
    let flat: Vec<f32> = (0..2100 * 5)
        .map(|i| 1e4 + ((i as f32 * 0.618).fract() - 0.5) * 3.0)
        .collect();
    let data = Dataset::new(&flat, 5).unwrap();
    for torus in [false, true] {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let boundary = if torus {
                    som_core::Boundary::Toroidal
                } else {
                    som_core::Boundary::Planar
                };
                let lattice =
                    Lattice::new(7, 9, som_core::Topology::Rectangular, boundary).unwrap();
                let mut som =
                    Som::<f32>::new(lattice, 5, Gaussian::minisom(3.0, 0.5, 4).unwrap().into())
                        .unwrap();
                som.init_pca(&data).unwrap();
                som.train_batch(&data, 4).unwrap();
                let bits: Vec<u32> = som.weights_flat().iter().map(|v| v.to_bits()).collect();
                (bits, som.quantize_all(&data).unwrap())
            })
        };
        let one = run(1);
        assert_eq!(one, run(2), "torus {torus}");
        assert_eq!(one, run(4), "torus {torus}");
        let som_direct = {
            // The winners are the direct ones, sample by sample.
            let lattice = Lattice::rectangular(7, 9).unwrap();
            let mut som =
                Som::<f32>::new(lattice, 5, Gaussian::minisom(3.0, 0.5, 4).unwrap().into())
                    .unwrap();
            som.init_pca(&data).unwrap();
            som
        };
        let fast = som_direct.quantize_all(&data).unwrap();
        for (i, c) in fast.iter().enumerate() {
            assert_eq!(*c, som_direct.best_matching_unit(data.sample(i)).unwrap());
        }
    }
}

/// `quantize_all` by the other distances scans the samples in pieces over the threads: the
/// winners are each sample's `best_matching_unit`, for 1, 2 and 3 threads.
#[test]
fn quantize_all_by_any_distance_is_the_winners_for_1_2_and_3_threads() {
    let flat: Vec<f64> = (0..2300 * 4)
        .map(|i| ((i as f64 * 0.618_033).fract() - 0.5) * 6.0)
        .collect();
    let data = Dataset::new(&flat, 4).unwrap();
    for distance in [
        som_core::Distance::Manhattan,
        som_core::Distance::Chebyshev,
        som_core::Distance::Cosine,
    ] {
        let mut som = Som::<f64>::new(
            Lattice::rectangular(5, 6).unwrap(),
            4,
            Gaussian::minisom(2.0, 1.0, 5).unwrap().into(),
        )
        .unwrap()
        .with_distance(distance);
        som.init_pca(&data).unwrap();
        let want: Vec<usize> = data
            .samples()
            .map(|x| som.best_matching_unit(x).unwrap())
            .collect();
        for threads in [1usize, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let got = pool.install(|| som.quantize_all(&data)).unwrap();
            assert_eq!(got, want, "{distance:?}, {threads} threads");
        }
    }
}
