//! The traits behind `dyn`: different worlds in one `Vec`, run by one loop; a boxed policy in an
//! agent. Boxed, each gives the same episodes as unboxed for the same seed.

use qlearn::{
    Agent, Chain, EpsilonGreedy, FiniteMdp, FrozenLake, GridWorld, QTable, Rewards, Softmax,
    StepSize, StickyActions, Tabular, Taxi, TimeLimit,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{
    ActionId, Constant, DynEnvironment, DynPolicy, Environment, Outcome, Policy, StateId,
};

type World = Box<dyn DynEnvironment<Observation = StateId, Error = qlearn::Error>>;

/// Trains Q-learning with epsilon-greedy 0.2 on `env` for `episodes` episodes; the final table.
fn train<Env>(env: &mut Env, n_states: usize, episodes: u32, seed: u64) -> QTable
where
    Env: Environment<Observation = StateId>,
{
    let mut agent = Agent::builder()
        .fixed(Tabular::new(n_states))
        .policy(EpsilonGreedy::new(Constant::new(0.2).unwrap()).unwrap())
        .step_size(StepSize::global(Constant::new(0.1).unwrap()).unwrap())
        .gamma(0.95)
        .table(
            QTable::builder()
                .n_states(n_states)
                .n_actions(env.n_actions())
                .build()
                .unwrap(),
        )
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..episodes {
        qlearn::run_episode(env, &mut agent, 200, Rewards::Total, &mut rng).unwrap();
    }
    agent.table().clone()
}

fn worlds() -> Vec<(usize, World)> {
    let s = StateId::new;
    let two_armed = FiniteMdp::builder()
        .n_states(2)
        .n_actions(2)
        .outcome(s(0), ActionId::new(0), Outcome::new(s(1), 1.0, 0.5, true))
        .outcome(s(0), ActionId::new(1), Outcome::new(s(1), 0.5, 1.0, true))
        .outcome(s(0), ActionId::new(1), Outcome::new(s(1), 0.5, 0.0, true))
        .build()
        .unwrap();
    vec![
        (
            5,
            Box::new(Chain::new(5, 1.0).unwrap().with_slip(0.1).unwrap()),
        ),
        (48, Box::new(GridWorld::cliff_walking())),
        (2, Box::new(two_armed)),
        (16, Box::new(FrozenLake::four_by_four(true))),
        (
            64,
            Box::new(TimeLimit::new(FrozenLake::eight_by_eight(false), 200).unwrap()),
        ),
        (
            500,
            Box::new(StickyActions::new(Taxi::new(), 0.25).unwrap()),
        ),
    ]
}

#[test]
fn different_worlds_in_one_vec_are_run_by_one_loop_as_unboxed() {
    let mut boxed = worlds();
    let tables: Vec<QTable> = boxed
        .iter_mut()
        .map(|(n, world)| train(world, *n, 30, 7))
        .collect();
    assert_eq!(tables.len(), 6);
    assert_eq!(
        tables.iter().map(QTable::n_actions).collect::<Vec<_>>(),
        [2, 4, 2, 4, 4, 6]
    );
    // Each table is the one the same world gives unboxed, bit for bit.
    assert_eq!(
        tables[0],
        train(
            &mut Chain::new(5, 1.0).unwrap().with_slip(0.1).unwrap(),
            5,
            30,
            7
        )
    );
    assert_eq!(tables[1], train(&mut GridWorld::cliff_walking(), 48, 30, 7));
    assert_eq!(
        tables[3],
        train(&mut FrozenLake::four_by_four(true), 16, 30, 7)
    );
    assert_eq!(
        tables[5],
        train(
            &mut StickyActions::new(Taxi::new(), 0.25).unwrap(),
            500,
            30,
            7
        )
    );
    // Learning happened: the cliff's and the taxi's tables moved from 0.
    assert!(tables[1].values().iter().any(|v| *v != 0.0));
    assert!(tables[5].values().iter().any(|v| *v != 0.0));
    // The dyn methods themselves, on a world behind a reference.
    let (_, world) = &mut boxed[3];
    let w: &mut dyn DynEnvironment<Observation = StateId, Error = qlearn::Error> = &mut **world;
    let mut rng = StdRng::seed_from_u64(0);
    assert_eq!(w.dyn_n_actions(), 4);
    assert_eq!(w.dyn_reset(&mut rng).unwrap(), StateId::new(0));
    assert!(w.dyn_step(ActionId::new(9), &mut rng).is_err());
}

/// Trains on the slippery 4 x 4 lake with `policy`; the final table.
fn train_lake<P: Policy>(policy: P) -> QTable
where
    qlearn::Error: From<P::Error>,
{
    let mut agent = Agent::builder()
        .fixed(Tabular::new(16))
        .policy(policy)
        .step_size(StepSize::visit_count(0.8).unwrap())
        .gamma(0.95)
        .table(QTable::builder().n_states(16).n_actions(4).build().unwrap())
        .build()
        .unwrap();
    let mut env = FrozenLake::four_by_four(true);
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..200 {
        qlearn::run_episode(&mut env, &mut agent, 100, Rewards::Total, &mut rng).unwrap();
    }
    agent.table().clone()
}

#[test]
fn a_boxed_policy_chosen_at_run_time_drives_an_agent_as_unboxed() {
    let epsilon = || EpsilonGreedy::new(Constant::new(0.3).unwrap()).unwrap();
    let softmax = || Softmax::new(Constant::new(0.5).unwrap()).unwrap();
    let boxed = |soft: bool| -> Box<dyn DynPolicy<Error = qlearn::Error>> {
        if soft {
            Box::new(softmax())
        } else {
            Box::new(epsilon())
        }
    };
    let boxed_eps = train_lake(boxed(false));
    let boxed_soft = train_lake(boxed(true));
    assert_ne!(boxed_eps, boxed_soft);
    // The same agents, unboxed: the same tables, bit for bit.
    assert_eq!(boxed_eps, train_lake(epsilon()));
    assert_eq!(boxed_soft, train_lake(softmax()));
    // A boxed Send policy is a policy too.
    let send: Box<dyn DynPolicy<Error = qlearn::Error> + Send> = Box::new(epsilon());
    assert_eq!(train_lake(send), boxed_eps);
}
