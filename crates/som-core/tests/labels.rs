//! Labels, predictions and the distance map beyond MiniSom's cases: wrong inputs, ties,
//! tori, one-unit maps.

use som_core::{
    Boundary, Dataset, DistanceMapScaling, Error, Lattice, Membership, Som, Topology, Touzet, Vote,
};

fn line(weights: &[f64]) -> Som<f64> {
    let l = Lattice::rectangular(1, weights.len()).unwrap();
    Som::with_weights(l, 1, Touzet::default().into(), weights).unwrap()
}

#[test]
fn wrong_lengths_are_typed_errors() {
    let som = line(&[0.0, 1.0, 2.0]);
    let data = Dataset::new(&[0.0, 1.0], 1).unwrap();
    assert!(matches!(
        som.labels_map(&data, &[1, 2, 3]),
        Err(Error::LengthMismatch {
            what: "labels",
            expected: 2,
            found: 3
        })
    ));
    let other = line(&[0.0, 1.0]).labels_map(&data, &[1, 2]).unwrap();
    assert!(matches!(
        som.predict(&[0.0], &other, Vote::Majority),
        Err(Error::LengthMismatch {
            expected: 3,
            found: 2,
            ..
        })
    ));
    let labels = som.labels_map(&data, &[1, 2]).unwrap();
    let k4 = Vote::Weighted(Membership::inverse_distance(1.0, 4).unwrap());
    assert!(
        matches!(som.predict(&[0.0], &labels, k4), Err(Error::InvalidParameter(p)) if p.name == "k")
    );
    assert!(matches!(
        som.predict(&[f64::NAN], &labels, Vote::Majority),
        Err(Error::NonFinite(_))
    ));
}

#[test]
fn majority_ties_go_to_the_label_met_first_and_votes_fall_back_to_labelled_units() {
    let som = line(&[0.0, 10.0, 20.0, 30.0]);
    let data = Dataset::new(&[0.0, 0.1, 0.2, 0.3, 30.0], 1).unwrap();
    let labels = som.labels_map(&data, &["z", "a", "a", "z", "q"]).unwrap();
    assert_eq!(labels.unit(0), &[("z", 2), ("a", 2)]);
    assert_eq!(labels.majority(0), Some(&"z"));
    assert_eq!(labels.majority(1), None);
    assert_eq!(labels.majority(9), None);
    // 12 is won by unit 1 (unlabelled); the nearest labelled unit is 0.
    assert_eq!(som.predict(&[12.0], &labels, Vote::Majority).unwrap(), &"z");
    // 21 is won by unit 2; units 2 and 1 are its two nearest, both unlabelled: fall back to
    // the nearest labelled unit, 3.
    let two = Vote::Weighted(Membership::inverse_distance(1.0, 2).unwrap());
    assert_eq!(som.predict(&[21.0], &labels, two).unwrap(), &"q");
    // A Gaussian of the lattice around unit 1 reaches units 0 (z, a) and 3 (q, farther).
    let g = Vote::Weighted(Membership::lattice_gaussian(1.0).unwrap());
    assert_eq!(som.predict(&[9.0], &labels, g).unwrap(), &"z");
}

#[test]
fn distance_map_on_tori_and_flat_maps_is_finite_in_zero_one() {
    for topology in [Topology::Rectangular, Topology::Hexagonal] {
        for (rows, cols) in [(1, 1), (2, 2), (4, 3), (2, 5)] {
            for boundary in [Boundary::Planar, Boundary::Toroidal] {
                let Ok(l) = Lattice::new(rows, cols, topology, boundary) else {
                    continue;
                };
                let w: Vec<f64> = (0..l.n_units()).map(|i| (i * i) as f64).collect();
                let som = Som::<f64>::with_weights(l, 1, Touzet::default().into(), &w).unwrap();
                for s in [DistanceMapScaling::Sum, DistanceMapScaling::Mean] {
                    let m = som.distance_map(s);
                    assert!(m.iter().all(|v| (0.0..=1.0).contains(v)), "{m:?}");
                    let max = m.iter().fold(0.0f64, |a, &b| a.max(b));
                    assert_eq!(max, if l.n_units() == 1 { 0.0 } else { 1.0 });
                }
            }
        }
    }
    // A rectangular 3 x 3 torus: every unit has 8 distinct neighbours, so equal weights but one
    // give the centre's neighbours (all of them) the same sum.
    let l = Lattice::new(3, 3, Topology::Rectangular, Boundary::Toroidal).unwrap();
    let mut w = vec![0.0; 9];
    w[4] = 1.0;
    let som = Som::<f64>::with_weights(l, 1, Touzet::default().into(), &w).unwrap();
    let m = som.distance_map(DistanceMapScaling::Sum);
    assert_eq!(m[4], 1.0);
    assert!(
        m.iter().enumerate().all(|(u, &v)| u == 4 || v == 1.0 / 8.0),
        "{m:?}"
    );
    // Equal weights: MiniSom's 0/0 is 0 here.
    let flat = line(&[2.0, 2.0, 2.0]);
    assert_eq!(flat.distance_map(DistanceMapScaling::Mean), vec![0.0; 3]);
    // Distances beyond f32's range.
    let l = Lattice::rectangular(1, 3).unwrap();
    let big = Som::<f32>::with_weights(l, 1, Touzet::default().into(), &[f32::MAX, -f32::MAX, 0.0])
        .unwrap();
    assert!(
        big.distance_map(DistanceMapScaling::Sum)
            .iter()
            .all(|v| v.is_finite())
    );
}
