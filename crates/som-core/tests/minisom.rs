//! MiniSom 2.3.6 equivalence: the documented configuration reproduces its
//! `train(data, T, random_order=False)` weight for weight from the same initial weights.
//! Reference data: benches/compare/minisom_reference.py.

use som_core::{Dataset, Gaussian, Lattice, Som};

#[derive(serde::Deserialize)]
struct Reference {
    cases: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    rows: usize,
    cols: usize,
    dim: usize,
    steps: u64,
    sigma: f64,
    learning_rate: f64,
    data: Vec<f64>,
    initial_weights: Vec<f64>,
    final_weights: Vec<f64>,
    quantization_error: f64,
}

fn reference() -> Reference {
    serde_json::from_str(include_str!("data/minisom_reference.json")).unwrap()
}

#[test]
fn ordered_online_training_matches_minisom_to_1e_9() {
    let cases = reference().cases;
    assert_eq!(cases.len(), 3);
    for case in cases {
        let lattice = Lattice::rectangular(case.rows, case.cols).unwrap();
        let g = Gaussian::minisom(case.sigma, case.learning_rate, case.steps).unwrap();
        let mut som =
            Som::<f64>::with_weights(lattice, case.dim, g.into(), &case.initial_weights).unwrap();
        let data = Dataset::new(&case.data, case.dim).unwrap();
        som.train_ordered(&data, case.steps).unwrap();
        let worst = som
            .weights_flat()
            .iter()
            .zip(&case.final_weights)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{}: max |diff| = {worst:e}", case.name);
        let qe = som.quantization_error(&data).unwrap();
        assert!((qe - case.quantization_error).abs() < 1e-9, "{}", case.name);
    }
}

#[test]
fn training_really_moved_the_weights() {
    // Guards the test above against a reference whose training did nothing.
    for case in reference().cases {
        let moved = case
            .initial_weights
            .iter()
            .zip(&case.final_weights)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(moved > 0.1, "{}", case.name);
    }
}
