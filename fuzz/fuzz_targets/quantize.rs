//! Arbitrary vectors (any length, any bit pattern: NaN, infinities, huge values) quantized by a
//! trained map, in f32 and f64.
#![no_main]

use libfuzzer_sys::fuzz_target;
use rand::SeedableRng;
use som_core::{Dataset, Gaussian, Lattice, Som};
use std::sync::OnceLock;

fn map() -> &'static (Som<f32>, Som<f64>) {
    static MAP: OnceLock<(Som<f32>, Som<f64>)> = OnceLock::new();
    MAP.get_or_init(|| {
        let flat: Vec<f32> = (0..200 * 8).map(|i| ((i * 37 % 101) as f32) / 10.0).collect();
        let data = Dataset::new(&flat, 8).unwrap();
        let mut a = Som::<f32>::new(Lattice::hexagonal(6, 6).unwrap(), 8, Gaussian::minisom(2.0, 0.5, 500).unwrap().into()).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        a.init_random_samples(&data, &mut rng).unwrap();
        a.train_ordered(&data, 500).unwrap();
        let w: Vec<f64> = a.weights_flat().iter().map(|v| f64::from(*v)).collect();
        let b = Som::<f64>::with_weights(*a.lattice(), 8, Gaussian::minisom(2.0, 0.5, 500).unwrap().into(), &w).unwrap();
        (a, b)
    })
}

fuzz_target!(|data: &[u8]| {
    let (a, b) = map();
    let x32: Vec<f32> = data.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    let x64: Vec<f64> = data
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    if let Ok(u) = a.best_matching_unit(&x32) {
        assert!(u < a.n_units());
    }
    if let Ok((u, v)) = b.best_two_units(&x64) {
        assert!(u < b.n_units() && v.is_none_or(|v| v < b.n_units() && v != u));
    }
    let mut c = a.clone();
    let _ = c.step(&x32, data.len() as u64);
    assert!(c.weights_flat().iter().all(|w| w.is_finite()));
});
