//! MiniSom 2.3.6 equivalence of the queries: `activate`, `activation_response`, `labels_map`,
//! `distance_map` (sum and mean) and the majority vote of MiniSom's classification example, on
//! a rectangular and a hexagonal map with the same weights.
//! Reference data: benches/compare/minisom_labels_reference.py.

use som_core::{DistanceMapScaling, Lattice, Som, Touzet, Vote};
use std::collections::BTreeMap;

#[derive(serde::Deserialize)]
struct Reference {
    cases: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    x: usize,
    y: usize,
    topology: String,
    dim: usize,
    weights_xy: Vec<f64>,
    data: Vec<f64>,
    labels: Vec<u32>,
    probes: Vec<f64>,
    activate_xy: Vec<Vec<f64>>,
    winners_xy: Vec<[usize; 2]>,
    activation_response_xy: Vec<f64>,
    labels_map: Vec<(usize, usize, BTreeMap<String, usize>)>,
    distance_map_sum_xy: Vec<f64>,
    distance_map_mean_xy: Vec<f64>,
    classify_data: Vec<u32>,
}

impl Case {
    fn hexagonal(&self) -> bool {
        self.topology == "hexagonal"
    }

    /// som-core's unit for MiniSom's [x, y]: rows = x on a rectangular map, rows = y on a
    /// hexagonal one (whose odd rows are MiniSom's shifted odd y lines).
    fn unit(&self, x: usize, y: usize) -> usize {
        if self.hexagonal() {
            y * self.x + x
        } else {
            x * self.y + y
        }
    }

    /// A per-unit MiniSom array (x-major) in som-core's unit order.
    fn to_units<V: Copy + Default>(&self, xy: &[V]) -> Vec<V> {
        let mut out = vec![V::default(); self.x * self.y];
        for x in 0..self.x {
            for y in 0..self.y {
                out[self.unit(x, y)] = xy[x * self.y + y];
            }
        }
        out
    }

    fn som(&self) -> Som<f64> {
        let lattice = if self.hexagonal() {
            Lattice::hexagonal(self.y, self.x)
        } else {
            Lattice::rectangular(self.x, self.y)
        }
        .unwrap();
        let mut weights = vec![0.0; self.weights_xy.len()];
        for x in 0..self.x {
            for y in 0..self.y {
                let (from, to) = ((x * self.y + y) * self.dim, self.unit(x, y) * self.dim);
                weights[to..to + self.dim].copy_from_slice(&self.weights_xy[from..from + self.dim]);
            }
        }
        Som::with_weights(lattice, self.dim, Touzet::default().into(), &weights).unwrap()
    }
}

fn cases() -> Vec<Case> {
    let r: Reference =
        serde_json::from_str(include_str!("data/minisom_labels_reference.json")).unwrap();
    assert_eq!(r.cases.len(), 2);
    r.cases
}

fn assert_close(name: &str, what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{name} {what}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * w.abs().max(1.0),
            "{name} {what}[{i}]: {g} vs MiniSom {w}"
        );
    }
}

#[test]
fn activate_matches_minisom_to_1e_12() {
    for case in cases() {
        let som = case.som();
        let mut d = vec![0.0; som.n_units()];
        for (p, want) in case.probes.chunks(case.dim).zip(&case.activate_xy) {
            som.activate(p, &mut d).unwrap();
            assert_close(&case.name, "activate", &d, &case.to_units(want), 1e-12);
        }
    }
}

#[test]
fn winners_and_activation_response_match_minisom_exactly() {
    for case in cases() {
        let som = case.som();
        let data = som_core::Dataset::new(&case.data, case.dim).unwrap();
        let winners = som.quantize_all(&data).unwrap();
        for (w, [x, y]) in winners.iter().zip(&case.winners_xy) {
            assert_eq!(*w, case.unit(*x, *y), "{}", case.name);
        }
        let want: Vec<usize> = case
            .to_units(&case.activation_response_xy)
            .iter()
            .map(|&v| v as usize)
            .collect();
        assert_eq!(
            som.activation_response(&data).unwrap(),
            want,
            "{}",
            case.name
        );
        // Some unit is hit by nothing, so the prediction's fall-back is exercised below.
        assert!(want.contains(&0), "{}", case.name);
    }
}

#[test]
fn labels_map_matches_minisom_exactly() {
    for case in cases() {
        let som = case.som();
        let data = som_core::Dataset::new(&case.data, case.dim).unwrap();
        let labels = som.labels_map(&data, &case.labels).unwrap();
        let mut want = vec![BTreeMap::new(); som.n_units()];
        for (x, y, counts) in &case.labels_map {
            want[case.unit(*x, *y)] = counts
                .iter()
                .map(|(l, n)| (l.parse::<u32>().unwrap(), *n))
                .collect::<BTreeMap<_, _>>();
        }
        for (u, want) in want.iter().enumerate() {
            let got: BTreeMap<u32, usize> = labels.unit(u).iter().copied().collect();
            assert_eq!(&got, want, "{} unit {u}", case.name);
        }
    }
}

#[test]
fn majority_prediction_matches_minisom_classification_example() {
    for case in cases() {
        let som = case.som();
        let data = som_core::Dataset::new(&case.data, case.dim).unwrap();
        let labels = som.labels_map(&data, &case.labels).unwrap();
        for (i, (x, want)) in case
            .data
            .chunks(case.dim)
            .zip(&case.classify_data)
            .enumerate()
        {
            let got = som.predict(x, &labels, Vote::Majority).unwrap();
            assert_eq!(got, want, "{} sample {i}", case.name);
        }
    }
}

#[test]
fn distance_map_matches_minisom_to_1e_12() {
    for case in cases() {
        let som = case.som();
        for (scaling, want) in [
            (DistanceMapScaling::Sum, &case.distance_map_sum_xy),
            (DistanceMapScaling::Mean, &case.distance_map_mean_xy),
        ] {
            let got = som.distance_map(scaling);
            assert_close(
                &case.name,
                "distance_map",
                &got,
                &case.to_units(want),
                1e-12,
            );
        }
    }
}
