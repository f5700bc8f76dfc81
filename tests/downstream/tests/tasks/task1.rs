//! Task 1: train a map online and in batch, read its quality, save and reload it.

use somrl::prelude::*;

#[test]
fn task1_som_online_and_batch_quality_save_and_reload_bit_for_bit() -> somrl::Result<()> {
    // 300 two-dimensional samples around three centres.
    let p = |i: usize, f: fn(f64) -> f64| (i % 3) as f64 * 5.0 + f(i as f64 * 0.37) * 0.5;
    let rows: Vec<[f64; 2]> = (0..300).map(|i| [p(i, f64::sin), p(i, f64::cos)]).collect();
    let data = Dataset::from_rows(&rows)?;
    // Online with MiniSom's schedules (sigma 1.5, learning rate 0.5) over 3,000 steps, and
    // Kohonen's batch map over 20 epochs, both from the PCA plane.
    let g = |steps| Gaussian::minisom(1.5, 0.5, steps);
    let builder = || Som::builder().rows(6).cols(6).dim(2).init_pca(&data);
    let mut online: Som<f64> = builder().neighborhood(g(3_000)?).build()?;
    online.train_ordered(&data, 3_000)?;
    let mut batch: Som<f64> = builder().neighborhood(g(20)?).build()?;
    batch.train_batch(&data, 20)?;
    // The weights reload bit for bit, whatever serde_json's features (no `float_roundtrip`).
    let bits =
        |s: &Som<f64>| -> Vec<u64> { s.weights_flat().iter().map(|w| w.to_bits()).collect() };
    for som in [&online, &batch] {
        assert!(som.quantization_error(&data)? < 0.5); // the clusters' radius
        assert!((0.0..=1.0).contains(&som.topographic_error(&data)?));
        let json = serde_json::to_string(som).map_err(somrl::Error::other)?;
        let loaded: Som<f64> = serde_json::from_str(&json).map_err(somrl::Error::other)?;
        assert_eq!((bits(&loaded), &loaded), (bits(som), som));
    }
    Ok(())
}
