//! `Som::builder()`: every parameter named, checked at `build`, and the same map as the
//! positional constructors with the same init.

use rand::SeedableRng;
use rand::rngs::StdRng;
use som_core::{
    AnyNeighborhood, Boundary, Dataset, Distance, Error, Gaussian, Lattice, Som, Topology, Touzet,
};
use somrl_traits::{Constant, Schedule};

fn data() -> Dataset<'static, f64> {
    let rows: Vec<[f64; 3]> = (0..40)
        .map(|i| {
            let t = i as f64 * 0.3;
            [t.sin(), t.cos() * 2.0, (i % 5) as f64]
        })
        .collect();
    Dataset::from_rows(&rows).unwrap()
}

fn bits(som: &Som<f64>) -> Vec<u64> {
    som.weights_flat().iter().map(|v| v.to_bits()).collect()
}

fn gaussian() -> AnyNeighborhood {
    Gaussian::minisom(1.5, 0.5, 100).unwrap().into()
}

/// The builder of every test below but the init (a fn, so that each call has its own borrows).
fn builder<'a>() -> som_core::SomBuilder<'a, f64> {
    Som::<f64>::builder()
        .rows(4)
        .cols(6)
        .topology(Topology::Hexagonal)
        .boundary(Boundary::Toroidal)
        .dim(3)
        .neighborhood(Gaussian::minisom(1.5, 0.5, 100).unwrap())
        .distance(Distance::Manhattan)
}

#[test]
fn every_init_gives_the_map_of_the_positional_constructor() {
    let data = data();
    let lattice = Lattice::new(4, 6, Topology::Hexagonal, Boundary::Toroidal).unwrap();
    let positional = || {
        Som::<f64>::new(lattice, 3, gaussian())
            .unwrap()
            .with_distance(Distance::Manhattan)
    };
    let zeros = builder().build().unwrap();
    assert_eq!(zeros, positional());
    assert_eq!(*zeros.lattice(), lattice);
    assert_eq!(zeros.distance(), Distance::Manhattan);

    let (mut r1, mut r2) = (StdRng::seed_from_u64(5), StdRng::seed_from_u64(5));
    let a = builder().init_uniform(&data, &mut r1).build().unwrap();
    let mut b = positional();
    b.init_uniform(&data, &mut r2).unwrap();
    assert_eq!(bits(&a), bits(&b));

    let a = builder()
        .init_random_samples(&data, &mut r1)
        .build()
        .unwrap();
    let mut b = positional();
    b.init_random_samples(&data, &mut r2).unwrap();
    assert_eq!(bits(&a), bits(&b));

    let a = builder().init_pca(&data).build().unwrap();
    let mut b = positional();
    b.init_pca(&data).unwrap();
    assert_eq!(bits(&a), bits(&b));

    let a = builder().init_pca_subspace(&data, 30).build().unwrap();
    let mut b = positional();
    b.init_pca_subspace(&data, 30).unwrap();
    assert_eq!(bits(&a), bits(&b));

    let w: Vec<f64> = (0..24 * 3).map(f64::from).collect();
    let a = builder().weights(&w).build().unwrap();
    assert_eq!(a.weights_flat()[..], w[..]);
    // A whole lattice sets rows, columns, topology and boundary at once.
    let c = Som::<f64>::builder()
        .lattice(lattice)
        .dim(3)
        .neighborhood(gaussian())
        .distance(Distance::Manhattan)
        .weights(&w)
        .build()
        .unwrap();
    assert_eq!(a, c);
}

/// A rate that goes negative: only a neighbourhood's public fields can hold it.
#[derive(Debug, Clone, Copy)]
struct Falling;
impl Schedule for Falling {
    fn value(&self, step: u64) -> f64 {
        1.0 - step as f64 / 100.0
    }
    fn bounds(&self) -> Option<(f64, f64)> {
        Some((-1.0, 1.0))
    }
}

#[test]
fn build_checks_every_parameter() {
    let data = data();
    let ok = || {
        Som::<f64>::builder()
            .rows(3)
            .cols(3)
            .dim(3)
            .neighborhood(Touzet::default())
    };
    assert!(ok().build().is_ok());
    let missing = |b: som_core::SomBuilder<'_, f64>| match b.build() {
        Err(Error::MissingParameter { name }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(missing(Som::<f64>::builder().cols(3).dim(3)), "rows");
    assert_eq!(missing(Som::<f64>::builder().rows(3).dim(3)), "cols");
    assert_eq!(missing(Som::<f64>::builder().rows(3).cols(3)), "dim");
    let e = Som::<f64>::builder()
        .rows(3)
        .cols(3)
        .dim(3)
        .build()
        .unwrap_err();
    assert_eq!(
        e,
        Error::MissingParameter {
            name: "neighborhood"
        }
    );
    assert!(e.to_string().contains("SomBuilder::neighborhood"), "{e}");

    assert_eq!(
        ok().cols(0).build().unwrap_err(),
        Error::EmptyLattice { rows: 3, cols: 0 }
    );
    assert_eq!(
        ok().topology(Topology::Hexagonal)
            .boundary(Boundary::Toroidal)
            .build()
            .unwrap_err(),
        Error::OddHexagonalTorus { rows: 3 }
    );
    assert_eq!(ok().dim(0).build().unwrap_err(), Error::ZeroDimension);

    // A neighbourhood's schedules are range-checked once, here, not at the first step.
    let bad = Som::<f64, Gaussian<Falling, Constant>>::builder()
        .rows(3)
        .cols(3)
        .dim(3)
        .neighborhood(Gaussian::new(Falling, Constant::new(1.0).unwrap()))
        .build();
    assert!(
        matches!(&bad, Err(Error::InvalidParameter(p)) if p.name == "learning_rate" && p.value == -1.0),
        "{bad:?}"
    );

    // The init's errors.
    let wide = Dataset::new(&[1.0, 2.0, 3.0, 4.0], 4).unwrap();
    assert!(matches!(
        ok().init_pca(&wide).build(),
        Err(Error::DimensionMismatch {
            expected: 3,
            found: 4
        })
    ));
    assert!(matches!(
        ok().init_pca_subspace(&data, 0).build(),
        Err(Error::InvalidParameter(p)) if p.name == "iterations"
    ));
    assert!(matches!(
        ok().weights(&[0.0; 5]).build(),
        Err(Error::WeightShape { .. })
    ));
    let mut w = vec![0.0; 27];
    w[4] = f64::NAN;
    assert!(matches!(
        ok().weights(&w).build(),
        Err(Error::NonFinite(e)) if e.what == "weights" && e.index == Some(4)
    ));
}

#[test]
fn the_builder_debug_is_short() {
    let b = Som::<f32>::builder().rows(50).cols(50).dim(100);
    let text = format!("{b:?}");
    assert!(
        text.len() < 300 && text.contains("dim: Some(100)"),
        "{text}"
    );
}
