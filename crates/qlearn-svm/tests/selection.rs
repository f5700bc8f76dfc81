//! Issue 17: one API from a Q-table or from labels, the selection criteria, the scaling option
//! and the builder's checks.

use qlearn::QTable;
use qlearn_svm::{
    BinarySvm, Error, Generalizer, Kernel, LabelRule, Scaling, Selection, SvmParams, TrainingSet,
};
use rand::SeedableRng;
use somrl_traits::{ActionId, StateId};

fn rng() -> rand::rngs::StdRng {
    rand::rngs::StdRng::seed_from_u64(3)
}

/// 12 states on a line, 3 actions, the best action changing every 4 states, with a noisy
/// greedy action at states 5 and 9 and a second-best action of value 0.5 everywhere.
fn table() -> (QTable, Vec<StateId>, Vec<[f64; 1]>) {
    let mut q = QTable::new(12, 3, 0.0).unwrap();
    for s in 0..12 {
        let best = match s {
            5 => 2,
            9 => 0,
            _ => s / 4,
        };
        q.set(StateId::new(s), ActionId::new(best), 1.0).unwrap();
        q.set(StateId::new(s), ActionId::new((best + 1) % 3), 0.5)
            .unwrap();
    }
    let states = (0..12).map(StateId::new).collect();
    let features = (0..12).map(|s| [s as f64 / 11.0]).collect();
    (q, states, features)
}

#[test]
fn features_as_arrays_slices_and_vectors_train_the_same_generalizer() {
    let (q, states, arrays) = table();
    let vectors: Vec<Vec<f64>> = arrays.iter().map(|a| a.to_vec()).collect();
    let slices: Vec<&[f64]> = arrays.iter().map(|a| &a[..]).collect();
    let params = Generalizer::builder().build().unwrap();
    let g = |data: TrainingSet| params.fit(&data).unwrap();
    let a = g(TrainingSet::from_table(&q, &states, &arrays).unwrap());
    let v = g(TrainingSet::from_table(&q, &states, &vectors).unwrap());
    let s = g(TrainingSet::from_table(&q, &states, &slices).unwrap());
    for x in [0.0, 0.33, 0.71, 1.0] {
        let d = a.decisions(&[x]).unwrap();
        assert_eq!(d, v.decisions(&[x]).unwrap());
        assert_eq!(d, s.decisions(&[x]).unwrap());
    }
}

#[test]
fn fit_cross_validation_and_choice_work_from_a_table_and_from_its_labels_alike() {
    let (q, states, features) = table();
    let rule = LabelRule::Margin(0.6);
    let labels: Vec<Vec<bool>> = states
        .iter()
        .map(|s| rule.labels(q.row(*s).unwrap()).unwrap())
        .collect();
    let from_q = TrainingSet::from_table(&q, &states, &features).unwrap();
    let from_labels = TrainingSet::from_labels(&features, &labels).unwrap();
    let params = Generalizer::builder().rule(rule).folds(4).build().unwrap();
    let (gq, gl) = (
        params.fit(&from_q).unwrap(),
        params.fit(&from_labels).unwrap(),
    );
    assert_eq!(gq.decisions(&[0.4]).unwrap(), gl.decisions(&[0.4]).unwrap());
    let cq = params.cross_validate(&from_q, &mut rng()).unwrap();
    let cl = params.cross_validate(&from_labels, &mut rng()).unwrap();
    assert_eq!(cq.to_bits(), cl.to_bits());
    let grid = ([1.0, 100.0], [0.5, 5.0]);
    let bq = params
        .choose(&from_q, &grid.0, &grid.1, &mut rng())
        .unwrap();
    let bl = params
        .choose(&from_labels, &grid.0, &grid.1, &mut rng())
        .unwrap();
    assert_eq!(bq, bl);
    // The choice keeps the searched parameters other than C and gamma.
    assert_eq!(bq.params.rule(), rule);
    assert_eq!(bq.params.folds(), 4);
}

#[test]
fn greedy_agreement_asks_for_the_tables_own_choice_where_label_agreement_takes_any_good_action() {
    let (q, states, features) = table();
    let data = TrainingSet::from_table(&q, &states, &features).unwrap();
    // Every action is within a margin of 2 of the best: every prediction agrees with a label.
    let by = |selection| {
        Generalizer::builder()
            .rule(LabelRule::Margin(2.0))
            .selection(selection)
            .folds(4)
            .build()
            .unwrap()
            .cross_validate(&data, &mut rng())
            .unwrap()
    };
    assert_eq!(by(Selection::LabelAgreement), 1.0);
    let greedy = by(Selection::GreedyAgreement);
    assert!(greedy < 1.0, "{greedy}");
    // With values 1, 0.5 and 0 the regret of a non-greedy action is 0.5 or 1.
    let regret = by(Selection::Regret);
    assert!((-1.0..0.0).contains(&regret), "{regret}");
    assert!(regret >= -(1.0 - greedy) - 1e-12, "{regret} {greedy}");
}

