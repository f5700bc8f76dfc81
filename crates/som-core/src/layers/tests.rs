//! Layers against a hand computation and against kohonen's documented definition.

use super::*;
use crate::{Distance, Gaussian, Lattice};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// A block distance of the reference computation.
type Dist = fn(&[f64], &[f64]) -> f64;

fn som(units: usize, dim: usize, weights: &[f64]) -> Som<f64> {
    let g = Gaussian::minisom(1.0, 0.5, 100).unwrap();
    Som::with_weights(
        Lattice::rectangular(1, units).unwrap(),
        dim,
        g.into(),
        weights,
    )
    .unwrap()
}

#[test]
fn the_winner_is_the_weighted_sum_computed_by_hand() {
    // Blocks: "sonar" (2, sum of squares, u = 1), "bumper" (1, Euclidean, u = 3, so W = 1/4, 3/4).
    let layers = Layers::new(vec![
        Layer::<f64>::new("sonar", 2, BlockDistance::SumOfSquares),
        Layer::new("bumper", 1, BlockDistance::Euclidean).weight(3.0),
    ])
    .unwrap();
    assert_eq!(layers.weights(), &[0.25, 0.75]);
    let w = [
        0.0, 0.0, 2.0, /**/ 1.0, 1.0, 0.0, /**/ 3.0, 0.0, 1.0,
    ];
    let m = som(3, 3, &w);
    let x = [1.0, 0.0, 1.0];
    // unit 0: 0.25 * (1 + 0) + 0.75 * 1 = 1.0
    // unit 1: 0.25 * (0 + 1) + 0.75 * 1 = 1.0  (a tie: the lower index)
    // unit 2: 0.25 * (4 + 0) + 0.75 * 0 = 1.0  (a tie too)
    for (j, want) in [1.0, 1.0, 1.0].iter().enumerate() {
        assert_eq!(layers.distance(&x, &w[j * 3..j * 3 + 3]), *want);
    }
    assert_eq!(m.best_matching_unit_by(&x, &layers).unwrap(), 0);
    let x = [1.5, 0.0, 0.5];
    // unit 0: 0.25 * 2.25 + 0.75 * 1.5 = 1.6875; unit 1: 0.25 * 1.25 + 0.75 * 0.5 = 0.6875;
    // unit 2: 0.25 * 2.25 + 0.75 * 0.5 = 0.9375.
    assert_eq!(
        layers.block_distances(&x, &w[3..6]).unwrap(),
        vec![1.25, 0.5]
    );
    assert!(layers.block_distances(&x, &w[3..5]).is_err());
    assert!(layers.distance(&x, &w[3..5]).is_nan());
    assert_eq!(m.best_matching_unit_by(&x, &layers).unwrap(), 1);
    // Per-dimension weights: the sonar's second beam counts 10 times: unit 2 wins
    // (0.25 * 2.25 + 0.75 * 0.5) against unit 1 (0.25 * (0.25 + 10) + 0.75 * 0.5).
    let weighted = Layers::new(vec![
        Layer::<f64>::new("sonar", 2, BlockDistance::SumOfSquares)
            .dimension_weights(vec![1.0, 10.0]),
        Layer::new("bumper", 1, BlockDistance::Euclidean).weight(3.0),
    ])
    .unwrap();
    assert_eq!(weighted.distance(&x, &w[3..6]), 0.25 * 10.25 + 0.75 * 0.5);
    assert_eq!(m.best_matching_unit_by(&x, &weighted).unwrap(), 2);
}

/// kohonen 3.0's supersom, written out from its documentation and R source for this test:
/// user.weights / sum, distance.weights = 1 / mean object distance of each layer over the
/// initial codes, weights = user * distance / sum; the winner minimises sum_l weights_l d_l.
fn kohonen_weights(user: &[f64], codes: &[Vec<Vec<f64>>], dist: &[Dist]) -> Vec<f64> {
    let us: f64 = user.iter().sum();
    let user: Vec<f64> = user.iter().map(|u| u / us).collect();
    let dw: Vec<f64> = codes
        .iter()
        .zip(dist)
        .map(|(layer, d)| {
            let mut v = Vec::new();
            for i in 0..layer.len() {
                for j in i + 1..layer.len() {
                    v.push(d(&layer[i], &layer[j]));
                }
            }
            1.0 / (v.iter().sum::<f64>() / v.len() as f64)
        })
        .collect();
    let raw: Vec<f64> = user.iter().zip(&dw).map(|(u, d)| u * d).collect();
    let s: f64 = raw.iter().sum();
    raw.iter().map(|r| r / s).collect()
}

