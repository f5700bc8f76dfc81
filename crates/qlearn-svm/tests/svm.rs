//! The SVMs, the generalizer and the classifier on problems with known answers; bad input.

use qlearn::QTable;
use qlearn_svm::{
    BinarySvm, Error, Generalizer, GeneralizerParams, Kernel, LabelRule, SensorClassifier,
    SvmParams, TrainingSet,
};
use rand::SeedableRng;
use somrl_traits::{ActionId, ActionValues, StateId};

fn ring_data() -> (Vec<Vec<f64>>, Vec<bool>) {
    // An inner disc (+1) and an outer ring (-1): separable by an RBF SVM, not by a line.
    let mut x = Vec::new();
    let mut y = Vec::new();
    for i in 0..40 {
        let t = i as f64 * 0.157;
        x.push(vec![0.5 * t.cos(), 0.5 * t.sin()]);
        y.push(true);
        x.push(vec![2.0 * t.cos(), 2.0 * t.sin()]);
        y.push(false);
    }
    (x, y)
}

#[test]
fn an_rbf_svm_classifies_every_training_point_of_a_separable_problem() {
    let (x, y) = ring_data();
    let svm = BinarySvm::fit(
        &x,
        &y,
        SvmParams::new(100.0, Kernel::Rbf { gamma: 1.0 }).unwrap(),
    )
    .unwrap();
    for (xi, yi) in x.iter().zip(&y) {
        assert_eq!(svm.predict(xi).unwrap(), *yi, "{xi:?}");
    }
    assert!(svm.n_support() > 0 && svm.n_support() < x.len());
    assert!(svm.predict(&[0.0, 0.0]).unwrap());
    assert!(!svm.predict(&[3.0, 0.0]).unwrap());
}

#[test]
fn a_linear_svm_separates_two_clusters() {
    let x: Vec<Vec<f64>> = (0..20)
        .map(|i| vec![(i % 10) as f64, if i < 10 { 0.0 } else { 5.0 }])
        .collect();
    let y: Vec<bool> = (0..20).map(|i| i >= 10).collect();
    let svm = BinarySvm::fit(&x, &y, SvmParams::new(10.0, Kernel::Linear).unwrap()).unwrap();
    assert!(x.iter().zip(&y).all(|(a, b)| svm.predict(a).unwrap() == *b));
    assert!(svm.decision(&[4.0, 100.0]).unwrap() > svm.decision(&[4.0, 3.0]).unwrap());
}

#[test]
fn bad_training_sets_are_typed_errors() {
    let p = SvmParams::default();
    assert!(matches!(
        BinarySvm::fit::<Vec<f64>>(&[], &[], p),
        Err(Error::EmptyTrainingSet { .. })
    ));
    let x = vec![vec![0.0], vec![1.0], vec![2.0]];
    let e = BinarySvm::fit(&x, &[true, true, true], p).unwrap_err();
    assert!(matches!(e, Error::SingleClass { n: 3, label: true }), "{e}");
    assert!(e.to_string().contains("both classes"));
    let ragged = vec![vec![0.0], vec![1.0, 2.0]];
    assert!(matches!(
        BinarySvm::fit(&ragged, &[true, false], p),
        Err(Error::FeatureLength { index: 1, .. })
    ));
    let nan = vec![vec![0.0], vec![f64::NAN]];
    assert!(matches!(
        BinarySvm::fit(&nan, &[true, false], p),
        Err(Error::NonFinite(n)) if n.index == Some(1)
    ));
    assert!(matches!(
        BinarySvm::fit(&x, &[true, false], p),
        Err(Error::CountMismatch { .. })
    ));
    let svm = BinarySvm::fit(&x, &[true, false, false], p).unwrap();
    assert!(svm.decision(&[f64::INFINITY]).is_err());
    assert!(svm.decision(&[1.0, 2.0]).is_err());
}

