//! Training behaviour, value stability with seeded rngs, and the quality measures.

use rand::SeedableRng;
use rand::rngs::StdRng;
use som_core::{
    Adjacency, AnyNeighborhood, Bubble, Dataset, Gaussian, Lattice, Linear, MexicanHat, Som, Touzet,
};
use somrl_traits::{AdaptiveQuantizer, Constant, Quantizer, StateId};

/// Two well separated clusters in 2-D.
fn clusters() -> Vec<f64> {
    (0..200)
        .flat_map(|i| {
            let (cx, cy) = if i % 2 == 0 { (0.0, 0.0) } else { (10.0, 10.0) };
            let t = i as f64 * 0.7;
            [cx + t.sin(), cy + t.cos()]
        })
        .collect()
}

fn bits(som: &Som<f64>) -> Vec<u64> {
    som.weights_flat().iter().map(|v| v.to_bits()).collect()
}

#[test]
fn shuffled_training_is_reproducible_with_a_seed_and_differs_across_seeds() {
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let run = |seed| {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut som = Som::<f64>::new(
            Lattice::hexagonal(4, 4).unwrap(),
            2,
            Gaussian::minisom(1.5, 0.5, 500).unwrap().into(),
        )
        .unwrap();
        som.init_uniform(&data, &mut rng).unwrap();
        som.train_shuffled(&data, 500, &mut rng).unwrap();
        som
    };
    assert_eq!(bits(&run(7)), bits(&run(7)));
    assert_ne!(bits(&run(7)), bits(&run(8)));
}

#[test]
fn value_stability_of_a_seeded_run() {
    // Fails when a change alters results: update the constants only for an intended change.
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let mut rng = StdRng::seed_from_u64(2026);
    let mut som = Som::<f64>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        Gaussian::minisom(1.0, 0.5, 300).unwrap().into(),
    )
    .unwrap();
    som.init_random_samples(&data, &mut rng).unwrap();
    som.train_shuffled(&data, 300, &mut rng).unwrap();
    let w = som.weights_flat();
    let checksum: f64 = w.iter().enumerate().map(|(i, v)| (i + 1) as f64 * v).sum();
    let qe = som.quantization_error(&data).unwrap();
    eprintln!("checksum {checksum:.12} qe {qe:.12}");
    assert!(
        (checksum - EXPECTED_CHECKSUM).abs() < 1e-9,
        "checksum {checksum:.12}"
    );
    assert!((qe - EXPECTED_QE).abs() < 1e-9, "qe {qe:.12}");
}
const EXPECTED_CHECKSUM: f64 = 1132.609320855227;
const EXPECTED_QE: f64 = 0.523721858853;

#[test]
fn a_trained_map_separates_two_clusters() {
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let mut som = Som::<f64>::new(
        Lattice::rectangular(4, 4).unwrap(),
        2,
        Gaussian::minisom(1.5, 0.5, 2000).unwrap().into(),
    )
    .unwrap();
    som.init_pca(&data).unwrap();
    som.train_ordered(&data, 2000).unwrap();
    let a = som.best_matching_unit(&[0.0, 0.0]).unwrap();
    let b = som.best_matching_unit(&[10.0, 10.0]).unwrap();
    assert!(som.lattice().distance(a, b) >= 2.0);
    assert!(som.quantization_error(&data).unwrap() < 1.0);
    assert!(som.topographic_error(&data).unwrap() <= 0.2);
    let hits = som.hit_counts(&data).unwrap();
    assert_eq!(hits.iter().sum::<usize>(), 200);
    let mapped = som.mapped_units(&data).unwrap();
    assert_eq!(mapped.len(), hits.iter().filter(|h| **h > 0).count());
    let win = som.win_map(&data).unwrap();
    assert_eq!(win.iter().map(Vec::len).collect::<Vec<_>>(), hits);
    // The U-matrix is high between the clusters: its maximum is well above its minimum.
    let u = som.u_matrix();
    let (lo, hi) = u
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
    assert!(hi > 2.0 * lo);
}

