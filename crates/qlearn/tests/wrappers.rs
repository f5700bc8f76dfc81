//! TimeLimit, ObservationNoise and StickyActions around other worlds.

use qlearn::{
    Agent, Chain, EpisodeEnd, Error, FrozenLake, Greedy, ObservationNoise, QTable, Rewards,
    StepSize, StickyActions, Tabular, TimeLimit,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, Environment, Rng, Step};

fn a(i: usize) -> ActionId {
    ActionId::new(i)
}

#[test]
fn time_limit_truncates_at_the_limit_and_never_terminates() {
    let mut env = TimeLimit::new(Chain::new(4, 1.0).unwrap(), 3).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    for _ in 0..2 {
        env.reset(&mut rng).unwrap();
        assert_eq!(env.elapsed(), 0);
        let flags: Vec<(bool, bool)> = (0..5)
            .map(|_| {
                let s = env.step(a(0), &mut rng).unwrap();
                (s.terminated, s.truncated)
            })
            .collect();
        // Steps 3, 4, 5: truncated (past the limit without a reset it stays so).
        assert_eq!(
            flags,
            [
                (false, false),
                (false, false),
                (false, true),
                (false, true),
                (false, true)
            ]
        );
    }
    // A terminal state before the limit: terminated, not truncated; at the limit: both, as
    // Gymnasium's TimeLimit.
    let mut env = TimeLimit::new(Chain::new(3, 1.0).unwrap(), 5).unwrap();
    env.reset(&mut rng).unwrap();
    env.step(a(1), &mut rng).unwrap();
    let end = env.step(a(1), &mut rng).unwrap();
    assert!(end.terminated && !end.truncated);
    let mut env = TimeLimit::new(Chain::new(3, 1.0).unwrap(), 2).unwrap();
    env.reset(&mut rng).unwrap();
    env.step(a(1), &mut rng).unwrap();
    let end = env.step(a(1), &mut rng).unwrap();
    assert!(end.terminated && end.truncated);
    assert!(matches!(
        TimeLimit::new(Chain::new(3, 1.0).unwrap(), 0),
        Err(Error::InvalidParameter(_))
    ));
    // The inner world's errors pass through.
    assert!(matches!(
        env.step(a(7), &mut rng),
        Err(Error::ActionOutOfRange { .. })
    ));
    assert_eq!((env.max_steps(), env.inner().n_states()), (2, 3));
}

#[test]
fn an_agent_on_a_time_limited_lake_sees_the_truncation() {
    // Gymnasium's FrozenLake-v1: 100 steps. A greedy agent with Q = 0 always goes left and
    // stays in the corner: every episode is cut off at 100 steps.
    let mut env = TimeLimit::new(FrozenLake::four_by_four(false), 100).unwrap();
    let mut agent = Agent::builder()
        .fixed(Tabular::new(16))
        .policy(Greedy)
        .step_size(StepSize::visit_count(1.0).unwrap())
        .gamma(0.9)
        .table(QTable::builder().n_states(16).n_actions(4).build().unwrap())
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(1);
    let ep = qlearn::run_episode(&mut env, &mut agent, 1000, Rewards::Total, &mut rng).unwrap();
    assert_eq!((ep.steps, ep.end), (100, EpisodeEnd::Truncated));
}

#[test]
fn sticky_actions_repeat_with_probability_p() {
    let mut rng = StdRng::seed_from_u64(2);
    // p = 0 is the inner world, draw for draw (a slippery chain draws from the same rng).
    let chain = || Chain::new(50, 1.0).unwrap().with_slip(0.3).unwrap();
    let (mut plain, mut sticky) = (chain(), StickyActions::new(chain(), 0.0).unwrap());
    let (mut r1, mut r2) = (StdRng::seed_from_u64(4), StdRng::seed_from_u64(4));
    plain.reset(&mut r1).unwrap();
    sticky.reset(&mut r2).unwrap();
    for t in 0..500 {
        let act = a((t / 3) % 2);
        assert_eq!(
            plain.step(act, &mut r1).unwrap(),
            sticky.step(act, &mut r2).unwrap()
        );
    }
    // p = 0.25: of the steps whose action differs from the one executed before, a quarter
    // execute the previous one instead.
    let mut env = StickyActions::new(Chain::new(1000, 1.0).unwrap(), 0.25).unwrap();
    env.reset(&mut rng).unwrap();
    let (mut differing, mut repeated) = (0u32, 0u32);
    for t in 0..20_000 {
        let act = a((t * 7 / 3) % 2);
        let before = env.previous();
        env.step(act, &mut rng).unwrap();
        if before.is_some_and(|p| p != act) {
            differing += 1;
            repeated += u32::from(env.previous() != Some(act));
        }
        if t % 200 == 0 {
            env.reset(&mut rng).unwrap();
        }
    }
    let f = f64::from(repeated) / f64::from(differing);
    assert!((f - 0.25).abs() < 0.02, "{repeated} / {differing}");
    // The first step of an episode takes the agent's action, or repeats the initial one.
    let mut env = StickyActions::new(Chain::new(5, 1.0).unwrap(), 1.0).unwrap();
    env.reset(&mut rng).unwrap();
    assert_eq!(env.previous(), None);
    env.step(a(1), &mut rng).unwrap();
    assert_eq!(env.previous(), Some(a(1)));
    // An action out of range is the inner world's error, and changes nothing.
    assert!(matches!(
        env.step(a(2), &mut rng),
        Err(Error::ActionOutOfRange { action: 2, .. })
    ));
    assert_eq!(env.previous(), Some(a(1)));
    for p in [-0.1, 1.1, f64::NAN] {
        assert!(StickyActions::new(Chain::new(5, 1.0).unwrap(), p).is_err());
    }
}

