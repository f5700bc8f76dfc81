//! Every public constructor and builder with arbitrary parameters (NaN, infinities, zero, huge
//! sizes): an `Ok` or a typed `Err` whose message names the problem, never a panic.

use proptest::prelude::*;
use som_core::{Bubble, Cutoff, Dataset, FixedPointScale, Gaussian, Lattice, Linear, Som, Touzet};
use somrl_traits::Constant;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        -1e6f64..1e6,
        proptest::num::f64::ANY,
    ]
}

fn any_size() -> impl Strategy<Value = usize> {
    prop_oneof![
        Just(0usize),
        Just(1),
        Just(usize::MAX),
        Just(1 << 33),
        0usize..50
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn lattices_and_maps(rows in any_size(), cols in any_size(), dim in any_size(), hex in any::<bool>(), torus in any::<bool>()) {
        use som_core::{Boundary, Topology};
        let t = if hex { Topology::Hexagonal } else { Topology::Rectangular };
        let b = if torus { Boundary::Toroidal } else { Boundary::Planar };
        match Lattice::new(rows, cols, t, b) {
            Ok(l) => {
                prop_assert!(l.n_units() >= 1);
                match Som::<f32>::new(l, dim, Touzet::default().into()) {
                    Ok(s) => prop_assert_eq!(s.weights_flat().len(), l.n_units() * dim),
                    Err(e) => {
                        let m = e.to_string();
                        prop_assert!(m.contains("dimension") || m.contains("too large"), "{}", m);
                    }
                }
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("lattice") || m.contains("rows"), "{}", m);
            }
        }
    }

    #[test]
    fn neighborhoods(a in any_f64(), b in any_f64(), steps in 0u64..1000) {
        if let Err(e) = Touzet::new(a, b) {
            let m = e.to_string();
            prop_assert!(m.contains("`winner`") || m.contains("`neighbor`"), "{}", m);
        }
        if let Err(e) = Linear::vsam(a, b, steps) {
            let m = e.to_string();
            prop_assert!(m.contains("`start`") || m.contains("`steps`"), "{}", m);
        }
        if let Err(e) = Cutoff::new(Touzet::default(), a) {
            prop_assert!(e.to_string().contains("`radius`"));
        }
        if let Err(e) = Gaussian::minisom(a, b, steps) {
            let m = e.to_string();
            prop_assert!(m.contains("`initial`") || m.contains("`k`"), "{}", m);
        }
        if let (Ok(l), Ok(r)) = (Constant::new(a), Constant::new(b)) {
            let n = Bubble::new(l, r);
            let _ = som_core::Neighborhood::kernel(&n, steps)(1.0);
        }
    }

    #[test]
    fn data_sets_and_scales(values in prop::collection::vec(any_f64(), 0..40), dim in any_size()) {
        match Dataset::new(&values, dim) {
            Ok(d) => {
                prop_assert!(d.as_flat().iter().all(|v| v.is_finite()));
                let s = FixedPointScale::from_data(&d);
                prop_assert_eq!(s.dim(), dim);
            }
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("dimension") || m.contains("empty") || m.contains("rows")
                    || m.contains("non-finite"), "{}", m);
            }
        }
        if dim > 0 && dim < 40 {
            let rows: Vec<Vec<f64>> = values.chunks(dim).map(<[f64]>::to_vec).collect();
            if let Err(e) = Dataset::from_rows(&rows) {
                let m = e.to_string();
                prop_assert!(m.contains("row") || m.contains("empty") || m.contains("non-finite"), "{}", m);
            }
            if let Ok(l) = Lattice::hexagonal(2, 2)
                && let Err(e) = Som::<f64>::with_weights(l, dim, Touzet::default().into(), &values)
            {
                let m = e.to_string();
                prop_assert!(m.contains("weights"), "{}", m);
            }
        }
        if let Err(e) = FixedPointScale::from_max_abs(&values) {
            let m = e.to_string();
            prop_assert!(m.contains("max_abs") || m.contains("dimension"), "{}", m);
        }
    }
}
