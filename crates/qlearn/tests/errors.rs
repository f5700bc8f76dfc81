//! Bad input gives a typed error that names the problem, never a panic.

use qlearn::{
    Agent, Bins, Chain, EpsilonGreedy, Error, Fixed, Greedy, GridWorld, Product, QLearning, QTable,
    Rewards, Sarsa, Softmax, StepSize, Tabular, UpdateRule, run_episode,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{
    ActionId, ActionValues, Constant, Environment, LinearDecay, Policy, Schedule, StateId,
    Transition,
};

fn rng() -> StdRng {
    StdRng::seed_from_u64(0)
}

#[test]
fn tables_refuse_zero_actions_and_out_of_range_indices() {
    assert!(matches!(QTable::new(3, 0, 0.0), Err(Error::NoActions)));
    assert!(matches!(
        QTable::new(3, 2, f64::NAN),
        Err(Error::NonFinite(_))
    ));
    let q = QTable::new(3, 2, 0.0).unwrap();
    let e = q.get(StateId::new(3), ActionId::new(0)).unwrap_err();
    assert!(e.to_string().contains("state 3 is out of range"), "{e}");
    assert!(matches!(
        q.get(StateId::new(0), ActionId::new(2)),
        Err(Error::ActionOutOfRange {
            action: 2,
            n_actions: 2
        })
    ));
    assert!(q.greedy(&StateId::new(9)).is_err());
    assert!(
        q.clone()
            .set(StateId::new(0), ActionId::new(0), f64::INFINITY)
            .is_err()
    );
    assert!(QTable::from_values(2, 0.0, vec![1.0, 2.0, 3.0]).is_err());
    assert!(QTable::from_values(2, 0.0, vec![1.0, f64::NAN]).is_err());
    assert!(QTable::new(usize::MAX, 2, 0.0).is_err());
}

#[test]
fn updates_refuse_bad_discounts_step_sizes_rewards_and_indices() {
    let mut q = QTable::new(2, 2, 0.0).unwrap();
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(1),
        1.0,
        StateId::new(1),
        false,
    );
    let mut r = rng();
    for gamma in [-0.1, 1.5, f64::NAN] {
        let e = QLearning::default()
            .update(&mut q, &t, None, 0.5, gamma, 0, &mut r)
            .unwrap_err();
        assert!(e.to_string().contains("`gamma`"), "{e}");
    }
    for alpha in [0.0, -1.0, 1.01, f64::NAN] {
        let e = QLearning::default()
            .update(&mut q, &t, None, alpha, 0.9, 0, &mut r)
            .unwrap_err();
        assert!(e.to_string().contains("`alpha`"), "{e}");
    }
    let mut nan = t;
    nan.reward = f64::NAN;
    assert!(
        QLearning::default()
            .update(&mut q, &nan, None, 0.5, 0.9, 0, &mut r)
            .is_err()
    );
    let mut far = t;
    far.next_state = StateId::new(7);
    assert!(
        QLearning::default()
            .update(&mut q, &far, None, 0.5, 0.9, 0, &mut r)
            .is_err()
    );
    // SARSA without a next action after a non-terminal step.
    assert!(Sarsa.update(&mut q, &t, None, 0.5, 0.9, 0, &mut r).is_err());
    assert!(
        Sarsa
            .update(&mut q, &t, Some(ActionId::new(5)), 0.5, 0.9, 0, &mut r)
            .is_err()
    );
    assert_eq!(
        q.values(),
        &[0.0; 4],
        "nothing was written by a refused update"
    );
}

#[test]
fn agents_refuse_bad_discounts_and_schedules_leaving_their_range() {
    let make = |gamma: f64, alpha: StepSize| {
        Agent::new(
            Fixed(Tabular::new(2)),
            Greedy,
            QLearning::default(),
            alpha,
            gamma,
            QTable::new(2, 2, 0.0).unwrap(),
        )
    };
    let a = || StepSize::Global(Constant::new(0.5).unwrap().into());
    assert!(make(1.1, a()).is_err());
    assert!(make(-0.5, a()).is_err());
    // A step size that decays to 0 is refused when the agent is made (its bounds reach 0).
    let decaying = StepSize::Global(LinearDecay::new(1.0, 0.0, 3).unwrap().into());
    assert!(make(0.9, decaying).is_err());
    // One whose bounds are not known is refused at the step where it reaches 0.
    struct ZeroFromStep3;
    impl Schedule for ZeroFromStep3 {
        fn value(&self, step: u64) -> f64 {
            if step >= 3 { 0.0 } else { 1.0 }
        }
    }
    let mut agent = Agent::new(
        Fixed(Tabular::new(2)),
        Greedy,
        QLearning::default(),
        StepSize::Global(ZeroFromStep3),
        0.9,
        QTable::new(2, 2, 0.0).unwrap(),
    )
    .unwrap();
    let mut env = Chain::new(50, 1.0).unwrap();
    let e = run_episode(&mut env, &mut agent, 100, Rewards::Total, &mut rng()).unwrap_err();
    assert!(
        matches!(
            e,
            Error::ScheduleOutOfRange {
                name: "step size",
                step: 3,
                ..
            }
        ),
        "{e}"
    );
    assert!(StepSize::visit_count(1.5).is_err());
    let mut fresh = make(0.9, a()).unwrap();
    assert!(matches!(
        fresh.step(0.0, &StateId::new(0), false, false, &mut rng()),
        Err(Error::NotStarted)
    ));
}

