//! Builders by named parts, every part checked at build() (issue 17, items 2, 6 and 8).

use qlearn::{
    Agent, DoubleQLearning, EpsilonGreedy, EpsilonProportional, Error, ExpectedSarsa, Greedy,
    QLearning, QTable, Sarsa, Softmax, StepSize, Tabular,
};
use somrl_traits::{Constant, InverseTime, LinearDecay};

fn table() -> QTable {
    QTable::builder().n_states(4).n_actions(2).build().unwrap()
}

fn half() -> StepSize<Constant> {
    StepSize::global(Constant::new(0.5).unwrap()).unwrap()
}

fn is_param(e: &Error, name: &str, value: f64) -> bool {
    matches!(e, Error::InvalidParameter(p) if p.name == name && p.value == value)
}

fn missing<T>(r: qlearn::Result<T>) -> &'static str {
    match r {
        Err(Error::MissingPart { part }) => part,
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("built without a part"),
    }
}

#[test]
fn an_agent_builder_names_each_missing_part() {
    let b = Agent::builder;
    let enc = || Tabular::new(4);
    assert!(
        b().fixed(enc())
            .policy(Greedy)
            .step_size(half())
            .gamma(0.9)
            .table(table())
            .build()
            .is_ok()
    );
    let no_encoder = b()
        .policy(Greedy)
        .step_size(half())
        .gamma(0.9)
        .table(table());
    assert_eq!(missing(no_encoder.build()), "encoder");
    let no_policy = b().fixed(enc()).step_size(half()).gamma(0.9).table(table());
    assert_eq!(missing(no_policy.build()), "policy");
    let no_step = b().fixed(enc()).policy(Greedy).gamma(0.9).table(table());
    assert_eq!(missing(no_step.build()), "step_size");
    let no_gamma = b()
        .fixed(enc())
        .policy(Greedy)
        .step_size(half())
        .table(table());
    assert_eq!(missing(no_gamma.build()), "gamma");
    let no_table = b().fixed(enc()).policy(Greedy).step_size(half()).gamma(0.9);
    let e = no_table.build().map(|_| ()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the builder has no `table`: call `.table(..)` before `build()`"
    );
}

#[test]
fn out_of_range_constants_fail_where_they_are_given_not_at_the_first_step() {
    // Issue 17, item 8: `Agent::new` took an epsilon of 1.5 and a step size of 2.0 and failed
    // at the first step.
    let c = |v: f64| Constant::new(v).unwrap();
    assert!(is_param(
        &EpsilonGreedy::new(c(1.5)).unwrap_err(),
        "epsilon",
        1.5
    ));
    assert!(is_param(
        &EpsilonProportional::new(c(1.5)).unwrap_err(),
        "epsilon",
        1.5
    ));
    assert!(is_param(
        &ExpectedSarsa::new(c(1.5)).unwrap_err(),
        "epsilon",
        1.5
    ));
    assert!(is_param(
        &Softmax::new(c(0.0)).unwrap_err(),
        "temperature",
        0.0
    ));
    assert!(is_param(
        &StepSize::global(c(2.0)).unwrap_err(),
        "step_size",
        2.0
    ));
    assert!(is_param(
        &StepSize::global(c(0.0)).unwrap_err(),
        "step_size",
        0.0
    ));
    // The variant itself takes any schedule: the builder checks it, and so does Agent::new,
    // its wrapper.
    let build = |step: StepSize<Constant>, gamma: f64| {
        Agent::builder()
            .fixed(Tabular::new(4))
            .policy(Greedy)
            .step_size(step)
            .gamma(gamma)
            .table(table())
            .build()
            .map(|_| ())
    };
    let e = build(StepSize::Global(c(2.0)), 0.9).unwrap_err();
    assert!(is_param(&e, "step_size", 2.0), "{e}");
    let e = build(StepSize::VisitCount { exponent: 1.5 }, 0.9).unwrap_err();
    assert!(is_param(&e, "exponent", 1.5), "{e}");
    for gamma in [1.5, -0.1] {
        let e = build(half(), gamma).unwrap_err();
        assert!(is_param(&e, "gamma", gamma), "{e}");
    }
    assert!(build(half(), 1.0).is_ok(), "an undiscounted episodic task");
    let e = Agent::new(
        Tabular::new(4),
        Greedy,
        QLearning::default(),
        StepSize::Global(c(2.0)),
        0.9,
        table(),
    )
    .map(|_| ())
    .unwrap_err();
    assert!(is_param(&e, "step_size", 2.0), "{e}");
    // Decaying schedules pass: their values stay above 0 at every step (1e-17 at u64::MAX).
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    assert!(StepSize::global(lr).is_ok());
    assert!(EpsilonProportional::new(lr).is_ok());
    assert!(Softmax::new(lr).is_ok());
    // One that does reach 0 is refused here, not at step 3 (the reviewer's finding): a linear
    // decay to 0, an exponential that underflows to 0 near step 745 time constants.
    let e = StepSize::global(LinearDecay::new(1.0, 0.0, 3).unwrap()).unwrap_err();
    assert!(is_param(&e, "step_size", 0.0), "{e}");
    let e = StepSize::global(somrl_traits::Exponential::new(1.0, 1.0).unwrap()).unwrap_err();
    assert!(is_param(&e, "step_size", 0.0), "{e}");
    assert!(Softmax::new(LinearDecay::new(1.0, 0.0, 10).unwrap()).is_err());
}

