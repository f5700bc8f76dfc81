//! Evaluation without learning, and training over many episodes (issue 17, items 4 and 5).

use qlearn::{
    Agent, Chain, Episode, EpisodeEnd, EpsilonGreedy, Error, Fixed, Greedy, GridWorld, Observer,
    QLearning, QTable, Rewards, StepRecord, StepSize, Tabular, Trainer, run_episode,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{
    ActionId, ActionValues, AdaptiveQuantizer, Constant, Environment, Quantizer, StateId,
};
use std::ops::ControlFlow;

type TabularAgent = Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, QLearning, Constant>;

fn agent_for<Env: Environment>(n_states: usize, env: &Env, epsilon: f64) -> TabularAgent {
    Agent::builder()
        .fixed(Tabular::new(n_states))
        .policy(EpsilonGreedy::new(Constant::new(epsilon).unwrap()).unwrap())
        .step_size(StepSize::global(Constant::new(0.5).unwrap()).unwrap())
        .gamma(0.9)
        .table(
            QTable::builder()
                .n_states(n_states)
                .n_actions(env.n_actions())
                .build()
                .unwrap(),
        )
        .build()
        .unwrap()
}

fn grid() -> GridWorld {
    GridWorld::new(5, 5)
        .unwrap()
        .with_wall(2, 1)
        .unwrap()
        .with_wall(2, 2)
        .unwrap()
        .with_goal(4, 4, 10.0)
        .unwrap()
}

/// The greedy rollout as a user writes it by hand: reset, then the table's greedy action until
/// the episode ends or `max_steps` steps.
fn hand_greedy(
    env: &mut GridWorld,
    q: &QTable,
    max_steps: u64,
    rng: &mut StdRng,
) -> (f64, u64, EpisodeEnd, Option<Vec<f64>>) {
    let mut s = env.reset(rng).unwrap();
    let (mut total, mut steps, mut rewards) = (0.0, 0, Vec::new());
    loop {
        let out = env.step(q.greedy(&s).unwrap(), rng).unwrap();
        steps += 1;
        total += out.reward;
        rewards.push(out.reward);
        let end = if out.terminated {
            Some(EpisodeEnd::Terminated)
        } else if out.truncated {
            Some(EpisodeEnd::Truncated)
        } else if steps >= max_steps {
            Some(EpisodeEnd::StepLimit)
        } else {
            None
        };
        if let Some(end) = end {
            return (total, steps, end, Some(rewards));
        }
        s = out.observation;
    }
}

#[test]
fn evaluate_learns_nothing_and_is_the_hand_written_greedy_rollout() {
    let mut env = grid();
    let mut agent = agent_for(25, &env, 0.3);
    let mut rng = StdRng::seed_from_u64(11);
    for _ in 0..30 {
        run_episode(&mut env, &mut agent, 200, Rewards::Total, &mut rng).unwrap();
    }
    let (table, steps) = (agent.table().clone(), agent.steps());
    for max_steps in [1, 5, 200] {
        let ep = qlearn::evaluate(&mut env, &agent, &Greedy, max_steps, &mut rng).unwrap();
        let hand = hand_greedy(&mut env, &table, max_steps, &mut rng);
        let got = (ep.total_reward, ep.steps, ep.end, ep.rewards);
        assert_eq!(got, hand, "max_steps {max_steps}");
        // Not a bit of the table changed, nor the step count.
        let bits = |q: &QTable| q.values().iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(agent.table()), bits(&table));
        assert_eq!(agent.steps(), steps);
    }
    // A greedy rollout draws nothing from the rng: the stream is where it was.
    let (mut a, mut b) = (StdRng::seed_from_u64(5), StdRng::seed_from_u64(5));
    qlearn::evaluate(&mut env, &agent, &Greedy, 50, &mut a).unwrap();
    use rand::RngExt;
    assert_eq!(a.random::<u64>(), b.random::<u64>());
}

/// An adaptive quantizer that counts its adaptations.
struct Counting(usize);
#[derive(Debug)]
struct Never;
impl std::fmt::Display for Never {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "never")
    }
}
impl std::error::Error for Never {}
impl Quantizer<StateId> for Counting {
    type Error = Never;
    fn n_states(&self) -> usize {
        25
    }
    fn quantize(&self, x: &StateId) -> Result<StateId, Never> {
        Ok(*x)
    }
}
impl AdaptiveQuantizer<StateId> for Counting {
    fn adapt(&mut self, x: &StateId, _step: u64) -> Result<StateId, Never> {
        self.0 += 1;
        Ok(*x)
    }
}

