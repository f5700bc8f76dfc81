//! The agent and the episode runner: reproducibility, growth, encoders, the NXT discretizers.

use qlearn::{
    Adaptive, Agent, Bins, DoubleQLearning, EpisodeEnd, EpsilonGreedy, EpsilonProportional, Fixed,
    GridWorld, Product, QLearning, QLearningForm, QTable, Rewards, Sarsa, Softmax, StepSize,
    Tabular, run_episode,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{
    ActionId, AdaptiveQuantizer, Constant, Environment, InverseTime, Quantizer, Scaled, StateId,
    Step,
};

fn bits(q: &QTable) -> Vec<u64> {
    q.values().iter().map(|v| v.to_bits()).collect()
}

fn run(seed: u64) -> (QTable, Vec<f64>) {
    let mut env = GridWorld::new(6, 6).unwrap().with_goal(5, 5, 0.0).unwrap();
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    let mut agent = Agent::new(
        Fixed(Tabular::new(36)),
        EpsilonProportional::new(Scaled::new(lr, 0.25).unwrap()).unwrap(),
        DoubleQLearning::for_table(&QTable::new(36, 4, 0.5).unwrap()),
        StepSize::Global(lr),
        0.5,
        QTable::new(36, 4, 0.5).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut returns = Vec::new();
    for _ in 0..50 {
        let ep = run_episode(&mut env, &mut agent, 300, Rewards::EveryStep, &mut rng).unwrap();
        assert_eq!(ep.rewards.as_ref().unwrap().len() as u64, ep.steps);
        let sum: f64 = ep.rewards.unwrap().iter().sum();
        assert_eq!(sum, ep.total_reward);
        returns.push(ep.total_reward);
    }
    (agent.into_table(), returns)
}

#[test]
fn a_seeded_run_is_bit_identical_when_repeated() {
    let (a, ra) = run(2024);
    let (b, rb) = run(2024);
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(ra, rb);
    let (c, _) = run(2025);
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn value_stability_of_a_seeded_q_learning_run() {
    // Fails when a change alters results: update the constant only for an intended change.
    let mut env = GridWorld::cliff_walking();
    let mut agent = Agent::new(
        Fixed(Tabular::new(48)),
        EpsilonGreedy::new(Constant::new(0.1).unwrap()).unwrap(),
        QLearning::new(QLearningForm::Convex),
        StepSize::Global(Constant::new(0.5).unwrap()),
        0.9,
        QTable::new(48, 4, 0.0).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(6);
    let mut total = 0.0;
    for _ in 0..50 {
        total += run_episode(&mut env, &mut agent, 1000, Rewards::Total, &mut rng)
            .unwrap()
            .total_reward;
    }
    let checksum: f64 = agent
        .table()
        .values()
        .iter()
        .enumerate()
        .map(|(i, v)| (i + 1) as f64 * v)
        .sum();
    eprintln!("total {total} checksum {checksum:.12}");
    assert_eq!(total, EXPECTED_TOTAL);
    assert!(
        (checksum - EXPECTED_CHECKSUM).abs() < 1e-9,
        "{checksum:.12}"
    );
}
const EXPECTED_TOTAL: f64 = -5021.0;
const EXPECTED_CHECKSUM: f64 = -142_582.454_697_023_7;

#[test]
fn the_nxt_discretizers_qa_and_qb_have_36_states() {
    let bumper = Bins::binary(0.5).unwrap();
    let qa = Product::new(vec![
        bumper.clone(),
        bumper.clone(),
        Bins::new(vec![0.5, 1.5]).unwrap(),
        Bins::new(vec![20.0, 40.0]).unwrap(),
    ])
    .unwrap();
    let qb = Product::new(vec![
        bumper.clone(),
        bumper,
        Bins::uniform(12.0, 12.0, 8).unwrap(),
    ])
    .unwrap();
    assert_eq!((qa.n_states(), qb.n_states()), (36, 36));
    // Every state is reached exactly once over the grid of representative readings.
    let mut seen = [false; 36];
    for l in [0.0, 1.0] {
        for r in [0.0, 1.0] {
            for sonar in [0.0, 12.0, 24.0, 36.0, 48.0, 60.0, 72.0, 84.0, 96.0] {
                let s = qb.quantize(&[l, r, sonar][..]).unwrap().index();
                assert!(!seen[s]);
                seen[s] = true;
            }
        }
    }
    assert!(seen.iter().all(|s| *s));
    // Qb's bins: 0-11, 12-23, ..., 84-95, 96+.
    let sonar = Bins::uniform(12.0, 12.0, 8).unwrap();
    assert_eq!(sonar.quantize(&11.99).unwrap(), StateId::new(0));
    assert_eq!(sonar.quantize(&95.0).unwrap(), StateId::new(7));
    assert_eq!(sonar.quantize(&255.0).unwrap(), StateId::new(8));
}

/// A toy adaptive quantizer that discovers a new state for every new value (Ko et al.'s growing
/// state space).
struct Discover(Vec<i64>);
#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "never")
    }
}
impl std::error::Error for Never {}
impl Quantizer<StateId> for Discover {
    type Error = Never;
    fn n_states(&self) -> usize {
        self.0.len()
    }
    fn quantize(&self, x: &StateId) -> Result<StateId, Never> {
        Ok(StateId::new(
            self.0
                .iter()
                .position(|v| *v == x.index() as i64)
                .unwrap_or(0),
        ))
    }
}
impl AdaptiveQuantizer<StateId> for Discover {
    fn adapt(&mut self, x: &StateId, _step: u64) -> Result<StateId, Never> {
        let v = x.index() as i64;
        match self.0.iter().position(|w| *w == v) {
            Some(i) => Ok(StateId::new(i)),
            None => {
                self.0.push(v);
                Ok(StateId::new(self.0.len() - 1))
            }
        }
    }
}

#[test]
fn the_table_grows_with_a_state_space_discovered_on_the_way() {
    let mut env = GridWorld::new(4, 4).unwrap().with_goal(3, 3, 0.0).unwrap();
    let mut agent = Agent::new(
        Adaptive(Discover(Vec::new())),
        Softmax::new(Constant::new(1.0).unwrap()).unwrap(),
        Sarsa,
        StepSize::visit_count(1.0).unwrap(),
        0.9,
        QTable::new(0, 4, 0.0).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..30 {
        run_episode(&mut env, &mut agent, 500, Rewards::Total, &mut rng).unwrap();
    }
    assert_eq!(agent.table().n_states(), agent.encoder.0.n_states());
    assert!(agent.table().n_states() >= 15);
    assert!(agent.visits(StateId::new(0), ActionId::new(0)).unwrap() > 0);
}

#[test]
fn episodes_end_by_termination_truncation_or_the_step_limit() {
    let mut rng = StdRng::seed_from_u64(0);
    let new_agent = || {
        Agent::new(
            Fixed(Tabular::new(4)),
            qlearn::Greedy,
            QLearning::default(),
            StepSize::Global(Constant::new(0.5).unwrap()),
            0.9,
            QTable::new(4, 4, 0.0).unwrap(),
        )
        .unwrap()
    };
    // With no step reward Q stays 0 and greedy keeps going up: the goal below is never reached.
    let mut env = GridWorld::new(2, 2)
        .unwrap()
        .with_goal(1, 1, 0.0)
        .unwrap()
        .with_step_reward(0.0)
        .unwrap();
    let ep = run_episode(&mut env, &mut new_agent(), 7, Rewards::Total, &mut rng).unwrap();
    assert_eq!((ep.steps, ep.end), (7, EpisodeEnd::StepLimit));
    let mut env = env.with_time_limit(3).unwrap();
    let ep = run_episode(&mut env, &mut new_agent(), 7, Rewards::Total, &mut rng).unwrap();
    assert_eq!((ep.steps, ep.end), (3, EpisodeEnd::Truncated));
    let mut env = GridWorld::new(2, 1).unwrap().with_goal(1, 0, 5.0).unwrap();
    let mut agent = Agent::new(
        Fixed(Tabular::new(2)),
        qlearn::Greedy,
        QLearning::default(),
        StepSize::Global(Constant::new(0.5).unwrap()),
        0.9,
        QTable::from_values(4, 0.0, vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap(),
    )
    .unwrap();
    let ep = run_episode(&mut env, &mut agent, 7, Rewards::Total, &mut rng).unwrap();
    assert_eq!(
        (ep.steps, ep.end, ep.total_reward),
        (1, EpisodeEnd::Terminated, 5.0)
    );
}

/// An environment whose reward is NaN: the agent refuses it.
struct NanReward;
impl Environment for NanReward {
    type Observation = StateId;
    type Error = qlearn::Error;
    fn n_actions(&self) -> usize {
        1
    }
    fn reset<R: rand::Rng + ?Sized>(&mut self, _: &mut R) -> qlearn::Result<StateId> {
        Ok(StateId::new(0))
    }
    fn step<R: rand::Rng + ?Sized>(
        &mut self,
        _: ActionId,
        _: &mut R,
    ) -> qlearn::Result<Step<StateId>> {
        Ok(Step::new(StateId::new(0), f64::NAN, false, false))
    }
}

#[test]
fn a_nan_reward_is_an_error() {
    let mut agent = Agent::new(
        Fixed(Tabular::new(1)),
        qlearn::Greedy,
        QLearning::default(),
        StepSize::Global(Constant::new(0.5).unwrap()),
        0.9,
        QTable::new(1, 1, 0.0).unwrap(),
    )
    .unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let e = run_episode(&mut NanReward, &mut agent, 10, Rewards::Total, &mut rng).unwrap_err();
    assert!(e.to_string().contains("reward is NaN"), "{e}");
    assert_eq!(agent.table().values(), &[0.0]);
}
