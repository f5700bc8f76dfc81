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

/// Sizes over the whole range: log-uniform from 1 to 2^40 (each power of two equally likely,
/// then uniform within it), around 2^32 (the lattice limit) and up to usize::MAX, plus the small
/// sizes and the edges.
fn any_size() -> impl Strategy<Value = usize> {
    let log_uniform = (0u32..=40, any::<u64>()).prop_map(|(e, r)| {
        let lo = 1usize << e;
        lo + (r as usize) % lo
    });
    let huge =
        (41u32..64, any::<u64>()).prop_map(|(e, r)| (1usize << e) | (r as usize >> (64 - e)));
    prop_oneof![
        4 => log_uniform,
        2 => huge,
        1 => Just(0usize),
        1 => Just(usize::MAX),
        1 => (0usize..4).prop_map(|k| usize::MAX - k),
        1 => (0usize..4).prop_map(|k| (1usize << 32) - 1 + k),
        2 => 0usize..50,
    ]
}

/// Whether building a map of `units` x `dim` can be tried in a test: small enough to allocate
/// on any machine, or so large that the codebook's size overflows `isize::MAX` bytes and it is
/// refused before any allocation. In between, a reservation might succeed (overcommit) and
/// then fill gigabytes, so those sizes are only checked on the lattice.
fn buildable(units: usize, dim: usize) -> Option<bool> {
    let stride = if dim < 16 {
        dim
    } else {
        dim.checked_next_multiple_of(16).unwrap_or(usize::MAX)
    };
    let bytes = units.saturating_mul(stride).saturating_mul(8);
    if units.saturating_mul(dim) <= 1 << 20 && units <= 1 << 20 {
        Some(true)
    } else if bytes > isize::MAX as usize {
        Some(false)
    } else {
        None
    }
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
                prop_assert!(l.n_units() >= 1 && l.n_units() <= 1 << 32);
                prop_assert_eq!(Some(l.n_units()), rows.checked_mul(cols));
                // The farthest units are at a finite, non-negative distance (sides beyond 2^31
                // once overflowed to negative values).
                let last = l.n_units() - 1;
                let d = l.squared_distance(0, last);
                prop_assert!(d.is_finite() && d >= 0.0, "{}", d);
                prop_assert_eq!(d, l.squared_distance(last, 0));
                prop_assert!(l.neighbors(last).iter().all(|n| *n < l.n_units()));
                match buildable(l.n_units(), dim) {
                    Some(true) => match Som::<f32>::new(l, dim, Touzet::default().into()) {
                        Ok(s) => {
                            prop_assert!(dim > 0);
                            prop_assert_eq!(s.weights_flat().len(), l.n_units() * dim);
                        }
                        Err(e) => {
                            prop_assert_eq!(dim, 0);
                            prop_assert!(e.to_string().contains("dimension"), "{}", e);
                        }
                    },
                    Some(false) => {
                        let e = Som::<f32>::new(l, dim, Touzet::default().into()).unwrap_err();
                        let m = e.to_string();
                        prop_assert!(m.contains("too large") && m.contains(&dim.to_string()), "{}", m);
                    }
                    None => {}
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
        if let Err(e) = Gaussian::minisom(b, a, steps) {
            let m = e.to_string();
            let named = ["`sigma`", "`learning_rate`", "`steps`"].iter().any(|n| m.contains(n));
            prop_assert!(named, "{}", m);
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

    #[test]
    fn splits_slices_and_accumulator_parts(parts in any_size(), a in any_size(), b in any_size(),
                                           c0 in any::<u64>(), c1 in any::<u64>(), big in any::<bool>()) {
        let flat: Vec<f64> = (0..30).map(f64::from).collect();
        let data = Dataset::new(&flat, 3).unwrap();
        match data.split(parts) {
            Ok(p) => {
                prop_assert!((1..=10).contains(&parts));
                prop_assert_eq!(p.iter().map(Dataset::n_samples).sum::<usize>(), 10);
            }
            Err(e) => prop_assert!(e.to_string().contains("`parts`"), "{}", e),
        }
        match data.slice(a..b) {
            Ok(s) => prop_assert_eq!(s.n_samples(), b - a),
            Err(e) => prop_assert!(e.to_string().contains("empty"), "{}", e),
        }
        let som = Som::<f64>::new(Lattice::rectangular(1, 2).unwrap(), 3, Touzet::default().into())
            .unwrap();
        let scale = FixedPointScale::from_data(&data);
        let counts = if big { vec![c0 | (1 << 63), c1 | (1 << 63)] } else { vec![c0 >> 1, c1 >> 1] };
        let total = counts[0].checked_add(counts[1]);
        match som_core::BatchAccumulator::from_raw_parts(&som, scale, vec![0; 6], counts) {
            Ok(acc) => prop_assert_eq!(Some(acc.n_samples()), total),
            Err(e) => {
                prop_assert!(total.is_none());
                prop_assert!(e.to_string().contains("2^64"), "{}", e);
            }
        }
    }
}