#[test]
fn evaluate_does_not_adapt_an_adaptive_encoder_and_reads_unmet_states_as_initial() {
    let mut env = grid();
    // A table of no states: every state is unmet, every value the initial one, so the greedy
    // action is 0 (up, into the top wall) until the step limit.
    let agent = Agent::builder()
        .adaptive(Counting(0))
        .policy(Greedy)
        .step_size(StepSize::visit_count(1.0).unwrap())
        .gamma(0.9)
        .table(
            QTable::builder()
                .n_actions(4)
                .initial_value(0.5)
                .build()
                .unwrap(),
        )
        .build()
        .unwrap();
    let ep = qlearn::evaluate(&mut env, &agent, &Greedy, 20, &mut StdRng::seed_from_u64(0));
    let ep = ep.unwrap();
    assert_eq!((ep.steps, ep.end), (20, EpisodeEnd::StepLimit));
    assert_eq!(agent.encoder.0.0, 0, "no adaptation");
    assert_eq!(agent.table().n_states(), 0, "no growth");
}

#[test]
fn evaluate_checks_its_steps_and_the_environments_actions() {
    let mut env = grid();
    let agent = agent_for(25, &env, 0.1);
    let mut rng = StdRng::seed_from_u64(0);
    let e = qlearn::evaluate(&mut env, &agent, &Greedy, 0, &mut rng).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "max_steps"),
        "{e}"
    );
    let mut chain = Chain::new(25, 1.0).unwrap(); // 2 actions, the table has 4
    let e = qlearn::evaluate(&mut chain, &agent, &Greedy, 10, &mut rng).unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch(_)), "{e}");
}

#[test]
fn training_improves_the_greedy_return_on_the_chain_and_the_grid() {
    let mut rng = StdRng::seed_from_u64(3);
    let trainer = Trainer::builder()
        .episodes(300)
        .max_steps(200)
        .build()
        .unwrap();

    let mut chain = Chain::new(8, 1.0).unwrap();
    // Pure exploration (a random walk reaches the end now and then); Q-learning learns the
    // greedy policy off-policy all the same.
    let mut agent = agent_for(8, &chain, 1.0);
    let before = qlearn::evaluate(&mut chain, &agent, &Greedy, 200, &mut rng).unwrap();
    // A fresh table's greedy action is 0, left: the goal is never reached.
    assert_eq!(
        (before.total_reward, before.end),
        (0.0, EpisodeEnd::StepLimit)
    );
    let report = trainer
        .train(&mut chain, &mut agent, &mut (), &mut rng)
        .unwrap();
    assert_eq!(report.episodes(), 300);
    assert!(!report.stopped_early);
    let after = qlearn::evaluate(&mut chain, &agent, &Greedy, 200, &mut rng).unwrap();
    assert_eq!(
        (after.total_reward, after.steps, after.end),
        (1.0, 7, EpisodeEnd::Terminated)
    );

    let mut env = grid();
    let mut agent = agent_for(25, &env, 0.3);
    let before = qlearn::evaluate(&mut env, &agent, &Greedy, 200, &mut rng).unwrap();
    assert_eq!(
        (before.total_reward, before.end),
        (-200.0, EpisodeEnd::StepLimit)
    );
    let report = trainer
        .train(&mut env, &mut agent, &mut (), &mut rng)
        .unwrap();
    let after = qlearn::evaluate(&mut env, &agent, &Greedy, 200, &mut rng).unwrap();
    // The shortest way round the wall: 8 steps, -1 each but the last into the goal (10).
    assert_eq!(
        (after.total_reward, after.steps, after.end),
        (3.0, 8, EpisodeEnd::Terminated)
    );
    // The returns of the last episodes beat those of the first (exploration keeps them noisy).
    let mean = |r: &[f64]| r.iter().sum::<f64>() / r.len() as f64;
    assert!(mean(&report.returns[250..]) > mean(&report.returns[..50]));
}

