//! Shared workloads of the criterion benches and the comparison harness, so that both measure
//! the same thing.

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
    use qlearn::{Agent, EpsilonGreedy, Fixed, GridWorld, QLearning, QTable, StepSize, Tabular};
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
        Agent::new(
            Fixed(Tabular::new(100)),
            EpsilonGreedy::new(Constant::new(0.1).expect("valid")),
            QLearning::default(),
            StepSize::Global(Constant::new(0.1).expect("valid")),
            0.99,
            QTable::new(100, 4, 0.0).expect("valid"),
        )
        .expect("valid agent")
    }

    /// Runs episodes until `updates` updates are done; returns the total reward.
    pub fn learn<R: rand::Rng + ?Sized>(
        env: &mut GridWorld,
        agent: &mut GridAgent,
        updates: u64,
        rng: &mut R,
    ) -> f64 {
        let start = agent.steps();
        let mut total = 0.0;
        while agent.steps() - start < updates {
            let left = updates - (agent.steps() - start);
            total += qlearn::run_episode(env, agent, left.min(1000), false, rng)
                .expect("the workload is valid")
                .total_reward;
        }
        total
    }
}
