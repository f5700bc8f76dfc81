//! The U-matrix's unit values against MiniSom 2.3.6's `distance_map(scaling="mean")` on
//! hexagonal maps (which MiniSom divides by its maximum). Reference data:
//! benches/compare/minisom_distance_map.py.

use som_core::{Lattice, Som, Touzet};
use som_plot::UMatrix;

#[derive(serde::Deserialize)]
struct Reference {
    cases: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    x: usize,
    y: usize,
    dim: usize,
    /// MiniSom's weights[x][y][k], flat.
    weights: Vec<f64>,
    /// MiniSom's distance_map[x][y], flat.
    distance_map: Vec<f64>,
}

#[test]
fn hexagonal_unit_values_are_minisoms_mean_distance_map_before_normalization() {
    let reference: Reference =
        serde_json::from_str(include_str!("data/minisom_distance_map.json")).unwrap();
    assert_eq!(reference.cases.len(), 2);
    for case in reference.cases {
        // MiniSom's unit (x, y) is som-core's (row y, column x) on a hexagonal lattice.
        let (rows, cols) = (case.y, case.x);
        let lattice = Lattice::hexagonal(rows, cols).unwrap();
        let mut weights = vec![0.0; rows * cols * case.dim];
        for x in 0..case.x {
            for y in 0..case.y {
                for k in 0..case.dim {
                    weights[(y * cols + x) * case.dim + k] =
                        case.weights[(x * case.y + y) * case.dim + k];
                }
            }
        }
        let som = Som::<f64>::with_weights(lattice, case.dim, Touzet::default().into(), &weights)
            .unwrap();
        let u = UMatrix::of(&som).unwrap();
        let values = u.units().values();
        let max = u.units().range().1;
        for x in 0..case.x {
            for y in 0..case.y {
                let ours = values[y * cols + x] / max;
                let theirs = case.distance_map[x * case.y + y];
                assert!(
                    (ours - theirs).abs() < 1e-12,
                    "{}: unit x {x} y {y}: {ours} vs MiniSom {theirs}",
                    case.name
                );
            }
        }
    }
}