#[test]
fn batch_training_converges_like_online_training() {
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let g = Gaussian::new(
        somrl_traits::LinearDecay::new(1.0, 1.0, 20).unwrap().into(),
        somrl_traits::LinearDecay::new(2.0, 0.5, 20).unwrap().into(),
    );
    let mut som = Som::<f64>::new(Lattice::rectangular(4, 4).unwrap(), 2, g.into()).unwrap();
    som.init_pca(&data).unwrap();
    let before = som.quantization_error(&data).unwrap();
    som.train_batch(&data, 20).unwrap();
    let after = som.quantization_error(&data).unwrap();
    assert!(after < before && after < 1.2, "{before} -> {after}");
}

#[test]
fn vsam_linear_neighborhood_as_written_overshoots_at_the_winner() {
    // Eq. 3 at t = 0 with alpha0 = 0.9, d0 = 2: h(0) = 0.9 * 3/2 = 1.35 > 1.
    let n = Linear::vsam(0.9, 2.0, 200).unwrap();
    let mut som = Som::<f64>::with_weights(
        Lattice::rectangular(1, 3).unwrap(),
        1,
        n.clone().into(),
        &[0.0, 5.0, 50.0],
    )
    .unwrap();
    som.update(&[10.0], 1, 0).unwrap();
    let w = som.weights_flat();
    assert!((w[1] - (5.0 + 1.35 * 5.0)).abs() < 1e-12); // past the sample, as written
    assert!((w[0] - 0.9 * 10.0 * 2.0 / 2.0).abs() < 1e-12); // d = 1: h = 0.9 * 2/2
    let mut clamped = Som::<f64>::with_weights(
        Lattice::rectangular(1, 3).unwrap(),
        1,
        n.clamped().into(),
        &[0.0, 5.0, 50.0],
    )
    .unwrap();
    clamped.update(&[10.0], 1, 0).unwrap();
    assert_eq!(clamped.weights_flat()[1], 10.0);
}

#[test]
fn touzet_moves_the_winner_and_its_manhattan_neighbours_only() {
    let mut som = Som::<f64>::new(
        Lattice::rectangular(3, 3).unwrap(),
        1,
        Touzet::default().into(),
    )
    .unwrap();
    som.update(&[1.0], 4, 0).unwrap();
    let w = som.weights_flat();
    assert_eq!(w[4], 0.9);
    for n in [1, 3, 5, 7] {
        assert_eq!(w[n], 0.4);
    }
    for d in [0, 2, 6, 8] {
        assert_eq!(w[d], 0.0);
    }
}

#[test]
fn bubble_cutoff_and_mexican_hat_shapes() {
    let bubble: AnyNeighborhood = Bubble::new(
        Constant::new(0.5).unwrap().into(),
        Constant::new(1.0).unwrap().into(),
    )
    .into();
    let mut som = Som::<f64>::new(Lattice::rectangular(1, 5).unwrap(), 1, bubble).unwrap();
    som.update(&[2.0], 2, 0).unwrap();
    assert_eq!(som.weights_flat()[..], [0.0, 1.0, 1.0, 1.0, 0.0]);

    let g: AnyNeighborhood = Gaussian::new(
        Constant::new(1.0).unwrap().into(),
        Constant::new(10.0).unwrap().into(),
    )
    .into();
    let mut som = Som::<f64>::new(
        Lattice::rectangular(1, 5).unwrap(),
        1,
        g.with_cutoff(1.0).unwrap(),
    )
    .unwrap();
    som.update(&[1.0], 0, 0).unwrap();
    let w = som.weights_flat();
    assert!(w[0] > 0.99 && w[1] > 0.99 && w[2] == 0.0);

    let hat: AnyNeighborhood = MexicanHat::new(
        Constant::new(0.5).unwrap().into(),
        Constant::new(1.0).unwrap().into(),
    )
    .into();
    let mut som = Som::<f64>::new(Lattice::rectangular(1, 4).unwrap(), 1, hat).unwrap();
    som.update(&[1.0], 0, 0).unwrap();
    let w = som.weights_flat();
    assert_eq!(w[0], 0.5);
    assert_eq!(w[1], 0.0);
    assert!(w[2] < 0.0 && w[3] < 0.0); // pushed away beyond sigma
}