/// A world observing a fixed point, for the noise.
struct Still([f64; 3]);
impl Environment for Still {
    type Observation = Vec<f64>;
    type Error = Error;
    fn n_actions(&self) -> usize {
        1
    }
    fn reset<R: Rng + ?Sized>(&mut self, _: &mut R) -> qlearn::Result<Vec<f64>> {
        Ok(self.0.to_vec())
    }
    fn step<R: Rng + ?Sized>(&mut self, _: ActionId, _: &mut R) -> qlearn::Result<Step<Vec<f64>>> {
        Ok(Step::new(self.0.to_vec(), 0.0, false, false))
    }
}

#[test]
fn observation_noise_is_gaussian_with_the_given_sigma() {
    let center = [1e4, -3.0, 0.0];
    let mut env = ObservationNoise::new(Still(center), 0.5).unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    let n = 20_000;
    let mut sum = [0.0; 3];
    let mut sq = [0.0; 3];
    let mut within_one_sigma = 0;
    env.reset(&mut rng).unwrap();
    for _ in 0..n {
        let x = env.step(a(0), &mut rng).unwrap().observation;
        for i in 0..3 {
            let d = x[i] - center[i];
            sum[i] += d;
            sq[i] += d * d;
            within_one_sigma += usize::from(d.abs() < 0.5);
        }
    }
    for i in 0..3 {
        let mean = sum[i] / n as f64;
        let sd = (sq[i] / n as f64 - mean * mean).sqrt();
        // Standard errors: mean 0.5 / sqrt(n) = 0.0035, sd about 0.0025.
        assert!(
            mean.abs() < 0.02 && (sd - 0.5).abs() < 0.015,
            "{i}: {mean} {sd}"
        );
    }
    // 68.3 % within one sigma.
    let f = within_one_sigma as f64 / (3 * n) as f64;
    assert!((f - 0.6827).abs() < 0.01, "{f}");
    // Same seed, same noise; sigma 0 is the inner world.
    let draw = |seed, sigma| {
        let mut env = ObservationNoise::new(Still(center), sigma).unwrap();
        env.reset(&mut StdRng::seed_from_u64(seed)).unwrap()
    };
    assert_eq!(draw(8, 0.5), draw(8, 0.5));
    assert_ne!(draw(8, 0.5), draw(9, 0.5));
    assert_eq!(draw(8, 0.0), center.to_vec());
    // A noisy value beyond f64 is an error, not an infinity.
    let mut huge = ObservationNoise::new(Still([f64::MAX; 3]), 1e300).unwrap();
    let mut overflowed = false;
    for _ in 0..20 {
        match huge.step(a(0), &mut rng) {
            Err(Error::NonFinite(_)) => overflowed = true,
            Ok(s) => assert!(s.observation.iter().all(|v| v.is_finite())),
            Err(e) => panic!("{e}"),
        }
    }
    assert!(overflowed);
    for sigma in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(ObservationNoise::new(Still(center), sigma).is_err());
    }
}

#[test]
fn an_initial_action_out_of_range_is_refused_where_it_is_given() {
    // Unchecked, an initial action of 2 in a world of 2 actions was repeated at every step with
    // p = 1 and refused by the world each time: every step of every episode failed.
    let sticky = || StickyActions::new(Chain::new(5, 1.0).unwrap(), 1.0).unwrap();
    assert!(matches!(
        sticky().with_initial_action(a(2)),
        Err(Error::ActionOutOfRange {
            action: 2,
            n_actions: 2
        })
    ));
    let mut env = sticky().with_initial_action(a(1)).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    env.reset(&mut rng).unwrap();
    assert_eq!(env.step(a(0), &mut rng).unwrap().observation.index(), 1);
}
