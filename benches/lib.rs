//! Shared workloads of the criterion benches and the comparison harness, so that both measure
//! the same thing.

// Not published: the library crates document every error and panic; this crate's helpers
// are internal to the binaries and tests.
#![allow(clippy::missing_errors_doc, clippy::missing_panics_doc)]

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The SOM workload of the benchmarks: `n` samples of dimension `dim`, uniform in [0, 1), f32,
/// row by row, from a fixed seed.
pub fn som_data(n: usize, dim: usize, seed: u64) -> Vec<f32> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n * dim).map(|_| rng.random::<f32>()).collect()
}

/// The tabular RL workload of the benchmarks: Q-learning with epsilon-greedy (0.1) exploration
/// and a constant step size (0.1), gamma 0.99, on a 10 x 10 gridworld with the goal in the far
/// corner and -1 per step, episodes cut at 1,000 steps.
pub mod grid {
    use qlearn::{
        Agent, EpsilonGreedy, Fixed, GridWorld, QLearning, QTable, Rewards, StepSize, Tabular,
    };
    use somrl_traits::Constant;

    /// The agent type of the workload.
    pub type GridAgent = Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, QLearning, Constant>;

    /// The 10 x 10 gridworld.
    pub fn world() -> GridWorld {
        GridWorld::new(10, 10)
            .expect("valid size")
            .with_goal(9, 9, 0.0)
            .expect("valid goal")
    }

    /// A fresh agent for [`world`].
    pub fn agent() -> GridAgent {
        agent_with(QLearning::default())
    }

    /// A fresh agent for [`world`] learning with `rule`: epsilon-greedy (0.1), a constant step
    /// size (0.1), gamma 0.99.
    pub fn agent_with<U: qlearn::UpdateRule>(
        rule: U,
    ) -> Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, U, Constant> {
        Agent::builder()
            .fixed(Tabular::new(100))
            .policy(EpsilonGreedy::new(Constant::new(0.1).expect("valid")).expect("valid"))
            .update_rule(rule)
            .step_size(StepSize::global(Constant::new(0.1).expect("valid")).expect("valid"))
            .gamma(0.99)
            .table(
                QTable::builder()
                    .n_states(100)
                    .n_actions(4)
                    .build()
                    .expect("valid"),
            )
            .build()
            .expect("valid agent")
    }

    /// The agent type of the comparison's workload: uniformly random exploration, as rurel's
    /// `RandomExploration`.
    pub type RandomAgent = Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, QLearning, Constant>;

    /// A fresh agent exploring uniformly at random (epsilon 1), for the comparison with rurel.
    pub fn random_agent() -> RandomAgent {
        Agent::builder()
            .fixed(Tabular::new(100))
            .policy(EpsilonGreedy::new(Constant::new(1.0).expect("valid")).expect("valid"))
            .step_size(StepSize::global(Constant::new(0.1).expect("valid")).expect("valid"))
            .gamma(0.99)
            .table(
                QTable::builder()
                    .n_states(100)
                    .n_actions(4)
                    .build()
                    .expect("valid"),
            )
            .build()
            .expect("valid agent")
    }

    /// The agent type of the SARSA(lambda) workload.
    pub type SarsaLambdaAgent =
        Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, qlearn::SarsaLambda, Constant>;

    /// A fresh agent for [`world`] as [`agent`] but learning with SARSA(lambda): lambda 0.9,
    /// `trace`, sparse traces with the default cut-off (1e-4).
    pub fn sarsa_lambda_agent(trace: qlearn::traces::Trace) -> SarsaLambdaAgent {
        let rule = qlearn::SarsaLambda::builder()
            .lambda(0.9)
            .trace(trace)
            .build()
            .expect("valid");
        agent_with(rule)
    }

    /// Runs episodes until `updates` updates are done; returns the total reward.
    pub fn learn<U: qlearn::UpdateRule, R: rand::Rng + ?Sized>(
        env: &mut GridWorld,
        agent: &mut Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, U, Constant>,
        updates: u64,
        rng: &mut R,
    ) -> f64 {
        let start = agent.steps();
        let mut total = 0.0;
        while agent.steps() - start < updates {
            let left = updates - (agent.steps() - start);
            total += qlearn::run_episode(env, agent, left.min(1000), Rewards::Total, rng)
                .expect("the workload is valid")
                .total_reward;
        }
        total
    }
}

/// A random model of the VSAM experiment's size: `n_states` states, `n_actions` actions, each
/// pair with `successors` outcomes (random next states, random probabilities and rewards), from a
/// fixed seed.
pub fn random_model(
    n_states: usize,
    n_actions: usize,
    successors: usize,
    seed: u64,
) -> vsam::ExplicitModel {
    use somrl_traits::{ActionId, StateId};
    let mut rng = StdRng::seed_from_u64(seed);
    let mut m = vsam::ExplicitModel::new(n_states, n_actions).expect("valid size");
    for s in 0..n_states {
        for a in 0..n_actions {
            let w: Vec<f64> = (0..successors).map(|_| rng.random::<f64>() + 0.1).collect();
            let total: f64 = w.iter().sum();
            let mut outs: Vec<vsam::Outcome> = w
                .iter()
                .map(|p| {
                    vsam::Outcome::new(
                        StateId::new(rng.random_range(0..n_states)),
                        p / total,
                        if rng.random::<f64>() < 0.1 { -1.0 } else { 0.0 },
                        false,
                    )
                })
                .collect();
            // Make the probabilities sum to exactly 1 despite rounding.
            let rest: f64 = outs[1..].iter().map(|o| o.probability).sum();
            outs[0].probability = 1.0 - rest;
            m.set(StateId::new(s), ActionId::new(a), outs)
                .expect("a valid distribution");
        }
    }
    m
}

/// The large SOM workload of the comparison: MNIST-shaped synthetic handwriting, `n` images of
/// 28 x 28 = 784 pixels in [0, 1], f32, row by row; see [`digits::mnist_like`].
pub mod digits;
