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