#[test]
fn a_trainer_is_the_same_run_as_repeated_run_episode_calls() {
    let trainer = Trainer::builder()
        .episodes(40)
        .max_steps(60)
        .build()
        .unwrap();
    let mut env = grid();
    let mut by_trainer = agent_for(25, &env, 0.2);
    let report = trainer
        .train(
            &mut env,
            &mut by_trainer,
            &mut (),
            &mut StdRng::seed_from_u64(9),
        )
        .unwrap();
    let mut by_hand = agent_for(25, &env, 0.2);
    let mut rng = StdRng::seed_from_u64(9);
    let episodes: Vec<Episode> = (0..40)
        .map(|_| run_episode(&mut env, &mut by_hand, 60, Rewards::Total, &mut rng).unwrap())
        .collect();
    let returns: Vec<f64> = episodes.iter().map(|e| e.total_reward).collect();
    let lengths: Vec<u64> = episodes.iter().map(|e| e.steps).collect();
    let ends: Vec<EpisodeEnd> = episodes.iter().map(|e| e.end).collect();
    assert_eq!(report.returns, returns);
    assert_eq!(report.lengths, lengths);
    assert_eq!(report.ends, ends);
    assert_eq!(by_trainer.table(), by_hand.table());
    assert_eq!(by_trainer.steps(), by_hand.steps());
}

/// Records every call, and stops after episode `stop_after`.
struct Record {
    steps: Vec<(usize, StepRecord)>,
    episodes: Vec<usize>,
    stop_after: usize,
}

impl Observer for Record {
    fn on_step(&mut self, episode: usize, step: &StepRecord) {
        self.steps.push((episode, *step));
    }
    fn on_episode(&mut self, episode: usize, _: &Episode) -> ControlFlow<()> {
        self.episodes.push(episode);
        if episode == self.stop_after {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[test]
fn observers_see_every_step_and_episode_and_can_stop_the_training() {
    let trainer = Trainer::builder()
        .episodes(10)
        .max_steps(30)
        .build()
        .unwrap();
    let mut env = grid();
    let mut agent = agent_for(25, &env, 0.2);
    let mut watch = Record {
        steps: Vec::new(),
        episodes: Vec::new(),
        stop_after: 3,
    };
    let report = trainer
        .train(
            &mut env,
            &mut agent,
            &mut watch,
            &mut StdRng::seed_from_u64(1),
        )
        .unwrap();
    assert!(report.stopped_early);
    assert_eq!(report.episodes(), 4);
    assert_eq!(watch.episodes, [0, 1, 2, 3]);
    let total: u64 = report.lengths.iter().sum();
    assert_eq!(watch.steps.len() as u64, total);
    assert_eq!(agent.steps(), total);
    // Steps are numbered from 0 within each episode, and the sums of their rewards are the
    // episodes' returns.
    for (e, (len, ret)) in report.lengths.iter().zip(&report.returns).enumerate() {
        let mine: Vec<&StepRecord> = watch
            .steps
            .iter()
            .filter(|(i, _)| *i == e)
            .map(|(_, s)| s)
            .collect();
        assert_eq!(mine.len() as u64, *len);
        assert!(mine.iter().enumerate().all(|(i, s)| s.step == i as u64));
        assert_eq!(mine.iter().map(|s| s.reward).sum::<f64>(), *ret);
        assert!(mine.iter().all(|s| s.action.index() < 4));
    }
    // Stopping at the last episode is not stopping early.
    let mut last = Record {
        steps: Vec::new(),
        episodes: Vec::new(),
        stop_after: 9,
    };
    let report = trainer
        .train(
            &mut env,
            &mut agent,
            &mut last,
            &mut StdRng::seed_from_u64(1),
        )
        .unwrap();
    assert!(!report.stopped_early);
    assert_eq!(report.episodes(), 10);
}

#[test]
fn trainers_refuse_zero_or_missing_counts() {
    let e = Trainer::builder()
        .episodes(0)
        .max_steps(5)
        .build()
        .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "episodes"),
        "{e}"
    );
    let e = Trainer::builder()
        .episodes(5)
        .max_steps(0)
        .build()
        .unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter(p) if p.name == "max_steps"),
        "{e}"
    );
    let e = Trainer::builder().max_steps(5).build().unwrap_err();
    assert!(matches!(e, Error::MissingPart { part: "episodes" }), "{e}");
    assert_eq!(
        e.to_string(),
        "the builder has no `episodes`: call `.episodes(..)` before `build()`"
    );
    let e = Trainer::builder().episodes(5).build().unwrap_err();
    assert!(matches!(e, Error::MissingPart { part: "max_steps" }), "{e}");
    let t = Trainer::builder().episodes(5).max_steps(7).build().unwrap();
    assert_eq!((t.episodes(), t.max_steps()), (5, 7));
    let _ = ActionId::new(0);
}
