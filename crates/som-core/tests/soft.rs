//! Soft encodings: `activate`, `k_best_units` and `SoftSom`'s memberships, against the direct
//! computation and the winner search, on ordinary and hostile data.

use proptest::prelude::*;
use som_core::{Boundary, Distance, Error, Lattice, Membership, SoftSom, Som, Topology, Touzet};
use somrl_traits::{Quantizer, SoftQuantizer, StateId};

fn lattice(rows: usize, cols: usize, hex: bool, torus: bool) -> Lattice {
    let rows = if hex && torus {
        rows.div_ceil(2) * 2
    } else {
        rows
    };
    let t = if hex {
        Topology::Hexagonal
    } else {
        Topology::Rectangular
    };
    let b = if torus {
        Boundary::Toroidal
    } else {
        Boundary::Planar
    };
    Lattice::new(rows, cols, t, b).unwrap()
}

fn som_f64(l: Lattice, dim: usize, w: &[f64]) -> Som<f64> {
    Som::with_weights(l, dim, Touzet::default().into(), w).unwrap()
}

fn rules(units: usize) -> Vec<Membership> {
    vec![
        Membership::lattice_gaussian(0.7).unwrap(),
        Membership::lattice_gaussian(1e-100).unwrap(),
        Membership::inverse_distance(1.0, units).unwrap(),
        Membership::inverse_distance(2.0, units.min(3)).unwrap(),
        Membership::inverse_distance(8.0, 1).unwrap(),
    ]
}

fn assert_memberships(soft: &SoftSom<f64>, x: &[f64]) {
    let n = soft.som().n_units();
    let mut m = vec![f64::NAN; n];
    let c = soft.memberships(x, &mut m).unwrap();
    assert_eq!(c, StateId::new(soft.som().best_matching_unit(x).unwrap()));
    assert!(m.iter().all(|v| v.is_finite() && *v >= 0.0), "{m:?}");
    let sum: f64 = m.iter().sum();
    assert!((sum - 1.0).abs() < 1e-12, "sum {sum}");
    let top = m.iter().fold(0.0f64, |a, &b| a.max(b));
    assert_eq!(m[c.index()], top, "the winner's membership is the largest");
}

/// The direct computation, in f64, in index order.
fn direct(x: &[f64], w: &[f64]) -> f64 {
    x.iter()
        .zip(w)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

proptest! {
    #[test]
    fn activate_is_the_direct_distance_far_from_zero(
        rows in 1usize..5, cols in 1usize..5, dim in prop_oneof![1usize..6, 15usize..20],
        seed in prop::collection::vec(-1.0f64..1.0, 400), offset in prop_oneof![Just(0.0), Just(1e4), Just(-1e4), Just(1e150)],
    ) {
        let l = lattice(rows, cols, false, false);
        let n = l.n_units();
        // Spread 1e-3 around the offset: the ||w||^2 - 2 x.w shortcut would lose all digits.
        let offset: f64 = offset;
        let spread = 1e-3 * (offset.abs() / 1e4).max(1.0);
        let w: Vec<f64> = (0..n * dim).map(|i| offset + spread * seed[i % 400]).collect();
        let x: Vec<f64> = (0..dim).map(|i| offset + spread * seed[(i * 7 + 3) % 400]).collect();
        let som = som_f64(l, dim, &w);
        let mut d = vec![0.0; n];
        som.activate(&x, &mut d).unwrap();
        for j in 0..n {
            let want = direct(&x, &w[j * dim..(j + 1) * dim]);
            prop_assert!((d[j] - want).abs() <= 1e-12 * want, "unit {j}: {} vs {want}", d[j]);
        }
        // The smallest activation is the winner's.
        let c = som.best_matching_unit(&x).unwrap();
        prop_assert!(d.iter().all(|&v| v >= d[c]));
    }

    #[test]
    fn k_best_units_agree_with_the_winner_search(
        rows in 1usize..5, cols in 1usize..5, hex in any::<bool>(), torus in any::<bool>(),
        dim in 1usize..4, vals in prop::collection::vec(-3i8..3, 100), dist in 0usize..4,
    ) {
        // Small integers: many exact ties, broken by index.
        let l = lattice(rows, cols, hex, torus);
        let n = l.n_units();
        let w: Vec<f64> = (0..n * dim).map(|i| f64::from(vals[i % 100])).collect();
        let x: Vec<f64> = (0..dim).map(|i| f64::from(vals[(i + 50) % 100]) * 0.5).collect();
        let distance = [Distance::Euclidean, Distance::Manhattan, Distance::Chebyshev, Distance::Cosine][dist];
        let som = som_f64(l, dim, &w).with_distance(distance);
        let all = som.k_best_units(&x, n).unwrap();
        let (b1, b2) = som.best_two_units(&x).unwrap();
        prop_assert_eq!(all[0], b1);
        prop_assert_eq!(all.get(1).copied(), b2);
        let mut d = vec![0.0; n];
        som.activate(&x, &mut d).unwrap();
        for pair in all.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            prop_assert!(d[a] < d[b] || (d[a] == d[b] && a < b), "{a} then {b}: {} {}", d[a], d[b]);
        }
        for k in 1..=n {
            prop_assert_eq!(&som.k_best_units(&x, k).unwrap()[..], &all[..k]);
        }
    }

    #[test]
    fn memberships_are_a_distribution_with_the_winner_on_top(
        rows in 1usize..5, cols in 1usize..5, hex in any::<bool>(), torus in any::<bool>(),
        dim in 1usize..4, vals in prop::collection::vec(-100.0f64..100.0, 100), on_unit in any::<bool>(),
    ) {
        let l = lattice(rows, cols, hex, torus);
        let n = l.n_units();
        let w: Vec<f64> = (0..n * dim).map(|i| vals[i % 100]).collect();
        // x on a unit's weights exactly (distance 0) or anywhere.
        let x: Vec<f64> = if on_unit { w[..dim].to_vec() } else { (0..dim).map(|i| vals[(i + 50) % 100]).collect() };
        for rule in rules(n) {
            let soft = SoftSom::new(som_f64(l, dim, &w), rule).unwrap();
            assert_memberships(&soft, &x);
        }
    }
}

