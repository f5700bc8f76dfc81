//! The planning hook: `step_planned` with `()` is `step`; a planner runs after the update and
//! before the next choice; the random-ties policy draws every best action alike.

use qlearn::{
    Agent, EpsilonGreedyRandomTies, GridWorld, Planner, QTable, Rewards, StepSize, Tabular, Trainer,
};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use somrl_traits::{ActionId, Constant, Environment, Policy, StateId, Transition};

fn agent()
-> Agent<qlearn::Fixed<Tabular>, EpsilonGreedyRandomTies<Constant>, qlearn::QLearning, Constant> {
    Agent::builder()
        .fixed(Tabular::new(54))
        .policy(EpsilonGreedyRandomTies::new(Constant::new(0.1).unwrap()).unwrap())
        .step_size(StepSize::global(Constant::new(0.1).unwrap()).unwrap())
        .gamma(0.95)
        .table(QTable::builder().n_states(54).n_actions(4).build().unwrap())
        .build()
        .unwrap()
}

/// Records what it saw: the real transition, and the table's value of it at that moment.
#[derive(Default)]
struct Spy {
    seen: Vec<(Transition, f64)>,
}
impl Planner for Spy {
    fn plan<R: Rng + ?Sized>(
        &mut self,
        table: &mut QTable,
        real: &Transition,
        _: &mut R,
    ) -> qlearn::Result<()> {
        self.seen.push((*real, table.get(real.state, real.action)?));
        Ok(())
    }
}

#[test]
fn the_planner_sees_every_real_step_after_its_update() {
    let mut env = GridWorld::dyna_maze();
    let (mut a, mut b) = (agent(), agent());
    let trainer = Trainer::builder()
        .episodes(3)
        .max_steps(100_000)
        .build()
        .unwrap();
    let ra = trainer
        .train(
            &mut env.clone(),
            &mut a,
            &mut (),
            &mut StdRng::seed_from_u64(3),
        )
        .unwrap();
    let mut spy = Spy::default();
    let rb = trainer
        .train_planned(
            &mut env,
            &mut b,
            &mut spy,
            &mut (),
            &mut StdRng::seed_from_u64(3),
        )
        .unwrap();
    // A planner that draws nothing and writes nothing changes nothing.
    assert_eq!(ra, rb);
    assert_eq!(a.table().values(), b.table().values());
    assert_eq!(spy.seen.len() as u64, ra.lengths.iter().sum::<u64>());
    // The last real step entered the goal (reward 1, terminated) and its pair had already been
    // updated towards it when the planner saw it.
    let (last, value) = *spy.seen.last().unwrap();
    assert!(last.terminated && last.reward == 1.0);
    assert!(value > 0.0);
}

#[test]
fn run_episode_and_step_are_unchanged_by_the_hook() {
    // run_episode goes through the planned path with `()`: same as stepping by hand.
    let mut env = GridWorld::dyna_maze();
    let mut a = agent();
    let ep = qlearn::run_episode(
        &mut env,
        &mut a,
        100_000,
        Rewards::Total,
        &mut StdRng::seed_from_u64(9),
    )
    .unwrap();
    let mut b = agent();
    let mut rng = StdRng::seed_from_u64(9);
    let mut env = GridWorld::dyna_maze();
    let mut x = env.reset(&mut rng).unwrap();
    let mut act = b.start(&x, &mut rng).unwrap();
    let mut steps = 0;
    loop {
        let out = env.step(act, &mut rng).unwrap();
        steps += 1;
        x = out.observation;
        match b
            .step(out.reward, &x, out.terminated, out.truncated, &mut rng)
            .unwrap()
        {
            Some(next) => act = next,
            None => break,
        }
    }
    assert_eq!(steps, ep.steps);
    assert_eq!(a.table().values(), b.table().values());
}

#[test]
fn random_ties_draw_every_best_action_alike_and_only_those() {
    let p = EpsilonGreedyRandomTies::new(Constant::new(0.0).unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(1);
    let mut counts = [0u32; 4];
    for _ in 0..40_000 {
        counts[p
            .choose(&[2.0, -1.0, 2.0, 2.0], 0, &mut rng)
            .unwrap()
            .index()] += 1;
    }
    assert_eq!(counts[1], 0);
    for c in [counts[0], counts[2], counts[3]] {
        // 13,333 expected each; 4 standard deviations is about 380.
        assert!((c as i64 - 13_333).abs() < 400, "{counts:?}");
    }
    // A unique best action draws nothing.
    let mut a = StdRng::seed_from_u64(2);
    let mut b = StdRng::seed_from_u64(2);
    assert_eq!(p.choose(&[0.0, 1.0], 0, &mut a).unwrap(), ActionId::new(1));
    assert_eq!(a.next_u64(), b.next_u64());
    // Epsilon 1: uniform over all.
    let all = EpsilonGreedyRandomTies::new(Constant::new(1.0).unwrap()).unwrap();
    let mut seen = [false; 3];
    for _ in 0..200 {
        seen[all.choose(&[5.0, 0.0, 0.0], 0, &mut rng).unwrap().index()] = true;
    }
    assert_eq!(seen, [true; 3]);
    assert!(p.choose(&[], 0, &mut rng).is_err());
    assert!(p.choose(&[f64::NAN, 1.0], 0, &mut rng).is_err());
    assert!(EpsilonGreedyRandomTies::new(Constant::new(1.5).unwrap()).is_err());
    let _ = StateId::new(0);
}

#[cfg(feature = "serde")]
#[test]
fn random_ties_round_trip_and_are_checked_on_load() {
    let p = EpsilonGreedyRandomTies::new(Constant::new(0.25).unwrap()).unwrap();
    let json = serde_json::to_string(&p).unwrap();
    let back: EpsilonGreedyRandomTies<Constant> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, p);
    let bad = json.replace("0.25", "1.5");
    assert!(serde_json::from_str::<EpsilonGreedyRandomTies<Constant>>(&bad).is_err());
}