#[test]
fn visit_counts_weight_the_held_out_states() {
    let (q, states, features) = table();
    let plain = TrainingSet::from_table(&q, &states, &features).unwrap();
    let params = Generalizer::builder()
        .selection(Selection::GreedyAgreement)
        .folds(12)
        .build()
        .unwrap();
    let unweighted = params.cross_validate(&plain, &mut rng()).unwrap();
    assert!(unweighted > 0.0 && unweighted < 1.0, "{unweighted}");
    // Equal counts change nothing.
    let equal = plain.clone().with_visits(&[7; 12]).unwrap();
    assert_eq!(
        params.cross_validate(&equal, &mut rng()).unwrap().to_bits(),
        unweighted.to_bits()
    );
    // One state alone counts: its held-out prediction is right or wrong, 1 or 0.
    for s in 0..12 {
        let mut visits = [0; 12];
        visits[s] = 5;
        let one = plain.clone().with_visits(&visits).unwrap();
        let a = params.cross_validate(&one, &mut rng()).unwrap();
        assert!(a == 0.0 || a == 1.0, "state {s}: {a}");
    }
    // The label agreement ignores the counts.
    let label = Generalizer::builder()
        .selection(Selection::LabelAgreement)
        .folds(12)
        .build()
        .unwrap();
    let mut visits = [0; 12];
    visits[0] = 1;
    let one = plain.clone().with_visits(&visits).unwrap();
    assert_eq!(
        label.cross_validate(&one, &mut rng()).unwrap().to_bits(),
        label.cross_validate(&plain, &mut rng()).unwrap().to_bits()
    );
    assert!(matches!(
        plain.clone().with_visits(&[1; 3]),
        Err(Error::CountMismatch { .. })
    ));
    let e = plain.with_visits(&[0; 12]).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "visits"),
        "{e}"
    );
}

#[test]
fn choose_by_maximizes_the_users_score() {
    let (q, states, features) = table();
    let data = TrainingSet::from_table(&q, &states, &features).unwrap();
    let params = Generalizer::builder().build().unwrap();
    // A score that prefers gamma 5 and, among those, the largest C.
    let best = params
        .choose_by(&data, &[1.0, 10.0, 100.0], &[0.5, 5.0, 50.0], |g| {
            let Kernel::Rbf { gamma } = g.params().kernel() else {
                return Ok(-1e9);
            };
            Ok(-(gamma - 5.0).abs() + g.params().c() / 1e3)
        })
        .unwrap();
    assert_eq!(best.params.svm().c(), 100.0);
    assert_eq!(best.params.svm().kernel(), Kernel::Rbf { gamma: 5.0 });
    assert_eq!(best.score, 0.1);
    let e = params
        .choose_by(&data, &[1.0], &[1.0], |_| Ok(f64::NAN))
        .unwrap_err();
    assert!(
        matches!(&e, Error::NonFinite(n) if n.what == "score"),
        "{e}"
    );
    let e = params
        .choose_by(&data, &[1.0], &[1.0], |_| {
            Err(Error::Solver("the user's own failure".into()))
        })
        .unwrap_err();
    assert!(e.to_string().contains("the user's own failure"), "{e}");
}

/// The problem the decision values below were recorded on, before scaling was an option
/// (commit 30089c0): features of two scales, labels mixed.
fn two_scales() -> (Vec<Vec<f64>>, Vec<bool>) {
    let x = (0..12)
        .map(|i| vec![i as f64 * 3.0 + 1.0, ((i * 7) % 5) as f64 * 100.0])
        .collect();
    let y = (0..12).map(|i| (i * 5) % 3 == 0 || i > 8).collect();
    (x, y)
}

