//! Saving and loading tables, discretizers, policies and schedules.
#![cfg(feature = "serde")]

use qlearn::{Bins, EpsilonProportional, Product, QTable, StepSize};
use somrl_traits::{ActionId, AnySchedule, Constant, InverseTime, Schedule, StateId};

#[test]
fn a_table_round_trips_and_a_second_cycle_is_byte_identical() {
    let mut q = QTable::new(4, 3, 0.5).unwrap();
    q.set(StateId::new(2), ActionId::new(1), -1.0 / 3.0)
        .unwrap();
    let json = serde_json::to_string(&q).unwrap();
    let back: QTable = serde_json::from_str(&json).unwrap();
    assert_eq!(back, q);
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
}

#[test]
fn corrupted_tables_are_refused() {
    let bad = r#"{"n_actions":3,"initial":0.5,"values":[1.0,2.0]}"#;
    let e = serde_json::from_str::<QTable>(bad).unwrap_err().to_string();
    assert!(e.contains("multiple of the number of actions"), "{e}");
    let zero = r#"{"n_actions":0,"initial":0.5,"values":[]}"#;
    assert!(serde_json::from_str::<QTable>(zero).is_err());
    let edges = r#"{"edges":[3.0,2.0]}"#;
    assert!(serde_json::from_str::<Bins>(edges).is_err());
}

#[test]
fn policies_and_step_sizes_keep_their_schedules_kind() {
    // mushroom-rl #76: a schedule's type was lost on load.
    let lr: AnySchedule = InverseTime::new(1.0, 100.0).unwrap().into();
    let policy = EpsilonProportional::new(lr.clone().scaled(0.25).unwrap()).unwrap();
    let json = serde_json::to_string(&policy).unwrap();
    let back: EpsilonProportional = serde_json::from_str(&json).unwrap();
    assert_eq!(back, policy);
    assert_eq!(back.epsilon().value(100), 0.125);
    let step: StepSize = StepSize::Global(lr);
    let back: StepSize = serde_json::from_str(&serde_json::to_string(&step).unwrap()).unwrap();
    assert_eq!(back, step);
    let p = Product::new(vec![
        Bins::binary(0.5).unwrap(),
        Bins::new(vec![20.0, 40.0]).unwrap(),
    ])
    .unwrap();
    let back: Product = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn policies_out_of_range_are_refused_on_load() {
    // A saved file cannot hold what the constructors refuse: an epsilon of 1.5 (issue 17).
    let eps: AnySchedule = Constant::new(0.5).unwrap().into();
    let json = serde_json::to_string(&qlearn::EpsilonGreedy::new(eps.clone()).unwrap()).unwrap();
    assert!(json.contains("0.5"), "{json}");
    let bad = json.replace("0.5", "1.5");
    let e = serde_json::from_str::<qlearn::EpsilonGreedy>(&bad).unwrap_err();
    assert!(e.to_string().contains("epsilon"), "{e}");
    assert!(serde_json::from_str::<EpsilonProportional>(&bad).is_err());
    assert!(serde_json::from_str::<qlearn::ExpectedSarsa>(&bad).is_err());
    let soft = serde_json::to_string(&qlearn::Softmax::new(eps).unwrap()).unwrap();
    assert!(serde_json::from_str::<qlearn::Softmax>(&soft).is_ok());
    let zero = soft.replace("0.5", "0.0");
    assert!(serde_json::from_str::<qlearn::Softmax>(&zero).is_err());
    // A step size of 2.0 neither.
    let step: StepSize = StepSize::global(Constant::new(0.5).unwrap().into()).unwrap();
    let json = serde_json::to_string(&step).unwrap();
    assert!(serde_json::from_str::<StepSize>(&json).is_ok());
    let e = serde_json::from_str::<StepSize>(&json.replace("0.5", "2.0")).unwrap_err();
    assert!(e.to_string().contains("step_size"), "{e}");
}