#[test]
fn the_map_is_a_quantizer_and_an_adaptive_quantizer() {
    let mut som = Som::<f32>::new(
        Lattice::rectangular(2, 2).unwrap(),
        2,
        Touzet::default().into(),
    )
    .unwrap();
    som.set_weights(&[0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0])
        .unwrap();
    assert_eq!(Quantizer::<[f32]>::n_states(&som), 4);
    assert_eq!(som.quantize(&[0.9f32, 0.8][..]).unwrap(), StateId::new(3));
    assert_eq!(som.quantize(&vec![0.1f32, 0.9]).unwrap(), StateId::new(1));
    let v = nalgebra::DVector::from_vec(vec![1.0f32, 0.1]);
    assert_eq!(som.quantize(&v).unwrap(), StateId::new(2));
    assert!(som.quantize(&vec![1.0f32]).is_err());
    let s = som.adapt(&vec![0.0f32, 0.2], 0).unwrap();
    assert_eq!(s, StateId::new(0));
    assert!((som.unit_weights(0).unwrap()[1] - 0.18).abs() < 1e-6);
    // No type annotation needed (the inherent n_states), and arrays quantize and adapt as
    // slices do.
    assert_eq!(som.n_states(), 4);
    assert_eq!(som.quantize(&[0.9f32, 0.8]).unwrap(), StateId::new(3));
    assert!(som.quantize(&[0.9f32, 0.8, 0.0]).is_err());
    let mut copy = som.clone();
    assert_eq!(copy.adapt(&[1.0f32, 0.1], 1).unwrap(), StateId::new(2));
    som.step(&[1.0f32, 0.1], 1).unwrap();
    assert_eq!(copy.weights_flat(), som.weights_flat());
}

#[test]
fn mean_neighbor_distance_counts_each_pair_once() {
    // 1 x 3 line with weights 0, 1, 3: pairs (0,1) = 1 and (1,2) = 2, mean 1.5.
    let som = Som::<f64>::with_weights(
        Lattice::rectangular(1, 3).unwrap(),
        1,
        Touzet::default().into(),
        &[0.0, 1.0, 3.0],
    )
    .unwrap();
    assert_eq!(som.mean_neighbor_distance(), 1.5);
    assert_eq!(som.u_matrix(), vec![1.0, 1.5, 2.0]);
}

#[test]
fn pca_initialization_spans_one_standard_deviation() {
    // Points on a line y = 2x with x in [-1, 1]: the first component has all the variance.
    let flat: Vec<f64> = (0..101)
        .flat_map(|i| {
            let x = -1.0 + i as f64 / 50.0;
            [x, 2.0 * x]
        })
        .collect();
    let data = Dataset::new(&flat, 2).unwrap();
    let mut som = Som::<f64>::new(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        Touzet::default().into(),
    )
    .unwrap();
    som.init_pca(&data).unwrap();
    let var: f64 = flat
        .chunks(2)
        .map(|p| p[0] * p[0] + p[1] * p[1])
        .sum::<f64>()
        / 100.0;
    // Corner unit (0, 0): mean - sqrt(l1) v1 (- 0 for the empty second component).
    let corner = som.unit_weights(0).unwrap();
    let norm = (corner[0] * corner[0] + corner[1] * corner[1]).sqrt();
    assert!((norm - var.sqrt()).abs() < 1e-9, "{norm} vs {}", var.sqrt());
    // The centre unit sits on the mean.
    let centre = som.unit_weights(4).unwrap();
    assert!(centre[0].abs() < 1e-12 && centre[1].abs() < 1e-12);
}

#[test]
fn f32_and_f64_maps_agree_closely() {
    let flat = clusters();
    let flat32: Vec<f32> = flat.iter().map(|v| *v as f32).collect();
    let g = Gaussian::minisom(1.5, 0.5, 400).unwrap();
    let mut a = Som::<f64>::new(Lattice::rectangular(3, 3).unwrap(), 2, g.clone().into()).unwrap();
    let mut b = Som::<f32>::new(Lattice::rectangular(3, 3).unwrap(), 2, g.into()).unwrap();
    a.train_ordered(&Dataset::new(&flat, 2).unwrap(), 400)
        .unwrap();
    b.train_ordered(&Dataset::new(&flat32, 2).unwrap(), 400)
        .unwrap();
    for (x, y) in a.weights_flat().iter().zip(b.weights_flat().iter()) {
        assert!((x - *y as f64).abs() < 1e-3);
    }
}

