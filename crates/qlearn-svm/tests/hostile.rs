//! Issue 15's reproducers for qlearn-svm: each panicked, loaded a malformed file or gave a
//! non-finite model before its fix, and gives a typed error (or a finite answer) now.

use qlearn_svm::{BinarySvm, Error, Generalizer, Kernel, LabelRule, SvmParams, TrainingSet};

fn line(n: usize) -> Vec<Vec<f64>> {
    (0..n).map(|i| vec![i as f64]).collect()
}

fn left_right(n: usize) -> Vec<Vec<bool>> {
    (0..n).map(|i| vec![i < n / 2, i >= n / 2]).collect()
}

#[test]
fn a_ragged_label_row_is_an_error() {
    // Row 3 has one label: when it was held out in cross-validation, `labels[i][a]` indexed
    // past it (a panic for some seeds). Labels are now checked once, when the set is made.
    let features = line(8);
    let mut labels = left_right(8);
    labels[3] = vec![true];
    let e = TrainingSet::from_labels(&features, &labels).unwrap_err();
    assert!(
        matches!(
            e,
            Error::LabelLength {
                index: 3,
                expected: 2,
                found: 1
            }
        ),
        "{e}"
    );
    // A missing row, an empty row.
    let e = TrainingSet::from_labels(&features, &labels[..7]);
    assert!(matches!(e, Err(Error::CountMismatch { .. })), "{e:?}");
    let empty = vec![Vec::new(); 8];
    let e = TrainingSet::from_labels(&features, &empty);
    assert!(
        matches!(e, Err(Error::LabelLength { index: 0, .. })),
        "{e:?}"
    );
}

#[test]
fn training_sets_above_the_maximum_are_refused_before_the_solver_runs() {
    // The solver's kernel matrix is n x n: 20,000 samples would take 3.2 GB.
    let n = BinarySvm::MAX_SAMPLES + 1;
    let x = line(n);
    let y: Vec<bool> = (0..n).map(|i| i % 2 == 0).collect();
    let e = BinarySvm::fit(&x, &y, SvmParams::default()).unwrap_err();
    assert!(e.to_string().contains("MAX_SAMPLES = 8192"), "{e}");
    let labels = left_right(n);
    let e = TrainingSet::from_labels(&x, &labels);
    assert!(matches!(e, Err(Error::TooManySamples { .. })), "{e:?}");
}

#[test]
fn features_spanning_all_of_f64_give_a_finite_model() {
    // Their variance overflowed: the scale was inf and every standardized feature 0, so the
    // SVM saw one point labelled both ways.
    let x = vec![
        vec![-f64::MAX],
        vec![-f64::MAX / 2.0],
        vec![f64::MAX / 2.0],
        vec![f64::MAX],
    ];
    let y = [false, false, true, true];
    let svm = BinarySvm::fit(&x, &y, SvmParams::new(10.0, Kernel::Linear).unwrap()).unwrap();
    for (xi, yi) in x.iter().zip(y) {
        let f = svm.decision(xi).unwrap();
        assert!(f.is_finite());
        assert_eq!(f >= 0.0, yi, "{xi:?}: {f}");
    }
}

#[test]
fn a_decision_value_that_overflows_is_an_error() {
    // Features of spread 1e-6; a query at 1e300 is 1e306 standard deviations away: a linear
    // decision value of that size times the weights overflows.
    let x: Vec<Vec<f64>> = (0..4).map(|i| vec![i as f64 * 1e-6]).collect();
    let y = [false, false, true, true];
    let svm = BinarySvm::fit(&x, &y, SvmParams::new(10.0, Kernel::Linear).unwrap()).unwrap();
    let e = svm.decision(&[f64::MAX]).unwrap_err();
    assert!(e.to_string().contains("decision value"), "{e}");
    assert!(svm.decision(&[1.0]).unwrap().is_finite());
    // The RBF decision far away is finite: -rho.
    let rbf = BinarySvm::fit(&x, &y, SvmParams::default()).unwrap();
    assert!(rbf.decision(&[f64::MAX]).unwrap().is_finite());
    assert!(rbf.decision(&[-f64::MAX]).unwrap().is_finite());
}

#[test]
fn a_relative_margin_over_values_of_both_signs_near_the_maximum() {
    // The range overflowed to inf; a fraction of 0 then gave 0 x inf = NaN and every action,
    // the best one too, was labelled bad.
    let q = [f64::MAX, -f64::MAX, 0.0];
    assert_eq!(
        LabelRule::RelativeMargin(0.0).labels(&q).unwrap(),
        vec![true, false, false]
    );
    assert_eq!(
        LabelRule::RelativeMargin(0.25).labels(&q).unwrap(),
        vec![true, false, false]
    );
    assert_eq!(
        LabelRule::RelativeMargin(0.5).labels(&q).unwrap(),
        vec![true, false, true]
    );
    assert_eq!(
        LabelRule::RelativeMargin(1.0).labels(&q).unwrap(),
        vec![true, true, true]
    );
}