#[test]
fn the_builder_is_the_positional_constructor_with_names() {
    let lr = || StepSize::global(Constant::new(0.3).unwrap()).unwrap();
    let rule = DoubleQLearning::for_table(&table());
    let by_name = Agent::builder()
        .fixed(Tabular::new(4))
        .policy(Greedy)
        .update_rule(rule.clone())
        .step_size(lr())
        .gamma(0.8)
        .table(table())
        .build()
        .unwrap();
    let by_place = Agent::new(
        qlearn::Fixed(Tabular::new(4)),
        Greedy,
        rule,
        lr(),
        0.8,
        table(),
    )
    .unwrap();
    assert_eq!(by_name.table(), by_place.table());
    assert_eq!(by_name.rule().second(), by_place.rule().second());
    assert_eq!((by_name.gamma(), by_name.step_size()), (0.8, &lr()));
    // The rule's shape is checked at build: a second table of 3 actions for a table of 2.
    let three = QTable::builder().n_states(4).n_actions(3).build().unwrap();
    let e = Agent::builder()
        .fixed(Tabular::new(4))
        .policy(Greedy)
        .update_rule(DoubleQLearning::for_table(&three))
        .step_size(lr())
        .gamma(0.8)
        .table(table())
        .build()
        .map(|_| ())
        .unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch(_)), "{e}");
    // Any rule: SARSA.
    assert!(
        Agent::builder()
            .fixed(Tabular::new(4))
            .policy(Greedy)
            .update_rule(Sarsa)
            .step_size(lr())
            .gamma(0.8)
            .table(table())
            .build()
            .is_ok()
    );
}

#[test]
fn a_table_builder_checks_every_part_and_matches_the_positional_constructors() {
    let q = QTable::builder()
        .n_states(3)
        .n_actions(2)
        .initial_value(0.5)
        .build()
        .unwrap();
    assert_eq!(q, QTable::new(3, 2, 0.5).unwrap());
    let v = vec![1.0, 2.0, 3.0, 4.0];
    let q = QTable::builder()
        .n_actions(2)
        .initial_value(0.25)
        .values(v.clone())
        .build()
        .unwrap();
    assert_eq!(q, QTable::from_values(2, 0.25, v.clone()).unwrap());
    assert_eq!((q.n_states(), q.initial()), (2, 0.25));
    // With both, the number of states must be the values'.
    let both = QTable::builder().n_actions(2).values(v.clone());
    assert!(both.clone().n_states(2).build().is_ok());
    assert!(matches!(
        both.n_states(3).build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert_eq!(missing(QTable::builder().n_states(2).build()), "n_actions");
    assert!(matches!(
        QTable::builder().n_actions(0).build(),
        Err(Error::NoActions)
    ));
    assert!(matches!(
        QTable::builder().n_actions(3).values(v.clone()).build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(matches!(
        QTable::builder()
            .n_actions(2)
            .values(vec![1.0, f64::NAN])
            .build(),
        Err(Error::NonFinite(n)) if n.what == "Q-value"
    ));
    assert!(matches!(
        QTable::builder().n_actions(2).initial_value(f64::INFINITY).build(),
        Err(Error::NonFinite(n)) if n.what == "initial value"
    ));
    assert_eq!(
        QTable::builder().n_actions(2).build().unwrap().n_states(),
        0
    );
}