#[test]
fn value_stability_of_a_high_dimensional_f32_run() {
    // Distances of 100-dimensional f32 rows go through every lane of the vector kernels and
    // their fixed reduction order; fails when a change alters them (or which unit wins).
    let dim = 100;
    let flat: Vec<f32> = (0..300 * dim)
        .map(|i| ((i as f32 * 0.618).sin() * 3.0).fract())
        .collect();
    let data = Dataset::new(&flat, dim).unwrap();
    let mut rng = StdRng::seed_from_u64(7);
    let mut som = Som::<f32>::new(
        Lattice::hexagonal(5, 4).unwrap(),
        dim,
        Gaussian::minisom(1.5, 0.5, 600).unwrap().into(),
    )
    .unwrap();
    som.init_random_samples(&data, &mut rng).unwrap();
    som.train_shuffled(&data, 600, &mut rng).unwrap();
    let checksum: u64 = som
        .weights_flat()
        .iter()
        .enumerate()
        .map(|(i, v)| (i as u64 + 1).wrapping_mul(u64::from(v.to_bits())))
        .fold(0, u64::wrapping_add);
    let winners: Vec<usize> = som.quantize_all(&data).unwrap();
    let winner_sum: usize = winners.iter().enumerate().map(|(i, w)| i * w).sum();
    let qe = som.quantization_error(&data).unwrap().to_bits();
    eprintln!("checksum {checksum} winners {winner_sum} qe {qe:#x}");
    assert_eq!(
        (checksum, winner_sum, qe),
        (F32_CHECKSUM, F32_WINNER_SUM, F32_QE_BITS)
    );
}
const F32_CHECKSUM: u64 = 4233874444502656;
const F32_WINNER_SUM: usize = 444609;
const F32_QE_BITS: u64 = 0x4004981ef62b058e;

#[test]
fn debug_is_short_and_leaves_out_the_codebook() {
    let g = Gaussian::minisom(3.0, 0.5, 1000).unwrap();
    let som = Som::<f32>::new(Lattice::rectangular(50, 50).unwrap(), 100, g.into()).unwrap();
    let text = format!("{som:?}");
    assert!(text.len() < 300, "{} chars: {text}", text.len());
    for part in [
        "50 x 50 Rectangular Planar",
        "dim: 100",
        "Gaussian",
        "Euclidean",
        "2500 units x 100 f32",
    ] {
        assert!(text.contains(part), "{part} missing from {text}");
    }
}

#[test]
fn topographic_error_with_lattice_and_minisom_adjacency() {
    // A 3 x 3 map with weights on a line: unit k at (w_k, 0). By hand:
    // (0.4, 0): winner 0 at (0, 0), runner-up 4 (w = 1) at (1, 1), a diagonal;
    // (-0.9, 0): winner 0, runner-up 8 (w = -2) at (2, 2), two rows and columns away;
    // (10.2, 0): winner 1 at (0, 1), runner-up 4 at (1, 1), directly below.
    let w: Vec<f64> = [0.0, 10.0, 20.0, 30.0, 1.0, 50.0, 60.0, 70.0, -2.0]
        .iter()
        .flat_map(|v| [*v, 0.0])
        .collect();
    let data = Dataset::new(&[0.4, 0.0, -0.9, 0.0, 10.2, 0.0], 2).unwrap();
    let rect = Som::<f64>::with_weights(
        Lattice::rectangular(3, 3).unwrap(),
        2,
        Touzet::default().into(),
        &w,
    )
    .unwrap();
    assert_eq!(
        rect.topographic_error_with(&data, Adjacency::Lattice)
            .unwrap(),
        2.0 / 3.0
    );
    assert_eq!(rect.topographic_error(&data).unwrap(), 2.0 / 3.0);
    assert_eq!(
        rect.topographic_error_with(&data, Adjacency::MiniSom)
            .unwrap(),
        1.0 / 3.0
    );
    // On a hexagonal lattice both are the 6 neighbours. Row 1 is shifted right by half a unit,
    // so (1, 1) at x = 1.5 is a neighbour of (0, 1) but not of (0, 0) (squared distance 3),
    // and (2, 2) is two rows away: 2 of 3 samples.
    let hex = Som::<f64>::with_weights(
        Lattice::hexagonal(3, 3).unwrap(),
        2,
        Touzet::default().into(),
        &w,
    )
    .unwrap();
    for adjacency in [Adjacency::Lattice, Adjacency::MiniSom] {
        assert_eq!(
            hex.topographic_error_with(&data, adjacency).unwrap(),
            2.0 / 3.0
        );
    }
}