#[test]
fn normalized_layers_follow_kohonens_definition() {
    let mut rng = StdRng::seed_from_u64(4);
    let (units, lens) = (12, [3usize, 2, 4]);
    let dim: usize = lens.iter().sum();
    // Layers on very different scales: metres, 0/1 bumpers, motor speeds in the hundreds.
    let scale = [1.0, 0.1, 300.0];
    let mut codebook = Vec::new();
    for _ in 0..units {
        for (l, n) in lens.iter().enumerate() {
            codebook.extend((0..*n).map(|_| rng.random::<f64>() * scale[l]));
        }
    }
    let user = [1.0, 2.0, 0.5];
    fn sos(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
    }
    fn euc(a: &[f64], b: &[f64]) -> f64 {
        sos(a, b).sqrt()
    }
    fn man(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum()
    }
    let dists: [Dist; 3] = [sos, euc, man];
    let mut layers = Layers::new(vec![
        Layer::<f64>::new("sonar", 3, BlockDistance::SumOfSquares).weight(user[0]),
        Layer::new("bumpers", 2, BlockDistance::Euclidean).weight(user[1]),
        Layer::new("motors", 4, BlockDistance::Manhattan).weight(user[2]),
    ])
    .unwrap();
    let m = som(units, dim, &codebook);
    layers
        .normalize_on(&Dataset::new(&m.weights_flat(), dim).unwrap())
        .unwrap();
    let split = |row: &[f64]| {
        let mut o = 0;
        lens.iter()
            .map(|n| {
                o += n;
                row[o - n..o].to_vec()
            })
            .collect::<Vec<_>>()
    };
    let per_layer: Vec<Vec<Vec<f64>>> = (0..3)
        .map(|l| codebook.chunks(dim).map(|r| split(r)[l].clone()).collect())
        .collect();
    let want = kohonen_weights(&user, &per_layer, &dists);
    for (a, b) in layers.weights().iter().zip(&want) {
        assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    }
    assert!((layers.weights().iter().sum::<f64>() - 1.0).abs() < 1e-12);
    for _ in 0..200 {
        let x: Vec<f64> = lens
            .iter()
            .enumerate()
            .flat_map(|(l, n)| (0..*n).map(move |_| scale[l]).collect::<Vec<_>>())
            .map(|s| rng.random::<f64>() * s)
            .collect();
        let xs = split(&x);
        let d: Vec<f64> = codebook
            .chunks(dim)
            .map(|w| {
                let ws = split(w);
                (0..3).map(|l| want[l] * dists[l](&xs[l], &ws[l])).sum()
            })
            .collect();
        let best = (0..units).fold(0, |b, j| if d[j] < d[b] { j } else { b });
        let mut sorted = d.clone();
        sorted.sort_by(f64::total_cmp);
        if sorted[1] - sorted[0] > 1e-9 * sorted[0] {
            assert_eq!(m.best_matching_unit_by(&x, &layers).unwrap(), best);
        }
    }
}

