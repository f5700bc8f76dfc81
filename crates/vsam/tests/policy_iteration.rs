//! Policy iteration and modified policy iteration against value iteration, on recorded and
//! explicit models, for several discounts and every way of valuing unrecorded pairs.

use qlearn::GridWorld;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use somrl_traits::{ActionId, Environment, StateId, Transition};
use vsam::{
    Error, ExplicitModel, ModifiedPolicyIteration, Outcome, PolicyIteration, StateActionMap,
    TransitionModel, Unvisited, ValueIteration,
};

/// `steps` random actions in `env`, recorded (a restart after every terminal step).
fn recorded(mut env: GridWorld, steps: usize, seed: u64) -> StateActionMap {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut map = StateActionMap::new(env.n_states(), 4).unwrap();
    let mut s = env.reset(&mut rng).unwrap();
    for _ in 0..steps {
        let a = ActionId::new(rng.random_range(0..4));
        let out = env.step(a, &mut rng).unwrap();
        map.record(&Transition::new(
            s,
            a,
            out.reward,
            out.observation,
            out.terminated,
        ))
        .unwrap();
        s = if out.terminated {
            env.reset(&mut rng).unwrap()
        } else {
            out.observation
        };
    }
    map
}

/// A random stochastic MDP: 1 to 3 outcomes a pair, rewards in [-1, 1], some terminal.
fn random_model(n_states: usize, n_actions: usize, seed: u64) -> ExplicitModel {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut m = ExplicitModel::new(n_states, n_actions).unwrap();
    for s in 0..n_states {
        for a in 0..n_actions {
            let k = rng.random_range(1..4);
            let w: Vec<f64> = (0..k).map(|_| rng.random::<f64>() + 0.1).collect();
            let total: f64 = w.iter().sum();
            let mut outs: Vec<Outcome> = w
                .iter()
                .map(|wi| {
                    Outcome::new(
                        StateId::new(rng.random_range(0..n_states)),
                        wi / total,
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() < 0.1,
                    )
                })
                .collect();
            // Probabilities summing to 1 exactly enough for the model's check.
            let sum: f64 = outs.iter().map(|o| o.probability).sum();
            outs[0].probability += 1.0 - sum;
            m.set(StateId::new(s), ActionId::new(a), outs).unwrap();
        }
    }
    m
}

/// The random model sampled `steps` times from random pairs and recorded: a stochastic map
/// with pairs never recorded.
fn sampled(m: &ExplicitModel, steps: usize, seed: u64) -> StateActionMap {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut map = StateActionMap::new(m.n_states(), m.n_actions()).unwrap();
    for _ in 0..steps {
        let s = StateId::new(rng.random_range(0..m.n_states()));
        let a = ActionId::new(rng.random_range(0..m.n_actions()));
        let o = m.sample(s, a, &mut rng).unwrap();
        map.record(&Transition::new(s, a, o.reward, o.next, o.terminal))
            .unwrap();
    }
    map
}

fn agree<M: TransitionModel + ?Sized>(name: &str, m: &M) {
    for gamma in [0.0, 0.5, 0.9, 0.99] {
        for unvisited in [
            Unvisited::Pessimistic,
            Unvisited::Ignore,
            Unvisited::Fixed(-0.5),
        ] {
            let (vi, _) = ValueIteration::builder()
                .gamma(gamma)
                .tolerance(1e-14)
                .max_sweeps(1_000_000)
                .unvisited(unvisited)
                .build()
                .unwrap()
                .run(m)
                .unwrap();
            let (pi, pr) = PolicyIteration::builder()
                .gamma(gamma)
                .tolerance(1e-13)
                .unvisited(unvisited)
                .build()
                .unwrap()
                .run(m)
                .unwrap();
            assert!(pr.converged);
            let d = pi.max_abs_diff(&vi).unwrap();
            assert!(
                d < 1e-9,
                "{name}: policy iteration, gamma {gamma}, {unvisited:?}: {d}"
            );
            for sweeps in [0, 1, 5, 20] {
                let (mpi, _) = ModifiedPolicyIteration::builder()
                    .gamma(gamma)
                    .tolerance(1e-13)
                    .sweeps(sweeps)
                    .max_iterations(1_000_000)
                    .unvisited(unvisited)
                    .build()
                    .unwrap()
                    .run(m)
                    .unwrap();
                let d = mpi.max_abs_diff(&vi).unwrap();
                assert!(
                    d < 1e-9,
                    "{name}: modified policy iteration ({sweeps} sweeps), gamma {gamma}, {unvisited:?}: {d}"
                );
            }
        }
    }
}

#[test]
fn policy_iteration_agrees_with_value_iteration_on_recorded_and_explicit_models() {
    agree(
        "Dyna maze, recorded",
        &recorded(GridWorld::dyna_maze(), 3_000, 1),
    );
    agree(
        "cliff walking, recorded",
        &recorded(GridWorld::cliff_walking(), 2_000, 2),
    );
    let m = random_model(30, 3, 3);
    agree("random stochastic model", &m);
    agree("random model, sampled", &sampled(&m, 150, 4));
}

#[test]
fn policy_iteration_needs_few_improvements() {
    // Howard's policy iteration converges in a handful of improvements where value iteration
    // needs hundreds of sweeps at gamma 0.99.
    let m = random_model(30, 3, 7);
    let (_, vi) = ValueIteration::builder()
        .gamma(0.99)
        .tolerance(1e-12)
        .max_sweeps(1_000_000)
        .build()
        .unwrap()
        .run(&m)
        .unwrap();
    let planner = PolicyIteration::builder().gamma(0.99).tolerance(1e-12);
    assert!(planner.max_iterations(20).build().unwrap().run(&m).is_ok());
    assert!(vi.sweeps > 1_000, "{}", vi.sweeps);
}

#[test]
fn the_limits_are_typed_errors() {
    let m = random_model(10, 2, 9);
    let e = PolicyIteration::builder()
        .gamma(0.99)
        .tolerance(1e-12)
        .max_evaluation_sweeps(3)
        .build()
        .unwrap()
        .run(&m)
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotConverged {
                unit: "evaluation sweeps",
                limit: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = ModifiedPolicyIteration::builder()
        .gamma(0.99)
        .tolerance(1e-12)
        .max_iterations(2)
        .build()
        .unwrap()
        .run(&m)
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotConverged {
                unit: "iterations",
                limit: 2,
                ..
            }
        ),
        "{e}"
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(PolicyIteration::builder().tolerance(bad).build().is_err());
        assert!(
            ModifiedPolicyIteration::builder()
                .tolerance(bad)
                .build()
                .is_err()
        );
    }
    for bad in [1.0, -0.5, f64::NAN] {
        assert!(PolicyIteration::builder().gamma(bad).build().is_err());
        assert!(
            ModifiedPolicyIteration::builder()
                .gamma(bad)
                .build()
                .is_err()
        );
    }
    assert!(
        PolicyIteration::builder()
            .unvisited(Unvisited::Fixed(f64::NAN))
            .build()
            .is_err()
    );
    let empty = StateActionMap::new(3, 2).unwrap();
    assert!(matches!(
        PolicyIteration::builder().build().unwrap().run(&empty),
        Err(Error::NothingToLearn(_))
    ));
}
