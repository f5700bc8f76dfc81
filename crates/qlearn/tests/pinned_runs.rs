//! Seeded learning runs pinned to the bit: the Q-table, every episode's reward and length, and
//! the generator's state after the run, folded into one fingerprint that was recorded from the
//! code before the hot path's rewrite (issue 22; commit dcf3b22). A fast path that changes a
//! single bit, or draws one number more or fewer, changes the fingerprint. The workloads are the
//! Q-learning comparison's (benches/lib.rs `grid::random_agent`, `grid::agent`) at a smaller size,
//! and cliff walking (walls of the grid's edge, a cliff, a goal that pays -1), with SARSA and
//! expected SARSA too, since they share the policy's checks and the table's maximum.

use qlearn::{
    Agent, EpsilonGreedy, EpsilonGreedyRandomTies, ExpectedSarsa, GridWorld, QLearning, QTable,
    Rewards, Sarsa, StepSize, Tabular, UpdateRule, run_episode,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use somrl_traits::{Constant, Policy};

/// FNV-1a over 64-bit words.
struct Fingerprint(u64);

impl Fingerprint {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, word: u64) {
        for byte in word.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// Learns in `env` until `updates` updates are done, in episodes of at most 1000 steps (the
/// comparison's loop); the fingerprint of the table, the episodes and the generator after.
fn fingerprint<P, U>(env: &mut GridWorld, policy: P, rule: U, updates: u64, seed: u64) -> u64
where
    P: Policy<Error = qlearn::Error>,
    U: UpdateRule,
{
    let n = env.n_states();
    let mut agent = Agent::builder()
        .fixed(Tabular::new(n))
        .policy(policy)
        .update_rule(rule)
        .step_size(StepSize::global(Constant::new(0.1).unwrap()).unwrap())
        .gamma(0.99)
        .table(QTable::builder().n_states(n).n_actions(4).build().unwrap())
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut f = Fingerprint::new();
    let mut episodes = 0u64;
    while agent.steps() < updates {
        let left = updates - agent.steps();
        let ep = run_episode(env, &mut agent, left.min(1000), Rewards::Total, &mut rng).unwrap();
        f.add(ep.total_reward.to_bits());
        f.add(ep.steps);
        episodes += 1;
    }
    assert!(episodes > 1, "the run spans several episodes");
    for v in agent.table().values() {
        f.add(v.to_bits());
    }
    f.add(rng.next_u64());
    f.0
}

fn eps(e: f64) -> EpsilonGreedy<Constant> {
    EpsilonGreedy::new(Constant::new(e).unwrap()).unwrap()
}

fn grid() -> GridWorld {
    GridWorld::new(10, 10)
        .unwrap()
        .with_goal(9, 9, 0.0)
        .unwrap()
}

#[test]
fn uniform_exploration_on_the_comparison_grid_is_pinned() {
    assert_eq!(
        fingerprint(&mut grid(), eps(1.0), QLearning::default(), 50_000, 1),
        15272985761193854981
    );
}

#[test]
fn epsilon_greedy_on_the_comparison_grid_is_pinned() {
    assert_eq!(
        fingerprint(&mut grid(), eps(0.1), QLearning::default(), 50_000, 2),
        7638905684843211169
    );
}

#[test]
fn cliff_walking_with_three_rules_is_pinned() {
    let mut cliff = GridWorld::cliff_walking();
    let ties = EpsilonGreedyRandomTies::new(Constant::new(0.2).unwrap()).unwrap();
    let expected_sarsa = ExpectedSarsa::new(Constant::new(0.2).unwrap()).unwrap();
    let runs = [
        fingerprint(&mut cliff, eps(0.1), QLearning::default(), 20_000, 3),
        fingerprint(&mut cliff, eps(0.1), Sarsa, 20_000, 4),
        fingerprint(&mut cliff, ties, expected_sarsa, 20_000, 5),
    ];
    assert_eq!(
        runs,
        [
            8114672077493820587,
            8812560647559177420,
            16746703080754472751
        ]
    );
}
