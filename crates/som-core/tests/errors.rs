//! Bad input gives a typed error that names the problem, never a panic.

use rand::SeedableRng;
use som_core::{
    BatchAccumulator, Boundary, Cutoff, Dataset, Error, FixedPointScale, Gaussian, Lattice, Som,
    Topology, Touzet,
};
use somrl_traits::{Constant, LinearDecay};

fn som(dim: usize) -> Som<f64> {
    Som::new(
        Lattice::rectangular(2, 3).unwrap(),
        dim,
        Touzet::default().into(),
    )
    .unwrap()
}

#[test]
fn zero_sized_lattices_and_zero_dimension() {
    assert_eq!(
        Lattice::rectangular(0, 5).unwrap_err(),
        Error::EmptyLattice { rows: 0, cols: 5 }
    );
    assert!(Lattice::new(5, 0, Topology::Hexagonal, Boundary::Toroidal).is_err());
    let e = Som::<f32>::new(
        Lattice::rectangular(2, 2).unwrap(),
        0,
        Touzet::default().into(),
    )
    .unwrap_err();
    assert_eq!(e, Error::ZeroDimension);
    assert!(e.to_string().contains("dimension 0"));
    // A map too large to allocate is an error, not an abort.
    let big = Lattice::rectangular(1 << 16, 1 << 16).unwrap();
    assert!(Som::<f64>::new(big, usize::MAX / 2, Touzet::default().into()).is_err());
}

#[test]
fn empty_data_ragged_rows_and_wrong_lengths() {
    assert_eq!(
        Dataset::<f64>::new(&[], 3).unwrap_err(),
        Error::EmptyData { needed: 1 }
    );
    assert_eq!(
        Dataset::<f64>::new(&[1.0; 5], 2).unwrap_err(),
        Error::PartialRow { len: 5, dim: 2 }
    );
    let rows: Vec<Vec<f64>> = vec![];
    assert!(Dataset::from_rows(&rows).is_err());
    assert_eq!(
        Dataset::from_rows(&[vec![1.0, 2.0], vec![3.0]]).unwrap_err(),
        Error::RaggedRows {
            row: 1,
            expected: 2,
            found: 1
        }
    );
    let m = som(3);
    let e = m.best_matching_unit(&[1.0, 2.0]).unwrap_err();
    assert_eq!(
        e,
        Error::DimensionMismatch {
            expected: 3,
            found: 2
        }
    );
    assert!(e.to_string().contains("expected 3"));
    let data = Dataset::new(&[1.0, 2.0], 2).unwrap();
    assert!(m.quantization_error(&data).is_err());
    assert!(m.clone().train_ordered(&data, 10).is_err());
    assert!(m.clone().train_batch(&data, 1).is_err());
    let one = Dataset::new(&[1.0, 2.0, 3.0], 3).unwrap();
    assert!(matches!(
        m.clone().init_pca(&one),
        Err(Error::TooFewSamples {
            needed: 2,
            found: 1,
            ..
        })
    ));
    assert!(data.split(0).is_err() && data.split(2).is_err());
}

#[test]
fn nan_and_infinite_values_are_refused() {
    let m = som(2);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            m.best_matching_unit(&[0.0, bad]),
            Err(Error::NonFinite(e)) if e.what == "sample" && e.index == Some(1)
        ));
        assert!(matches!(
            Dataset::new(&[0.0, 1.0, bad, 2.0], 2),
            Err(Error::NonFinite(e)) if e.what == "data" && e.index == Some(2)
        ));
        let mut w = vec![0.0; 12];
        w[7] = bad;
        assert!(matches!(
            m.clone().set_weights(&w),
            Err(Error::NonFinite(e)) if e.what == "weights" && e.index == Some(7)
        ));
        assert!(m.clone().step(&[bad, 0.0], 0).is_err());
    }
    assert!(matches!(
        m.clone().set_weights(&[0.0; 5]),
        Err(Error::WeightShape { .. })
    ));
}