#[test]
fn policies_refuse_zero_actions_nan_values_and_bad_rates() {
    let mut r = rng();
    assert!(matches!(
        Greedy.choose(&[], 0, &mut r),
        Err(Error::NoActions)
    ));
    assert!(matches!(
        Greedy.choose(&[0.0, f64::NAN], 0, &mut r),
        Err(Error::NonFinite(_))
    ));
    // An epsilon schedule above 1 (a scaled schedule can get there) is refused where it is
    // given, by its bounds, and so is a temperature of 0 (issue 17, item 8).
    let big = somrl_traits::Scaled::new(Constant::new(1.0).unwrap(), 2.0).unwrap();
    let e = EpsilonGreedy::new(big).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "epsilon" && p.value == 2.0),
        "{e}"
    );
    let e = Softmax::new(Constant::new(0.0).unwrap()).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "temperature"),
        "{e}"
    );
    let e = qlearn::ExpectedSarsa::new(Constant::new(1.5).unwrap()).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "epsilon"),
        "{e}"
    );
    // A schedule of the user's own, without bounds, is still checked at every step.
    struct Doubling;
    impl somrl_traits::Schedule for Doubling {
        fn value(&self, step: u64) -> f64 {
            0.25 * 2f64.powi(step as i32)
        }
    }
    let p = EpsilonGreedy::new(Doubling).unwrap();
    assert!(p.choose(&[0.0, 1.0], 2, &mut r).is_ok());
    assert!(matches!(
        p.choose(&[0.0, 1.0], 3, &mut r),
        Err(Error::ScheduleOutOfRange {
            name: "epsilon",
            step: 3,
            ..
        })
    ));
    let zero = Softmax::new(Doubling).unwrap();
    assert!(zero.choose(&[0.0, 1.0], 0, &mut r).is_ok());
}

#[test]
fn discretizers_and_environments_refuse_bad_input() {
    assert!(matches!(
        Bins::new(vec![1.0, 1.0]),
        Err(Error::BadEdges { index: 1, .. })
    ));
    assert!(Bins::new(vec![f64::NAN]).is_err());
    assert!(Bins::uniform(0.0, 0.0, 3).is_err());
    assert!(Product::new(vec![]).is_err());
    let huge = Bins::uniform(0.0, 1.0, 70_000).unwrap();
    assert!(matches!(
        Product::new(vec![huge.clone(), huge]),
        Err(Error::TooManyStates)
    ));
    assert!(GridWorld::new(0, 3).is_err());
    assert!(GridWorld::new(3, 3).unwrap().with_wall(5, 0).is_err());
    assert!(
        GridWorld::new(3, 3).unwrap().with_wall(0, 0).is_err(),
        "the start"
    );
    assert!(
        GridWorld::new(3, 3)
            .unwrap()
            .with_goal(1, 1, f64::NAN)
            .is_err()
    );
    assert!(
        GridWorld::new(3, 3)
            .unwrap()
            .with_step_reward(f64::INFINITY)
            .is_err()
    );
    assert!(GridWorld::new(3, 3).unwrap().with_time_limit(0).is_err());
    let mut g = GridWorld::new(3, 3).unwrap();
    g.reset(&mut rng()).unwrap();
    assert!(matches!(
        g.step(ActionId::new(4), &mut rng()),
        Err(Error::ActionOutOfRange {
            action: 4,
            n_actions: 4
        })
    ));
    assert!(Chain::new(1, 1.0).is_err());
    assert!(Chain::new(3, 1.0).unwrap().with_slip(1.5).is_err());
    // An agent whose table has a different number of actions from the environment.
    let mut agent = Agent::new(
        Fixed(Tabular::new(9)),
        Greedy,
        QLearning::default(),
        StepSize::Global(Constant::new(0.5).unwrap()),
        0.9,
        QTable::new(9, 3, 0.0).unwrap(),
    )
    .unwrap();
    assert!(matches!(
        run_episode(&mut g, &mut agent, 10, Rewards::Total, &mut rng()),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(run_episode(&mut g, &mut agent, 0, Rewards::Total, &mut rng()).is_err());
}