fn line_table() -> (QTable, Vec<StateId>, Vec<Vec<f64>>) {
    // 10 states on a line, 3 actions: 0 best on the left third, 1 in the middle, 2 on the right;
    // action 2 is also never bad on the right edge (a tie there).
    let mut q = QTable::new(10, 3, 0.0).unwrap();
    for s in 0..10 {
        let a = if s < 3 {
            0
        } else if s < 7 {
            1
        } else {
            2
        };
        q.set(StateId::new(s), ActionId::new(a), 1.0).unwrap();
    }
    let states = (0..10).map(StateId::new).collect();
    let feats = (0..10).map(|s| vec![s as f64 / 9.0]).collect();
    (q, states, feats)
}

#[test]
fn the_generalizer_agrees_with_the_greedy_policy_and_interpolates() {
    let (q, states, feats) = line_table();
    let data = TrainingSet::from_table(&q, &states, &feats).unwrap();
    let g = GeneralizerParams::default().fit(&data).unwrap();
    assert_eq!(g.training_agreement().unwrap(), 1.0);
    for (s, f) in states.iter().zip(&feats) {
        assert_eq!(g.greedy(f.as_slice()).unwrap(), q.greedy(s).unwrap());
    }
    // Between states 1 and 2 (both "action 0") and between 4 and 5 (both "action 1").
    assert_eq!(g.greedy(&[1.5 / 9.0][..]).unwrap(), ActionId::new(0));
    assert_eq!(g.greedy(&[4.5 / 9.0][..]).unwrap(), ActionId::new(1));
    assert_eq!(g.decisions(&[0.5]).unwrap().len(), 3);
    assert!(g.constant_actions().is_empty());
    assert!(g.value(&[0.5], ActionId::new(3)).is_err());
    assert!(g.value(&[0.5, 0.5], ActionId::new(0)).is_err());
}

#[test]
fn an_action_that_is_never_good_gets_a_constant_preference() {
    let mut q = QTable::new(4, 2, 0.0).unwrap();
    for s in 0..4 {
        q.set(StateId::new(s), ActionId::new(0), 1.0).unwrap();
    }
    let states: Vec<StateId> = (0..4).map(StateId::new).collect();
    let feats: Vec<Vec<f64>> = (0..4).map(|s| vec![s as f64]).collect();
    let data = TrainingSet::from_table(&q, &states, &feats).unwrap();
    let g = GeneralizerParams::default().fit(&data).unwrap();
    assert_eq!(
        g.constant_actions(),
        vec![ActionId::new(0), ActionId::new(1)]
    );
    assert_eq!(g.greedy(&[10.0][..]).unwrap(), ActionId::new(0));
    assert!(matches!(
        TrainingSet::from_table(&q, &states, &feats[..2]),
        Err(Error::CountMismatch { .. })
    ));
}

#[test]
fn label_rules() {
    assert_eq!(
        LabelRule::Greedy.labels(&[1.0, 1.0, 0.0]).unwrap(),
        vec![true, true, false]
    );
    assert_eq!(
        LabelRule::RelativeMargin(1.0).labels(&[1.0, 0.0]).unwrap(),
        vec![true, true]
    );
    assert!(LabelRule::RelativeMargin(1.5).labels(&[1.0]).is_err());
    assert!(LabelRule::Greedy.labels(&[f64::NAN, 1.0]).is_err());
}