#[test]
fn training_continues_from_a_step_as_one_run() {
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let g: AnyNeighborhood = Gaussian::minisom(1.5, 0.5, 1000).unwrap().into();
    let fresh = || {
        let mut som = Som::<f64>::new(Lattice::rectangular(4, 4).unwrap(), 2, g.clone()).unwrap();
        som.init_pca(&data).unwrap();
        som
    };
    // Online, in order: 300 + 450 + 250 steps are the 1000 steps of one run, bit for bit.
    let mut once = fresh();
    once.train_ordered(&data, 1000).unwrap();
    let mut chunked = fresh();
    let mut t = 0;
    for steps in [300, 450, 250] {
        t = chunked.train_ordered_from(&data, t, steps).unwrap();
    }
    assert_eq!(t, 1000);
    assert_eq!(bits(&chunked), bits(&once));
    // Restarting at step 0 instead (the old behaviour) gives other weights.
    let mut restarted = fresh();
    restarted.train_ordered(&data, 500).unwrap();
    restarted.train_ordered(&data, 500).unwrap();
    assert_ne!(bits(&restarted), bits(&once));

    // Batch: 3 + 4 epochs are the 7 of one run.
    let mut once = fresh();
    once.train_batch(&data, 7).unwrap();
    let mut chunked = fresh();
    let e = chunked.train_batch_from(&data, 0, 3).unwrap();
    assert_eq!(chunked.train_batch_from(&data, e, 4).unwrap(), 7);
    assert_eq!(bits(&chunked), bits(&once));

    // Shuffled: the step count goes on; each call begins a pass.
    let mut rng = StdRng::seed_from_u64(3);
    let mut som = fresh();
    let t = som.train_shuffled_from(&data, 0, 200, &mut rng).unwrap();
    assert_eq!(
        som.train_shuffled_from(&data, t, 200, &mut rng).unwrap(),
        400
    );

    // A step count past u64::MAX is refused before any step.
    let mut som = fresh();
    let before = bits(&som);
    let e = som.train_ordered_from(&data, u64::MAX, 1).unwrap_err();
    assert!(
        matches!(e, som_core::Error::InvalidParameter(p) if p.name == "steps"),
        "{e}"
    );
    let e = som.train_batch_from(&data, u64::MAX - 1, 2).unwrap_err();
    assert!(
        matches!(e, som_core::Error::InvalidParameter(p) if p.name == "epochs"),
        "{e}"
    );
    assert!(
        som.train_shuffled_from(&data, u64::MAX, 5, &mut rng)
            .is_err()
    );
    assert_eq!(bits(&som), before);
    // Zero steps from the last step are fine.
    assert_eq!(
        som.train_ordered_from(&data, u64::MAX, 0).unwrap(),
        u64::MAX
    );
}

#[test]
fn batch_training_ignores_the_learning_rate() {
    let flat = clusters();
    let data = Dataset::new(&flat, 2).unwrap();
    let batch = |alpha: f64| {
        let g = Gaussian::new(
            Constant::new(alpha).unwrap().into(),
            Constant::new(1.2).unwrap().into(),
        );
        let mut som = Som::<f64>::new(Lattice::rectangular(3, 3).unwrap(), 2, g.into()).unwrap();
        som.init_pca(&data).unwrap();
        som.train_batch(&data, 5).unwrap();
        bits(&som)
    };
    // The weighted mean divides the learning rate out: a power of two, exactly.
    assert_eq!(batch(1.0), batch(0.25));
    // A rate of 0 makes every h 0: no unit moves.
    let g = Gaussian::new(
        Constant::new(0.0).unwrap().into(),
        Constant::new(1.2).unwrap().into(),
    );
    let mut som = Som::<f64>::new(Lattice::rectangular(3, 3).unwrap(), 2, g.into()).unwrap();
    som.init_pca(&data).unwrap();
    let before = bits(&som);
    som.train_batch(&data, 5).unwrap();
    assert_eq!(bits(&som), before);
}
