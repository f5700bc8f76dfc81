//! Serde round trips, and validation of what is loaded.
#![cfg(feature = "serde")]

use somrl_traits::{
    ActionId, AnySchedule, Constant, Exponential, InverseTime, LinearDecay, Schedule, StateId,
    Transition,
};

#[test]
fn schedules_round_trip_with_their_kind() {
    let lr: AnySchedule = InverseTime::new(1.0, 100.0).unwrap().into();
    let all = vec![
        lr.clone(),
        lr.clone().scaled(3.0).unwrap(),
        Constant::new(0.9).unwrap().into(),
        LinearDecay::new(0.5, 0.0, 200).unwrap().into(),
        Exponential::new(3.0, 50.0).unwrap().into(),
    ];
    let json = serde_json::to_string(&all).unwrap();
    let back: Vec<AnySchedule> = serde_json::from_str(&json).unwrap();
    assert_eq!(all, back);
    for (a, b) in all.iter().zip(&back) {
        assert_eq!(a.value(123).to_bits(), b.value(123).to_bits());
    }
    // A second cycle gives the same bytes (mushroom-rl #130 broke on this).
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
}

#[test]
fn a_loaded_schedule_is_validated() {
    let bad = r#"{"inverse_time":{"initial":1.0,"k":-3.0}}"#;
    let err = serde_json::from_str::<AnySchedule>(bad).unwrap_err();
    assert!(err.to_string().contains("`k`"), "{err}");
    let bad = r#"{"linear_decay":{"start":1.0,"end":0.0,"steps":0}}"#;
    assert!(serde_json::from_str::<AnySchedule>(bad).is_err());
    let bad = r#"{"scaled":{"inner":{"constant":{"value":1.0}},"factor":-2.0}}"#;
    assert!(serde_json::from_str::<AnySchedule>(bad).is_err());
}

#[test]
fn ids_and_transitions_round_trip() {
    let t = Transition::new(
        StateId::new(4),
        ActionId::new(2),
        -1.0,
        StateId::new(9),
        true,
    );
    let json = serde_json::to_string(&t).unwrap();
    assert!(json.contains("\"state\":4"));
    assert_eq!(serde_json::from_str::<Transition>(&json).unwrap(), t);
}