#[test]
fn standardized_features_give_the_decision_values_of_before_bit_for_bit() {
    let (x, y) = two_scales();
    let queries = [[2.0, 50.0], [17.5, 310.0], [40.0, -20.0]];
    let recorded: [(SvmParams, [u64; 3]); 2] = [
        (
            SvmParams::new(10.0, Kernel::Rbf { gamma: 0.5 }).unwrap(),
            [
                4606716677346947212,
                13821770999933171837,
                4612452302650851714,
            ],
        ),
        (
            SvmParams::new(1.0, Kernel::Linear).unwrap(),
            [
                13820532420018381990,
                13828367714853957782,
                4613311862107731755,
            ],
        ),
    ];
    for (p, bits) in recorded {
        assert_eq!(p.scaling(), Scaling::Standardize);
        for params in [p, p.with_scaling(Scaling::Standardize)] {
            let svm = BinarySvm::fit(&x, &y, params).unwrap();
            let got: Vec<u64> = queries
                .iter()
                .map(|q| svm.decision(q).unwrap().to_bits())
                .collect();
            assert_eq!(got, bits, "{params:?}");
        }
    }
}

#[test]
fn without_scaling_the_kernel_sees_the_raw_features() {
    let (x, y) = two_scales();
    let p = SvmParams::new(10.0, Kernel::Rbf { gamma: 0.5 }).unwrap();
    let standardized = BinarySvm::fit(&x, &y, p).unwrap();
    let raw = BinarySvm::fit(&x, &y, p.with_scaling(Scaling::None)).unwrap();
    // Raw, the second component (steps of 100) puts every pair of samples exp(-5000) apart:
    // each training point is its own support vector and the model memorizes.
    assert_eq!(raw.n_support(), x.len());
    for (xi, yi) in x.iter().zip(&y) {
        assert_eq!(raw.predict(xi).unwrap(), *yi);
    }
    let q = [17.5, 310.0];
    assert_ne!(
        standardized.decision(&q).unwrap(),
        raw.decision(&q).unwrap()
    );
    // The option reaches the generalizer and is saved with it.
    let labels: Vec<[bool; 2]> = y.iter().map(|b| [*b, !*b]).collect();
    let data = TrainingSet::from_labels(&x, &labels).unwrap();
    let g = Generalizer::builder()
        .gamma(0.5)
        .scaling(Scaling::None)
        .build()
        .unwrap()
        .fit(&data)
        .unwrap();
    assert_eq!(g.params().scaling(), Scaling::None);
    assert_eq!(g.decisions(&q).unwrap()[0], {
        let p10 = SvmParams::new(10.0, Kernel::Rbf { gamma: 0.5 }).unwrap();
        BinarySvm::fit(&x, &y, p10.with_scaling(Scaling::None))
            .unwrap()
            .decision(&q)
            .unwrap()
    });
    #[cfg(feature = "serde")]
    {
        let json = serde_json::to_string(&g).unwrap();
        assert!(json.contains(r#""scaling":"None""#), "{json}");
        let back: Generalizer = serde_json::from_str(&json).unwrap();
        assert_eq!(back.decisions(&q).unwrap(), g.decisions(&q).unwrap());
        // A file saved before the option loads standardized, as it was saved.
        let old = json.replace(r#","scaling":"None""#, "");
        assert_ne!(old, json);
        let back: Generalizer = serde_json::from_str(&old).unwrap();
        assert_eq!(back.params().scaling(), Scaling::Standardize);
    }
}

#[test]
fn the_builder_checks_every_parameter_at_build() {
    let name = |b: qlearn_svm::GeneralizerBuilder| match b.build() {
        Err(Error::InvalidParameter(p)) => p.name,
        other => panic!("{other:?}"),
    };
    let b = Generalizer::builder;
    assert_eq!(name(b().c(0.0)), "c");
    assert_eq!(name(b().c(SvmParams::MAX_C * 2.0)), "c");
    assert_eq!(name(b().gamma(-1.0)), "gamma");
    assert_eq!(
        name(b().kernel(Kernel::Rbf {
            gamma: f64::INFINITY
        })),
        "gamma"
    );
    assert_eq!(name(b().rule(LabelRule::Margin(f64::NAN))), "margin");
    assert_eq!(name(b().rule(LabelRule::RelativeMargin(1.5))), "fraction");
    assert_eq!(name(b().folds(0)), "folds");
    assert_eq!(name(b().folds(1)), "folds");
    let p = b()
        .kernel(Kernel::Linear)
        .c(3.0)
        .scaling(Scaling::None)
        .selection(Selection::Regret)
        .folds(7)
        .build()
        .unwrap();
    assert_eq!(
        (p.svm().c(), p.svm().kernel(), p.svm().scaling()),
        (3.0, Kernel::Linear, Scaling::None)
    );
    assert_eq!((p.selection(), p.folds()), (Selection::Regret, 7));
    assert_eq!(p.to_builder().build().unwrap(), p);
    assert_eq!(
        b().build().unwrap(),
        qlearn_svm::GeneralizerParams::default()
    );
}