#[test]
fn bad_rates_radii_and_cutoffs() {
    assert!(matches!(
        Constant::new(-0.5).map(|c| Gaussian::new(c, c)),
        Err(somrl_traits::Error::InvalidParameter(p)) if p.name == "value"
    ));
    assert!(LinearDecay::new(f64::NAN, 0.0, 10).is_err());
    assert!(som_core::Linear::vsam(0.5, -1.0, 200).is_err());
    assert!(som_core::Linear::vsam(0.5, 3.0, 0).is_err());
    let e = Cutoff::new(Touzet::default(), -1.0).unwrap_err();
    assert!(e.to_string().contains("`radius`"), "{e}");
    assert!(
        Touzet::new(-0.1, 0.4)
            .unwrap_err()
            .to_string()
            .contains("`winner`")
    );
    assert!(Touzet::new(0.9, f64::INFINITY).is_err());
}

#[test]
fn out_of_range_units_and_mismatched_accumulators() {
    let m = som(2);
    assert_eq!(
        m.unit_weights(6).unwrap_err(),
        Error::UnitOutOfRange { unit: 6, units: 6 }
    );
    assert!(m.clone().update(&[0.0, 0.0], 99, 0).is_err());
    let data = Dataset::new(&[1.0, 2.0, 3.0, 4.0], 2).unwrap();
    let scale = FixedPointScale::from_data(&data);
    let mut acc = BatchAccumulator::new(&m, scale.clone()).unwrap();
    let other = Som::<f64>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        Touzet::default().into(),
    )
    .unwrap();
    assert!(acc.accumulate(&other, &data).is_err());
    let wide = Dataset::new(&[1.0, 2.0, 3.0], 3).unwrap();
    assert!(BatchAccumulator::new(&m, FixedPointScale::from_data(&wide)).is_err());
    // A part with values beyond the scale it was given.
    let big = Dataset::new(&[1e6, 0.0], 2).unwrap();
    let e = acc.accumulate(&m, &big).unwrap_err();
    assert!(matches!(e, Error::OutOfScale { dim: 0, .. }), "{e}");
    let small = FixedPointScale::from_max_abs(&[1.0, 1.0]).unwrap();
    let acc2 = BatchAccumulator::new(&m, small).unwrap();
    assert!(acc.merge(&acc2).is_err());
    assert!(FixedPointScale::from_max_abs(&[f64::NAN]).is_err());
}

#[test]
fn huge_finite_values_do_not_panic() {
    // Squared distances overflow to infinity in f32; the winner is still a valid unit.
    let mut m = Som::<f32>::new(
        Lattice::rectangular(2, 2).unwrap(),
        2,
        Touzet::default().into(),
    )
    .unwrap();
    m.set_weights(&[3e38, -3e38, -3e38, 3e38, 3e38, 3e38, -3e38, -3e38])
        .unwrap();
    let c = m.best_matching_unit(&[-3e38, 3e38]).unwrap();
    assert!(c < 4);
    let (b1, b2) = m.best_two_units(&[f32::MAX, f32::MIN]).unwrap();
    assert!(b1 < 4 && b2.unwrap() < 4 && b1 != b2.unwrap());
    let flat = [f32::MAX, f32::MIN, 0.0, 1.0];
    let data = Dataset::new(&flat, 2).unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    m.init_uniform(&data, &mut rng).unwrap();
    assert!(m.train_batch(&data, 2).is_ok());
}

#[test]
fn raw_accumulator_parts_of_the_wrong_shape_or_overflowing_sums() {
    let map = som(2);
    let scale = FixedPointScale::from_max_abs(&[1.0, 1.0]).unwrap();
    let short = BatchAccumulator::from_raw_parts(&map, scale.clone(), vec![0; 11], vec![0; 6]);
    assert!(matches!(short, Err(Error::AccumulatorMismatch(m)) if m.contains("units x dim")));
    let counts = BatchAccumulator::from_raw_parts(&map, scale.clone(), vec![0; 12], vec![0; 5]);
    assert!(counts.is_err());
    let mut near = vec![0i128; 12];
    near[3] = i128::MAX - 1;
    let mut a = BatchAccumulator::from_raw_parts(&map, scale.clone(), near, vec![1; 6]).unwrap();
    let mut two = vec![0i128; 12];
    two[3] = 2;
    let b = BatchAccumulator::from_raw_parts(&map, scale, two, vec![1; 6]).unwrap();
    let before = a.clone();
    let e = a.merge(&b).unwrap_err();
    assert!(matches!(e, Error::AccumulatorMismatch(m) if m.contains("overflow")));
    assert_eq!(a, before, "a failed merge changes nothing");
}