#[test]
fn a_constant_action_does_not_answer_for_a_nan_feature() {
    // Action 1 is bad in every state: a constant -1, which was given for NaN features too.
    use qlearn::QTable;
    use somrl_traits::{ActionId, ActionValues, StateId};
    let mut q = QTable::new(4, 2, 0.0).unwrap();
    for s in 0..4 {
        q.set(StateId::new(s), ActionId::new(0), 1.0).unwrap();
    }
    let states: Vec<StateId> = (0..4).map(StateId::new).collect();
    let data = TrainingSet::from_table(&q, &states, &line(4)).unwrap();
    let g = Generalizer::builder().build().unwrap().fit(&data).unwrap();
    assert_eq!(g.constant_actions().len(), 2);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for a in 0..2 {
            let e = g.value(&[x][..], ActionId::new(a)).unwrap_err();
            assert!(matches!(e, Error::NonFinite(_)), "{e}");
        }
        assert!(g.greedy(&[x][..]).is_err());
    }
    assert_eq!(g.greedy(&[1.5][..]).unwrap(), ActionId::new(0));
}

#[cfg(feature = "serde")]
mod loaders {
    use super::*;
    use qlearn::QTable;
    use somrl_traits::{ActionId, StateId};

    fn saved() -> String {
        let mut q = QTable::new(4, 2, 0.0).unwrap();
        for s in 0..4 {
            q.set(StateId::new(s), ActionId::new(usize::from(s < 2)), 1.0)
                .unwrap();
        }
        let states: Vec<StateId> = (0..4).map(StateId::new).collect();
        let data = TrainingSet::from_table(&q, &states, &line(4)).unwrap();
        let g = Generalizer::builder().build().unwrap().fit(&data).unwrap();
        serde_json::to_string(&g).unwrap()
    }

    #[test]
    fn a_generalizer_with_one_label_row_for_four_feature_rows_is_refused() {
        let json = saved();
        assert!(serde_json::from_str::<Generalizer>(&json).is_ok());
        let one_row = json.replace(
            r#""labels":[[false,true],[false,true],[true,false],[true,false]]"#,
            r#""labels":[[false,true]]"#,
        );
        assert_ne!(one_row, json, "{json}");
        let e = serde_json::from_str::<Generalizer>(&one_row).unwrap_err();
        assert!(e.to_string().contains("label rows: 1 given for 4"), "{e}");
        let ragged = json.replace(r#"[true,false]]"#, r#"[true]]"#);
        assert_ne!(ragged, json);
        let e = serde_json::from_str::<Generalizer>(&ragged).unwrap_err();
        assert!(e.to_string().contains("label row 3 has 1 labels"), "{e}");
    }

    #[test]
    fn a_generalizer_file_with_a_bad_rule_or_too_many_samples_is_refused() {
        let json = saved();
        let bad_rule = json.replace(r#""rule":"Greedy""#, r#""rule":{"Margin":-1.0}"#);
        assert_ne!(bad_rule, json, "{json}");
        let e = serde_json::from_str::<Generalizer>(&bad_rule).unwrap_err();
        assert!(e.to_string().contains("`margin`"), "{e}");
        // 8193 samples in 90 kB: refused before the solver builds its 537 MB kernel matrix.
        let n = BinarySvm::MAX_SAMPLES + 1;
        let features: Vec<String> = (0..n).map(|i| format!("[{i}]")).collect();
        let labels: Vec<&str> = (0..n)
            .map(|i| if i % 2 == 0 { "[true]" } else { "[false]" })
            .collect();
        let big = format!(
            r#"{{"rule":"Greedy","params":{{"c":10.0,"kernel":{{"Rbf":{{"gamma":1.0}}}}}},"features":[{}],"labels":[{}]}}"#,
            features.join(","),
            labels.join(",")
        );
        let e = serde_json::from_str::<Generalizer>(&big).unwrap_err();
        assert!(e.to_string().contains("MAX_SAMPLES"), "{e}");
        // A C of 1e308 made a four-row file take seconds to load (the solver refits on load).
        // (floats are saved as exact decimal strings; a plain number is read too)
        let huge_c = json.replace(r#""c":"10""#, r#""c":1e308"#);
        assert_ne!(huge_c, json, "{json}");
        let e = serde_json::from_str::<Generalizer>(&huge_c).unwrap_err();
        assert!(e.to_string().contains("MAX_C"), "{e}");
    }
}