#[test]
fn cross_validation_and_the_parameter_search() {
    let (q, states, feats) = line_table();
    let labels: Vec<Vec<bool>> = states
        .iter()
        .map(|s| LabelRule::Greedy.labels(q.row(*s).unwrap()).unwrap())
        .collect();
    let params = Generalizer::builder()
        .selection(qlearn_svm::Selection::LabelAgreement)
        .build()
        .unwrap();
    // From the table and from its labels: the same folds, the same score.
    let from_q = TrainingSet::from_table(&q, &states, &feats).unwrap();
    let from_labels = TrainingSet::from_labels(&feats, &labels).unwrap();
    let a = params
        .cross_validate(&from_q, &mut rand::rngs::StdRng::seed_from_u64(1))
        .unwrap();
    let b = params
        .cross_validate(&from_labels, &mut rand::rngs::StdRng::seed_from_u64(1))
        .unwrap();
    assert_eq!(a.to_bits(), b.to_bits());
    assert!(a >= 0.7, "{a}");
    let mut rng = rand::rngs::StdRng::seed_from_u64(1);
    let best = params
        .choose(&from_q, &[1.0, 100.0], &[0.1, 1.0, 10.0], &mut rng)
        .unwrap();
    assert!(best.score >= 0.7, "{}", best.score);
    assert!(matches!(best.params.svm().kernel(), Kernel::Rbf { .. }));
    for k in [1, 11] {
        let p = Generalizer::builder().folds(k).build();
        let e = p
            .and_then(|p| p.cross_validate(&from_q, &mut rng))
            .unwrap_err();
        assert!(e.to_string().contains("`folds`"), "{e}");
    }
    assert!(params.choose(&from_q, &[], &[1.0], &mut rng).is_err());
    assert!(params.choose(&from_q, &[1.0], &[-1.0], &mut rng).is_err());
}

#[test]
fn the_sensor_classifier_tells_good_readings_from_bad() {
    // Two IR readings; bad (a bump) when either is high.
    let mut readings = Vec::new();
    let mut rewards = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            let (a, b) = (i as f64 * 100.0, j as f64 * 100.0);
            readings.push(vec![a, b]);
            rewards.push(if a > 600.0 || b > 600.0 { -5.0 } else { -1.0 });
        }
    }
    let c = SensorClassifier::fit(
        &readings,
        &rewards,
        -1.0,
        SvmParams::new(100.0, Kernel::Rbf { gamma: 2.0 }).unwrap(),
    )
    .unwrap();
    let right = readings
        .iter()
        .zip(&rewards)
        .filter(|(r, w)| c.is_good(r).unwrap() == (**w >= -1.0))
        .count();
    assert!(right >= 95, "{right} of 100");
    assert!(c.decision(&[0.0, 0.0]).unwrap() > 0.0);
    assert!(SensorClassifier::fit(&readings, &rewards[..5], -1.0, SvmParams::default()).is_err());
    assert!(SensorClassifier::fit(&readings, &rewards, f64::NAN, SvmParams::default()).is_err());
    let mut bad = rewards.clone();
    bad[3] = f64::NAN;
    assert!(SensorClassifier::fit(&readings, &bad, -1.0, SvmParams::default()).is_err());
}

#[cfg(feature = "serde")]
#[test]
fn a_saved_generalizer_predicts_the_same_after_loading() {
    let (q, states, feats) = line_table();
    let data = TrainingSet::from_table(&q, &states, &feats).unwrap();
    let g = Generalizer::builder()
        .rule(LabelRule::Margin(0.5))
        .build()
        .unwrap()
        .fit(&data)
        .unwrap();
    let json = serde_json::to_string(&g).unwrap();
    let back: Generalizer = serde_json::from_str(&json).unwrap();
    for i in 0..50 {
        let x = [i as f64 / 49.0];
        assert_eq!(g.decisions(&x).unwrap(), back.decisions(&x).unwrap());
    }
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
    // Floats are saved as exact decimal strings (somrl_traits::serde_float).
    let corrupted = json.replacen(r#"["0"]"#, r#"["0","1"]"#, 1);
    assert_ne!(corrupted, json, "{json}");
    assert!(serde_json::from_str::<Generalizer>(&corrupted).is_err());
    let bad_c = json.replacen(r#""c":"10""#, r#""c":-1.0"#, 1);
    assert_ne!(bad_c, json, "{json}");
    assert!(serde_json::from_str::<Generalizer>(&bad_c).is_err());
}