#[test]
fn training_by_a_distance_matches_the_plain_path_and_any_thread_count() {
    let mut rng = StdRng::seed_from_u64(5);
    let flat: Vec<f64> = (0..300 * 5).map(|_| rng.random::<f64>() * 1e4).collect();
    let data = Dataset::new(&flat, 5).unwrap();
    let g = Gaussian::minisom(1.5, 0.5, 900).unwrap();
    let mut plain = Som::<f64>::new(Lattice::rectangular(4, 4).unwrap(), 5, g.into()).unwrap();
    plain.init_pca(&data).unwrap();
    let mut by = plain.clone();
    plain.train_ordered(&data, 900).unwrap();
    by.train_ordered_by(&data, 900, &Distance::Euclidean)
        .unwrap();
    assert_eq!(plain.weights_flat(), by.weights_flat());
    let (mut r1, mut r2) = (StdRng::seed_from_u64(1), StdRng::seed_from_u64(1));
    plain.train_shuffled(&data, 400, &mut r1).unwrap();
    by.train_shuffled_by(&data, 400, &mut r2, &Distance::Euclidean)
        .unwrap();
    assert_eq!(plain.weights_flat(), by.weights_flat());
    let one = Layers::new(vec![Layer::new("all", 5, BlockDistance::SumOfSquares)]).unwrap();
    let runs: Vec<Vec<f64>> = [1, 3]
        .iter()
        .map(|&t| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap();
            pool.install(|| {
                let mut s = plain.clone();
                s.train_batch_by(&data, 4, &one).unwrap();
                s.weights_flat().into_owned()
            })
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
    let mut b = plain.clone();
    b.train_batch(&data, 4).unwrap();
    assert_eq!(b.weights_flat().into_owned(), runs[0]);
    // A user distance through the trait: a closure.
    let l1 = |x: &[f64], w: &[f64]| x.iter().zip(w).map(|(a, b)| (a - b).abs()).sum::<f64>();
    let m = plain.clone().with_distance(Distance::Manhattan);
    for x in data.samples().take(50) {
        assert_eq!(
            plain.best_matching_unit_by(x, &l1).unwrap(),
            m.best_matching_unit(x).unwrap()
        );
    }
}

#[test]
fn bad_layers_are_refused() {
    let b = BlockDistance::SumOfSquares;
    assert!(matches!(
        Layers::<f64>::new(vec![]),
        Err(Error::EmptyData { .. })
    ));
    let bad = |l: Vec<Layer<f64>>| match Layers::new(l) {
        Err(Error::InvalidParameter(p)) => p.name,
        other => panic!("{other:?}"),
    };
    assert_eq!(bad(vec![Layer::new("a", 0, b)]), "layer length");
    assert_eq!(
        bad(vec![Layer::new("a", 1, b), Layer::new("a", 1, b)]),
        "layer names"
    );
    assert_eq!(bad(vec![Layer::new("a", 1, b).weight(0.0)]), "layer weight");
    assert_eq!(
        bad(vec![Layer::new("a", 1, b).weight(f64::NAN)]),
        "layer weight"
    );
    assert_eq!(
        bad(vec![Layer::new("a", 2, b).dimension_weights(vec![1.0])]),
        "dimension weights"
    );
    assert_eq!(
        bad(vec![Layer::new("a", 1, b).dimension_weights(vec![-1.0])]),
        "dimension weights"
    );
    let custom = Layer::custom("c", 1, |_: &[f64], _: &[f64]| 0.0).dimension_weights(vec![1.0]);
    assert_eq!(bad(vec![custom]), "dimension weights");
    // A block whose rows are all alike cannot be normalized (kohonen: non-informative layer).
    let mut l = Layers::new(vec![Layer::<f64>::new("a", 1, b), Layer::new("b", 1, b)]).unwrap();
    let rows = Dataset::new(&[0.0, 1.0, 0.0, 2.0], 2).unwrap();
    assert!(matches!(
        l.normalize_on(&rows),
        Err(Error::InvalidParameter(_))
    ));
    assert_eq!(l.weights(), &[0.5, 0.5]);
    let one = Dataset::new(&[0.0, 1.0], 2).unwrap();
    assert!(matches!(
        l.normalize_on(&one),
        Err(Error::TooFewSamples { .. })
    ));
    let m = som(2, 3, &[0.0; 6]);
    assert!(matches!(
        m.best_matching_unit_by(&[0.0; 2], &l),
        Err(Error::DimensionMismatch { .. })
    ));
    // Layers of dimension 2 on a map of dimension 3: an error, not a slice out of range.
    assert!(matches!(
        m.best_matching_unit_by(&[0.0; 3], &l),
        Err(Error::DimensionMismatch {
            expected: 3,
            found: 2
        })
    ));
    let data = Dataset::new(&[0.0; 6], 3).unwrap();
    let mut m2 = m.clone();
    assert!(m2.train_ordered_by(&data, 3, &l).is_err());
    assert!(m2.train_batch_by(&data, 1, &l).is_err());
    assert!(m2.step_by(&[0.0; 3], 0, &l).is_err());
    assert!(m.quantize_all_by(&data, &l).is_err());
}

/// Regression (review): two valid weights whose sum overflows (each finite and > 0, as the
/// docs ask) were refused as "weights whose sum is finite"; only their ratios matter.
#[test]
fn huge_layer_weights_are_relative() {
    let layers = Layers::<f64>::new(vec![
        Layer::new("a", 1, BlockDistance::Euclidean).weight(f64::MAX),
        Layer::new("b", 1, BlockDistance::Euclidean).weight(f64::MAX / 4.0),
    ])
    .unwrap();
    assert_eq!(layers.weights(), &[0.8, 0.2]);
}

/// Regression (review): a custom block distance made for another length (a nested `Layers` of
/// dimension 3 on a block of 2) was accepted, and then every distance was NaN and the winner
/// unit 0 whatever the sample; it is refused when the layers are built.
#[test]
fn a_custom_block_distance_of_another_dimension_is_refused() {
    let inner = Layers::<f64>::new(vec![Layer::new("i", 3, BlockDistance::Euclidean)]).unwrap();
    let outer = Layers::new(vec![
        Layer::custom("nested", 2, inner.clone()),
        Layer::new("b", 1, BlockDistance::Euclidean),
    ]);
    assert!(matches!(outer, Err(Error::DimensionMismatch { .. })));
    let ok = Layers::new(vec![Layer::custom("nested", 3, inner)]).unwrap();
    assert_eq!(ok.distance(&[0.0, 0.0, 0.0], &[3.0, 0.0, 4.0]), 5.0);
}

/// Regression (review): the check for distinct names compared each block's with every earlier
/// one, so 100,000 blocks (a crafted file) took 20.7 s; with a set it takes about 20 ms (both
/// measured in this test profile). The bound leaves a wide margin for a loaded machine.
#[test]
fn many_blocks_are_checked_in_linear_time() {
    let start = std::time::Instant::now();
    let blocks: Vec<Layer<f64>> = (0..100_000)
        .map(|i| Layer::new(format!("block {i}"), 1, BlockDistance::Euclidean))
        .collect();
    assert_eq!(Layers::new(blocks).unwrap().dim(), 100_000);
    assert!(start.elapsed() < std::time::Duration::from_secs(5));
}
