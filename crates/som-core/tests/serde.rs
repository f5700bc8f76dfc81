//! Saving and loading maps: round trips, and validation of what is loaded.
#![cfg(feature = "serde")]

use proptest::prelude::*;
use som_core::{AnyNeighborhood, Dataset, Distance, Gaussian, Lattice, Linear, Som, Touzet};

fn trained() -> Som<f64> {
    let flat: Vec<f64> = (0..60).map(|i| (i as f64 * 0.37).sin() * 3.0).collect();
    let data = Dataset::new(&flat, 3).unwrap();
    let mut som = Som::<f64>::new(
        Lattice::hexagonal(3, 4).unwrap(),
        3,
        Linear::vsam(0.5, 3.0, 100).unwrap().clamped().into(),
    )
    .unwrap()
    .with_distance(Distance::Manhattan);
    som.train_ordered(&data, 100).unwrap();
    som
}

#[test]
fn a_saved_map_loads_equal_and_predicts_the_same() {
    let som = trained();
    let json = serde_json::to_string(&som).unwrap();
    let back: Som<f64> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, som);
    for x in [[0.0, 1.0, 2.0], [-3.0, 3.0, 0.5]] {
        assert_eq!(
            back.best_matching_unit(&x).unwrap(),
            som.best_matching_unit(&x).unwrap()
        );
    }
    // save / load / save is byte-identical
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
}

#[test]
fn corrupted_maps_are_refused_with_a_reason() {
    let som = trained();
    let json = serde_json::to_string(&som).unwrap();
    let short = json.replacen("\"weights\":[", "\"weights\":[1.0e300,", 1);
    let e = serde_json::from_str::<Som<f64>>(&short)
        .unwrap_err()
        .to_string();
    assert!(e.contains("weights hold"), "{e}");
    let zero = json.replacen("\"rows\":3", "\"rows\":0", 1);
    assert!(serde_json::from_str::<Som<f64>>(&zero).is_err());
    let odd_torus = json.replacen("\"boundary\":\"planar\"", "\"boundary\":\"toroidal\"", 1);
    let e = serde_json::from_str::<Som<f64>>(&odd_torus)
        .unwrap_err()
        .to_string();
    assert!(e.contains("even number of rows"), "{e}");
    let dim0 = json.replacen("\"dim\":3", "\"dim\":0", 1);
    assert!(serde_json::from_str::<Som<f64>>(&dim0).is_err());
    let bad_touzet = r#"{"touzet":{"winner":-1.0,"neighbor":0.4}}"#;
    assert!(serde_json::from_str::<AnyNeighborhood>(bad_touzet).is_err());
    assert!(serde_json::from_str::<Som<f64>>(&json[..json.len() / 2]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any map round-trips exactly through JSON.
    #[test]
    fn maps_round_trip(rows in 1usize..5, cols in 1usize..5, dim in 1usize..4,
                       seed in prop::collection::vec(-1e6f64..1e6, 64)) {
        let n = rows * cols * dim;
        let w: Vec<f64> = (0..n).map(|i| seed[i % 64] * (i + 1) as f64).collect();
        let n: AnyNeighborhood = if dim % 2 == 0 {
            Touzet::default().into()
        } else {
            Gaussian::minisom(1.0, 0.5, 100).unwrap().into()
        };
        let som = Som::<f64>::with_weights(Lattice::rectangular(rows, cols).unwrap(), dim, n, &w)
            .unwrap();
        let back: Som<f64> = serde_json::from_str(&serde_json::to_string(&som).unwrap()).unwrap();
        prop_assert_eq!(back, som);
    }
}

#[test]
fn a_fixed_point_scale_with_shifts_out_of_range_is_refused() {
    use som_core::FixedPointScale;
    let scale = FixedPointScale::from_max_abs(&[1.0, 300.0]).unwrap();
    let json = serde_json::to_string(&scale).unwrap();
    assert_eq!(
        serde_json::from_str::<FixedPointScale>(&json).unwrap(),
        scale
    );
    for bad in [
        r#"{"shifts":[5000]}"#,
        r#"{"shifts":[-2000,1]}"#,
        r#"{"shifts":[]}"#,
    ] {
        let err = serde_json::from_str::<FixedPointScale>(bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains("shifts") || err.contains("dimension"), "{err}");
    }
}