#[test]
fn the_shared_error_types_keep_their_wording_and_convert() {
    // f32 input goes through the generic-float check, f64 through param::all_finite: the
    // same error and text either way.
    let m32 = Som::<f32>::new(
        Lattice::rectangular(2, 2).unwrap(),
        2,
        Touzet::default().into(),
    )
    .unwrap();
    let e32 = m32.best_matching_unit(&[0.0, f32::NAN]).unwrap_err();
    let e64 = som(2).best_matching_unit(&[0.0, f64::NAN]).unwrap_err();
    assert_eq!(e32.to_string(), e64.to_string());
    assert_eq!(
        e64.to_string(),
        "sample holds a non-finite value (NaN) at position 1: expected finite numbers"
    );
    // A schedule's parameter error becomes this crate's InvalidParameter through `?`.
    fn vsam(alpha0: f64) -> Result<som_core::Linear, Error> {
        Ok(som_core::Linear::vsam(alpha0, 3.0, 100)?)
    }
    let e = vsam(-1.0).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.value == -1.0),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("invalid parameter `"), "{e}");
    let e = Cutoff::new(Touzet::default(), f64::NAN).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "radius"),
        "{e:?}"
    );
}

/// `Gaussian::minisom`'s errors name the caller's parameters (they named the schedules' `initial`
/// and `k`: the reviewer could not tell sigma from the learning rate).
#[test]
fn minisom_errors_name_sigma_learning_rate_and_steps() {
    let name = |e: somrl_traits::Error| match e {
        somrl_traits::Error::InvalidParameter(p) => p.name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        name(Gaussian::minisom(f64::NAN, 0.5, 10).unwrap_err()),
        "sigma"
    );
    assert_eq!(
        name(Gaussian::minisom(1.0, -0.5, 10).unwrap_err()),
        "learning_rate"
    );
    assert_eq!(name(Gaussian::minisom(1.0, 0.5, 0).unwrap_err()), "steps");
}

/// `accumulate` into an accumulator that already holds sums goes through `merge`: two calls
/// give the sums of one call on both parts, and a crafted sum at the edge of `i128` is an
/// error that changes nothing.
#[test]
fn accumulating_into_a_used_accumulator_adds_exactly_or_refuses() {
    let map = som(2);
    let flat: Vec<f64> = (0..40).map(|i| ((i * 7) % 13) as f64 - 6.0).collect();
    let data = Dataset::new(&flat, 2).unwrap();
    let halves = data.split(2).unwrap();
    let scale = FixedPointScale::from_data(&data);
    let mut twice = BatchAccumulator::new(&map, scale.clone()).unwrap();
    twice.accumulate(&map, &halves[0]).unwrap();
    twice.accumulate(&map, &halves[1]).unwrap();
    let mut once = BatchAccumulator::new(&map, scale.clone()).unwrap();
    once.accumulate(&map, &data).unwrap();
    assert_eq!(twice, once);
    let mut near = once.raw_sums().to_vec();
    let i = near.iter().position(|s| *s > 0).expect("a positive sum");
    near[i] = i128::MAX - 1;
    let mut full =
        BatchAccumulator::from_raw_parts(&map, scale, near, once.counts().to_vec()).unwrap();
    let before = full.clone();
    let e = full.accumulate(&map, &data).unwrap_err();
    assert!(matches!(e, Error::AccumulatorMismatch(m) if m.contains("overflow")));
    assert_eq!(full, before, "a refused accumulation changes nothing");
}
