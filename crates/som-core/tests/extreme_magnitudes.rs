//! Regressions from the review of the soft answers and distance maps: distances that the
//! direct sums of squares overflow or underflow.

use som_core::{Distance, DistanceMapScaling, Lattice, Membership, SoftSom, Som, Touzet};
use somrl_traits::SoftQuantizer;

fn som<T: som_core::Float>(cols: usize, dim: usize, w: &[T]) -> Som<T> {
    Som::with_weights(
        Lattice::rectangular(1, cols).unwrap(),
        dim,
        Touzet::default().into(),
        w,
    )
    .unwrap()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= tol * x.abs().max(y.abs()))
}

#[test]
fn cosine_distances_of_huge_and_tiny_vectors_are_those_of_the_unit_scale_vectors() {
    // Directions (1, 0), (0, 1), (-1, 0); the sample points along (1, 1e-200).
    let unit = som(3, 2, &[1.0, 0.0, 0.0, 1.0, -1.0, 0.0]).with_distance(Distance::Cosine);
    let mut expected = [0.0; 3];
    unit.activate(&[1.0, 1e-200], &mut expected).unwrap();
    for scale in [1e200, 1e-200, 1e300, f64::MAX] {
        let w: Vec<f64> = [1.0, 0.0, 0.0, 1.0, -1.0, 0.0]
            .iter()
            .map(|v| v * scale)
            .collect();
        let s = som(3, 2, &w).with_distance(Distance::Cosine);
        let x = [scale, 1e-200 * scale];
        let mut d = [f64::NAN; 3];
        s.activate(&x, &mut d).unwrap();
        assert!(
            close(&d, &expected, 1e-12),
            "scale {scale:e}: {d:?} vs {expected:?}"
        );
        assert_eq!(s.best_matching_unit(&x).unwrap(), 0, "scale {scale:e}");
        assert_eq!(s.k_best_units(&x, 3).unwrap(), [0, 1, 2], "scale {scale:e}");
        let soft = SoftSom::new(s, Membership::inverse_distance(1.0, 3).unwrap()).unwrap();
        let mut m = [0.0; 3];
        soft.memberships(&x[..], &mut m).unwrap();
        assert_eq!(m, [1.0, 0.0, 0.0], "scale {scale:e}");
    }
}

#[test]
fn distance_map_and_u_matrix_keep_their_ratios_at_extreme_magnitudes() {
    // Weights 0, 1, 3 times a scale: neighbour distances 1 and 2 times the scale.
    let sums = [1.0 / 3.0, 1.0, 2.0 / 3.0];
    for scale in [1e20f32, 1e-30, f32::MAX / 4.0] {
        let s = som(3, 1, &[0.0, scale, 3.0 * scale]);
        let u: Vec<f64> = s.u_matrix().iter().map(|v| v / f64::from(scale)).collect();
        // 3 x scale rounded to f32: 1e-7 relative.
        assert!(close(&u, &[1.0, 1.5, 2.0], 1e-6), "f32 {scale:e}: {u:?}");
        let dm = s.distance_map(DistanceMapScaling::Sum);
        assert!(close(&dm, &sums, 1e-6), "f32 {scale:e}: {dm:?}");
    }
    for scale in [1e160f64, 1e-170, 1e-310] {
        let s = som(3, 1, &[0.0, scale, 3.0 * scale]);
        let u: Vec<f64> = s.u_matrix().iter().map(|v| v / scale).collect();
        // 1e-310 is subnormal: 3e-310 carries ~14 digits.
        assert!(
            u.iter()
                .zip([1.0, 1.5, 2.0])
                .all(|(a, b)| (a - b).abs() < 1e-9),
            "f64 {scale:e}: {u:?}"
        );
        let dm = s.distance_map(DistanceMapScaling::Sum);
        assert!(
            dm.iter().zip(sums).all(|(a, b)| (a - b).abs() < 1e-9),
            "f64 {scale:e}: {dm:?}"
        );
    }
    // Equal weights still read 0 everywhere; a distance past f64::MAX still reads 1.
    assert_eq!(som(2, 1, &[5.0f64, 5.0]).u_matrix(), [0.0, 0.0]);
    let over = som(3, 1, &[-f64::MAX, f64::MAX, f64::MAX]);
    assert_eq!(over.distance_map(DistanceMapScaling::Sum), [1.0, 1.0, 0.0]);
}
