//! Task 1: train a map online and in batch, read its quality, save and reload it.

use somrl::prelude::*;

/// 300 two-dimensional samples around three centres.
fn three_clusters() -> Vec<f64> {
    (0..300)
        .flat_map(|i| {
            let (c, t) = ((i % 3) as f64 * 5.0, i as f64 * 0.37);
            [c + t.sin() * 0.5, c + t.cos() * 0.5]
        })
        .collect()
}

/// Task 1: a map trained online and in batch, of good quality on clustered data.
fn task1_train() -> somrl::Result<(Som<f64>, Som<f64>, f64, f64)> {
    let flat = three_clusters();
    let data = Dataset::new(&flat, 2)?;
    let mut online = Som::<f64>::new(
        Lattice::rectangular(6, 6)?,
        2,
        Gaussian::minisom(0.5, 1.5, 3_000)?.into(),
    )?;
    online.init_pca(&data)?;
    online.train_ordered(&data, 3_000)?;
    let mut batch = Som::<f64>::new(
        Lattice::rectangular(6, 6)?,
        2,
        Gaussian::minisom(0.5, 1.5, 20)?.into(),
    )?;
    batch.init_pca(&data)?;
    batch.train_batch(&data, 20)?;
    let (qe_online, qe_batch) = (
        online.quantization_error(&data)?,
        batch.quantization_error(&data)?,
    );
    for som in [&online, &batch] {
        assert!((0.0..=1.0).contains(&som.topographic_error(&data)?));
    }
    Ok((online, batch, qe_online, qe_batch))
}

#[test]
fn task1_som_online_and_batch_quality() -> somrl::Result<()> {
    let (_, _, qe_online, qe_batch) = task1_train()?;
    // The clusters have radius 0.5: a good map's units sit within them.
    assert!(qe_online < 0.5, "online quantization error {qe_online}");
    assert!(qe_batch < 0.5, "batch quantization error {qe_batch}");
    Ok(())
}

/// Task 1, saving and reloading. EXPECTED TO FAIL until the serde work of issue 17 lands
/// (models round-trip bit for bit whatever features the user's serde_json has): this crate's
/// serde_json has no `float_roundtrip`, and today a `Som` does not reload bit for bit. Do not
/// weaken this assertion: the bits must match.
#[test]
fn task1_som_reloads_bit_for_bit_without_float_roundtrip() -> somrl::Result<()> {
    let (online, batch, _, _) = task1_train()?;
    for som in [&online, &batch] {
        let json = serde_json::to_string(som).map_err(somrl::Error::other)?;
        let loaded: Som<f64> = serde_json::from_str(&json).map_err(somrl::Error::other)?;
        let (before, after) = (som.weights_flat(), loaded.weights_flat());
        let differ = before
            .iter()
            .zip(after.iter())
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(before.len(), after.len());
        assert_eq!(
            differ,
            0,
            "{differ} of {} weights differ after reloading",
            before.len()
        );
    }
    Ok(())
}