#[test]
fn memberships_stay_finite_at_the_ends_of_the_float_range() {
    let l = lattice(2, 3, true, false);
    for (w, x) in [
        (
            vec![1e300, -1e300, 0.0, 1e-300, 5e-324, -5e-324],
            vec![1e300],
        ),
        (vec![-1e300; 6], vec![1e300]),
        (vec![5e-324, 0.0, 5e-324, 1e-320, 2e-320, 0.0], vec![5e-324]),
    ] {
        for rule in rules(6) {
            let soft = SoftSom::new(som_f64(l, 1, &w), rule).unwrap();
            assert_memberships(&soft, &x);
        }
    }
    // f32 at f32::MAX: every distance overflows to infinity in f32.
    let w = [f32::MAX, -f32::MAX, f32::MAX, -f32::MAX, 0.0, 1.0];
    for rule in rules(6) {
        let som = Som::<f32>::with_weights(l, 1, Touzet::default().into(), &w).unwrap();
        let soft = SoftSom::new(som, rule).unwrap();
        let mut m = [0.0; 6];
        for x in [[-f32::MAX], [f32::MAX], [0.5]] {
            let c = soft.memberships(&x, &mut m).unwrap();
            assert_eq!(c, soft.quantize(&x).unwrap());
            assert!(m.iter().all(|v| v.is_finite() && *v >= 0.0), "{m:?}");
            assert!((m.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}

#[test]
fn lattice_gaussian_is_the_hand_computed_one() {
    let som = som_f64(lattice(1, 3, false, false), 1, &[0.0, 1.0, 2.0]);
    let soft = SoftSom::new(som, Membership::lattice_gaussian(1.0).unwrap()).unwrap();
    let mut m = [0.0; 3];
    soft.memberships(&[-0.3][..], &mut m).unwrap();
    let raw = [1.0, (-0.5f64).exp(), (-2.0f64).exp()];
    let s: f64 = raw.iter().sum();
    for (g, r) in m.iter().zip(raw) {
        assert!((g - r / s).abs() < 1e-15);
    }
}

#[test]
fn bad_buffers_and_counts_are_typed_errors() {
    let som = som_f64(lattice(2, 2, false, false), 1, &[0.0, 1.0, 2.0, 3.0]);
    let mut short = [0.0; 3];
    assert!(matches!(
        som.activate(&[0.0], &mut short),
        Err(Error::LengthMismatch {
            expected: 4,
            found: 3,
            ..
        })
    ));
    assert!(matches!(
        som.activate(&[f64::NAN], &mut [0.0; 4]),
        Err(Error::NonFinite(_))
    ));
    assert!(matches!(
        som.activate(&[0.0, 1.0], &mut [0.0; 4]),
        Err(Error::DimensionMismatch { .. })
    ));
    for k in [0, 5, usize::MAX] {
        assert!(
            matches!(som.k_best_units(&[0.0], k), Err(Error::InvalidParameter(p)) if p.name == "k")
        );
    }
    let too_many = Membership::inverse_distance(1.0, 5).unwrap();
    assert!(
        matches!(SoftSom::new(som.clone(), too_many), Err(Error::InvalidParameter(p)) if p.name == "k")
    );
    let soft = SoftSom::new(som, Membership::lattice_gaussian(1.0).unwrap()).unwrap();
    assert!(matches!(
        soft.memberships(&[0.0][..], &mut short),
        Err(Error::LengthMismatch {
            expected: 4,
            found: 3,
            ..
        })
    ));
    for sigma in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e200] {
        assert!(
            Membership::lattice_gaussian(sigma).is_err(),
            "sigma {sigma}"
        );
    }
    for power in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            Membership::inverse_distance(power, 1).is_err(),
            "power {power}"
        );
    }
}

#[test]
fn a_map_replaced_through_som_mut_by_a_smaller_one_shares_among_all_its_units() {
    let big = som_f64(
        Lattice::rectangular(1, 4).unwrap(),
        1,
        &[0.0, 1.0, 2.0, 3.0],
    );
    let mut soft = SoftSom::new(big, Membership::inverse_distance(1.0, 3).unwrap()).unwrap();
    *soft.som_mut() = som_f64(Lattice::rectangular(1, 2).unwrap(), 1, &[0.0, 1.0]);
    let mut m = [0.0; 2];
    assert_eq!(
        soft.memberships(&[0.25][..], &mut m).unwrap(),
        StateId::new(0)
    );
    assert!(
        (m[0] - 0.75).abs() < 1e-12 && (m[1] - 0.25).abs() < 1e-12,
        "{m:?}"
    );
}

#[test]
fn an_x_on_duplicated_weights_is_shared_among_the_k_nearest_only() {
    let s = som_f64(Lattice::rectangular(1, 3).unwrap(), 1, &[1.0, 1.0, 5.0]);
    for (k, want) in [
        (1, [1.0, 0.0, 0.0]),
        (2, [0.5, 0.5, 0.0]),
        (3, [0.5, 0.5, 0.0]),
    ] {
        let soft = SoftSom::new(s.clone(), Membership::inverse_distance(2.0, k).unwrap()).unwrap();
        let mut m = [0.0; 3];
        assert_eq!(
            soft.memberships(&[1.0][..], &mut m).unwrap(),
            StateId::new(0)
        );
        assert_eq!(m, want, "k {k}");
    }
}
