//! Hysteretic, maxmin, weighted and speedy Q-learning and R-learning (issue 20): each reaches
//! the known optimum of a small MDP through the crate's Agent and Trainer; the special cases
//! that are Q-learning are Q-learning bit for bit; weighted Q-learning's step by hand.

use qlearn::{
    Agent, Chain, EpsilonGreedy, Fixed, GridWorld, HystereticQLearning, MaxminQLearning, QLearning,
    QTable, RLearning, RhoUpdate, SpeedyPrevious, SpeedyQLearning, SpeedyStepSize, StepSize,
    Tabular, Trainer, UpdateRule, VarianceWeights, WeightedQLearning,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, Constant, Environment, StateId, Step, Transition};

type RandomAgent<U> = Agent<Fixed<Tabular>, EpsilonGreedy<Constant>, U, Constant>;

fn agent<U: UpdateRule>(
    table: QTable,
    rule: U,
    epsilon: f64,
    step_size: StepSize<Constant>,
    gamma: f64,
) -> RandomAgent<U> {
    Agent::builder()
        .fixed(Tabular::new(table.n_states()))
        .policy(EpsilonGreedy::new(Constant::new(epsilon).unwrap()).unwrap())
        .update_rule(rule)
        .step_size(step_size)
        .gamma(gamma)
        .table(table)
        .build()
        .unwrap()
}

fn constant_step(alpha: f64) -> StepSize<Constant> {
    StepSize::global(Constant::new(alpha).unwrap()).unwrap()
}

/// 1/n(s, a)^0.8: Robbins-Monro, so that a stochastic MDP's noise averages out.
fn visit_step() -> StepSize<Constant> {
    StepSize::VisitCount { exponent: 0.8 }
}

fn train<U: UpdateRule, Env: Environment<Observation = StateId>>(
    env: &mut Env,
    agent: &mut RandomAgent<U>,
    episodes: usize,
    max_steps: u64,
    seed: u64,
) {
    let trainer = Trainer::builder()
        .episodes(episodes)
        .max_steps(max_steps)
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    trainer.train(env, agent, &mut (), &mut rng).unwrap();
}

/// Q* of a chain from its model (`Chain::outcomes`), by value iteration to 1e-14.
fn chain_q_star(c: &Chain, gamma: f64) -> Vec<f64> {
    let n = c.n_states();
    let mut q = vec![0.0f64; n * 2];
    loop {
        let prev = q.clone();
        for s in 0..n - 1 {
            for a in 0..2 {
                let outcomes = c.outcomes(StateId::new(s), ActionId::new(a)).unwrap();
                q[s * 2 + a] = outcomes
                    .iter()
                    .map(|&(s2, p, r, done)| {
                        let v = if done {
                            0.0
                        } else {
                            prev[s2.index() * 2].max(prev[s2.index() * 2 + 1])
                        };
                        p * (r + gamma * v)
                    })
                    .sum();
            }
        }
        let delta = q
            .iter()
            .zip(&prev)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if delta < 1e-14 {
            return q;
        }
    }
}

/// The largest |Q - Q*| over the chain's non-terminal states.
fn worst_error(q: &QTable, q_star: &[f64]) -> f64 {
    let n = q_star.len() - 2; // the last state is terminal: never updated
    q.values()[..n]
        .iter()
        .zip(&q_star[..n])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

fn table(n_states: usize, n_actions: usize) -> QTable {
    QTable::builder()
        .n_states(n_states)
        .n_actions(n_actions)
        .build()
        .unwrap()
}

const GAMMA: f64 = 0.9;

#[test]
fn hysteretic_q_learning_converges_to_q_star_on_a_deterministic_chain() {
    // Deterministic: hysteresis moves the fixed point only where outcomes vary, so Q* is still
    // its limit, from both sides (initial values above Q* come down at the slow rate beta).
    let mut env = Chain::new(6, 1.0).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let rule = HystereticQLearning::new(Constant::new(0.05).unwrap()).unwrap();
    let mut a = agent(
        QTable::new(6, 2, 2.0).unwrap(),
        rule,
        1.0,
        constant_step(0.5),
        GAMMA,
    );
    train(&mut env, &mut a, 600, 500, 1);
    let err = worst_error(a.table(), &q_star);
    assert!(err < 1e-6, "max |Q - Q*| = {err}");
}

#[test]
fn hysteretic_q_learning_is_optimistic_where_outcomes_vary() {
    // Slip 0.3: Q-learning's limit is Q*; hysteretic Q-learning with beta < alpha sits above it.
    let env = Chain::new(6, 1.0).unwrap().with_slip(0.3).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let rule = HystereticQLearning::new(Constant::new(0.01).unwrap()).unwrap();
    let mut a = agent(table(6, 2), rule, 1.0, constant_step(0.1), GAMMA);
    train(&mut env.clone(), &mut a, 2000, 500, 2);
    let above = a.table().values()[..10]
        .iter()
        .zip(&q_star)
        .all(|(q, s)| q > s);
    assert!(above, "{:?} vs Q* {:?}", a.table().values(), q_star);
}

fn bits(q: &QTable) -> Vec<u64> {
    q.values().iter().map(|v| v.to_bits()).collect()
}

#[test]
fn hysteretic_q_learning_with_beta_equal_to_alpha_is_q_learning_bit_for_bit() {
    // Cliff walking: -1 a step and -100 at the cliff, so that many TD errors are below 0 and
    // take beta.
    let run = |hysteretic: Option<f64>| {
        let mut env = GridWorld::cliff_walking();
        let n = env.n_states();
        let q = match hysteretic {
            Some(beta) => {
                let rule = HystereticQLearning::new(Constant::new(beta).unwrap()).unwrap();
                let mut a = agent(table(n, 4), rule, 0.1, constant_step(0.1), 1.0);
                train(&mut env, &mut a, 200, 1000, 3);
                a.into_table()
            }
            None => {
                let mut a = agent(
                    table(n, 4),
                    QLearning::default(),
                    0.1,
                    constant_step(0.1),
                    1.0,
                );
                train(&mut env, &mut a, 200, 1000, 3);
                a.into_table()
            }
        };
        bits(&q)
    };
    let q = run(None);
    assert_eq!(run(Some(0.1)), q);
    // And the rule does take its second rate: another beta gives another table.
    assert_ne!(run(Some(0.05)), q);
}

#[test]
fn maxmin_q_learning_with_one_estimate_is_q_learning_bit_for_bit() {
    let run = |n: Option<usize>| {
        let mut env = GridWorld::cliff_walking();
        let t = table(env.n_states(), 4);
        match n {
            Some(n) => {
                let rule = MaxminQLearning::builder().estimates(n).build(&t).unwrap();
                let mut a = agent(t, rule, 0.1, constant_step(0.1), 1.0);
                train(&mut env, &mut a, 200, 1000, 4);
                bits(a.table())
            }
            None => {
                let mut a = agent(t, QLearning::default(), 0.1, constant_step(0.1), 1.0);
                train(&mut env, &mut a, 200, 1000, 4);
                bits(a.table())
            }
        }
    };
    let q = run(None);
    assert_eq!(run(Some(1)), q);
    assert_ne!(run(Some(2)), q);
}

#[test]
fn maxmin_q_learning_converges_to_q_star_on_a_chain() {
    // Deterministic: on a slippery chain the min of the noisy estimates lies below Q* while
    // the steps are large (`maxmin_q_learning_underestimates_where_outcomes_vary`).
    let mut env = Chain::new(5, 1.0).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let t = table(5, 2);
    let rule = MaxminQLearning::builder().estimates(3).build(&t).unwrap();
    let mut a = agent(t, rule, 1.0, constant_step(0.5), GAMMA);
    train(&mut env, &mut a, 1000, 500, 5);
    // Every estimate has converged, and so has their min, on which the agent acts.
    for q in std::iter::once(a.table()).chain(a.rule().others()) {
        let err = worst_error(q, &q_star);
        assert!(err < 1e-9, "max |Q_i - Q*| = {err}");
    }
    let g = a.table().greedy_policy();
    assert!(
        g[..4].iter().all(|a| a.index() == 1),
        "right everywhere: {g:?}"
    );
}

#[test]
fn maxmin_q_learning_underestimates_where_outcomes_vary() {
    // Slip 0.2, steps 1/n^0.8: after 3000 episodes Q-learning is close to Q*, the min of three
    // noisy estimates below it everywhere (the bias the paper trades against Q-learning's
    // overestimate; it vanishes as the steps do).
    let env = Chain::new(5, 1.0).unwrap().with_slip(0.2).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let t = table(5, 2);
    let mut ql = agent(t.clone(), QLearning::default(), 1.0, visit_step(), GAMMA);
    train(&mut env.clone(), &mut ql, 3000, 500, 5);
    let rule = MaxminQLearning::builder().estimates(3).build(&t).unwrap();
    let mut mm = agent(t, rule, 1.0, visit_step(), GAMMA);
    train(&mut env.clone(), &mut mm, 3000, 500, 5);
    let (e_ql, e_mm) = (
        worst_error(ql.table(), &q_star),
        worst_error(mm.table(), &q_star),
    );
    // `-- --nocapture` prints them: 0.003 and 0.158 when this was written.
    println!("max |Q - Q*|: Q-learning {e_ql}, maxmin (N = 3) {e_mm}");
    assert!(e_ql < 0.01, "{e_ql}");
    let mut scratch = vec![0.0; 2];
    for s in 0..4 {
        let q_min = mm.rule().action_values(mm.table(), s, &mut scratch);
        for a in 0..2 {
            assert!(q_min[a] < q_star[s * 2 + a], "state {s}, action {a}");
            // The agent acts on the min of the estimates.
            let min = std::iter::once(mm.table())
                .chain(mm.rule().others())
                .map(|q| q.values()[s * 2 + a])
                .fold(f64::INFINITY, f64::min);
            assert_eq!(q_min[a], min);
        }
    }
}

/// An agent over 6 states whose table starts with 2.
fn growing<U: UpdateRule>(rule: impl Fn(&QTable) -> U) -> RandomAgent<U> {
    let t = table(2, 2);
    Agent::builder()
        .fixed(Tabular::new(6))
        .policy(EpsilonGreedy::new(Constant::new(1.0).unwrap()).unwrap())
        .update_rule(rule(&t))
        .step_size(constant_step(0.5))
        .gamma(GAMMA)
        .table(t)
        .build()
        .unwrap()
}

#[test]
fn rules_with_state_of_their_own_grow_with_the_agents_table() {
    // The agent grows its table to the states the encoder gives, and the rule's own state with
    // it; the rules then learn over all of them.
    let mut env = Chain::new(6, 1.0).unwrap();
    let mut rng = StdRng::seed_from_u64(14);
    let mut a = growing(|t| MaxminQLearning::builder().estimates(2).build(t).unwrap());
    assert_eq!(a.rule().others()[0].n_states(), 2);
    train(&mut env, &mut a, 5, 100, 14);
    assert_eq!(
        (a.table().n_states(), a.rule().others()[0].n_states()),
        (6, 6)
    );
    let mut a = growing(|t| SpeedyQLearning::builder().build(t).unwrap());
    assert_eq!(a.rule().updates(5, 1), None);
    a.start(&StateId::new(5), &mut rng).unwrap();
    assert_eq!((a.table().n_states(), a.rule().updates(5, 1)), (6, Some(0)));
    train(&mut env, &mut a, 5, 100, 15);
    let mut a = growing(|t| WeightedQLearning::builder().samples(10).build(t).unwrap());
    assert_eq!(a.rule().sd(5, 1), None);
    train(&mut env, &mut a, 5, 100, 16);
    assert_eq!((a.table().n_states(), a.rule().sd(5, 1)), (6, Some(1e10)));
}

#[test]
fn speedy_q_learning_converges_to_q_star_on_a_slippery_chain() {
    let env = Chain::new(5, 1.0).unwrap().with_slip(0.2).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let t = table(5, 2);
    let mut errors = Vec::new();
    for previous in [SpeedyPrevious::PerEntry, SpeedyPrevious::LastStep] {
        let rule = SpeedyQLearning::builder()
            .previous(previous)
            .build(&t)
            .unwrap();
        // The agent's step size is not used with the rule's own 1/(k + 1).
        let mut a = agent(t.clone(), rule, 1.0, constant_step(1.0), GAMMA);
        train(&mut env.clone(), &mut a, 3000, 500, 6);
        assert!(a.rule().updates(0, 1).unwrap() > 1000);
        errors.push(worst_error(a.table(), &q_star));
    }
    // `-- --nocapture` prints them: 0.029 and 0.097 when this was written.
    println!(
        "max |Q - Q*|: per entry {}, last step {}",
        errors[0], errors[1]
    );
    assert!(errors[0] < 0.05, "per entry: max |Q - Q*| = {}", errors[0]);
    // mushroom-rl's previous iterate makes the rule nearly Q-learning with steps 1/(k + 1),
    // which is slower for gamma = 0.9.
    assert!(errors[1] > 2.0 * errors[0], "{errors:?}");
}

#[test]
fn speedy_q_learning_with_the_agents_step_size_converges_too() {
    let mut env = Chain::new(5, 1.0).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let t = table(5, 2);
    let rule = SpeedyQLearning::builder()
        .step_size(SpeedyStepSize::Agent)
        .build(&t)
        .unwrap();
    let mut a = agent(t, rule, 1.0, constant_step(0.3), GAMMA);
    train(&mut env, &mut a, 500, 500, 7);
    let err = worst_error(a.table(), &q_star);
    assert!(err < 1e-9, "max |Q - Q*| = {err}");
}

#[test]
fn speedy_q_learning_steps_as_the_paper_writes_them() {
    // Two states, one action; s0 -> s1 (reward 1), s1 -> s0 (reward 0).
    // Both previous iterates give the same steps here.
    for previous in [SpeedyPrevious::PerEntry, SpeedyPrevious::LastStep] {
        let mut q = QTable::new(2, 1, 0.0).unwrap();
        let mut rule = SpeedyQLearning::builder()
            .previous(previous)
            .build(&q)
            .unwrap();
        let mut rng = StdRng::seed_from_u64(0);
        let (s0, s1, a) = (StateId::new(0), StateId::new(1), ActionId::new(0));
        let up = |q: &mut QTable, rule: &mut SpeedyQLearning, s, r, s2, rng: &mut StdRng| {
            let t = Transition::new(s, a, r, s2, false);
            rule.update(q, &t, None, 0.5, 0.5, 0, rng).unwrap();
        };
        // k = 0: alpha 1, Q_{-1} = Q_0 = 0: Q(s0) = 1.
        up(&mut q, &mut rule, s0, 1.0, s1, &mut rng);
        assert_eq!(q.values(), &[1.0, 0.0]);
        // s1 -> s0, k = 0: T Q_prev = 0 (s0 before its update: 0), T Q_now = 0.5 * 1; alpha 1
        // gives T Q_prev = 0.
        up(&mut q, &mut rule, s1, 0.0, s0, &mut rng);
        assert_eq!(q.values(), &[1.0, 0.0]);
        // s0 -> s1, k = 1: alpha 1/2; T Q_prev = 1 + 0.5 * 0 (s1 before: 0), T Q_now = 1 + 0.5 * 0.
        // Q = 1 + 0.5 (1 - 1) + 0.5 (1 - 1) = 1.
        up(&mut q, &mut rule, s0, 1.0, s1, &mut rng);
        assert_eq!(q.values(), &[1.0, 0.0]);
        // Now a change: s1 -> s0 with reward 2, k = 1, alpha 1/2: the previous update left s0 at
        // 1 (its old value 1), so T Q_prev = T Q_now = 2 + 0.5 = 2.5; Q(s1) = 0 + 0.5 * 2.5 + 0 = 1.25.
        up(&mut q, &mut rule, s1, 2.0, s0, &mut rng);
        assert_eq!(q.values(), &[1.0, 1.25]);
        // s0 -> s1, k = 2, alpha 1/3: T Q_prev = 1 + 0.5 * 0 = 1 (s1 before: 0), T Q_now =
        // 1 + 0.5 * 1.25 = 1.625: Q = 1 + (1 - 1)/3 + (2/3)(0.625).
        up(&mut q, &mut rule, s0, 1.0, s1, &mut rng);
        let want = 1.0 + (1.0 / 3.0) * (1.0 - 1.0) + (1.0 - 1.0 / 3.0) * (1.625 - 1.0);
        assert_eq!(q.values(), &[want, 1.25]);
    }
}

#[test]
fn weighted_q_learning_converges_to_q_star_on_a_slippery_chain() {
    let env = Chain::new(5, 1.0).unwrap().with_slip(0.2).unwrap();
    let q_star = chain_q_star(&env, GAMMA);
    let t = table(5, 2);
    for weights in [VarianceWeights::MushroomRl, VarianceWeights::WeightedMean] {
        let rule = WeightedQLearning::builder()
            .samples(200)
            .variance_weights(weights)
            .build(&t)
            .unwrap();
        let mut a = agent(t.clone(), rule, 1.0, visit_step(), GAMMA);
        train(&mut env.clone(), &mut a, 1500, 500, 8);
        let err = worst_error(a.table(), &q_star);
        println!("{weights:?}: max |Q - Q*| = {err}");
        assert!(err < 0.03, "{weights:?}: max |Q - Q*| = {err}");
    }
}

#[test]
fn weighted_q_learning_steps_as_mushroom_rl_computes_them() {
    // Two actions in s1 with known statistics; s0 -> s1. The weights come from the samples:
    // with s1's two actions far apart (10 and 0, standard deviations 1e-5 after two updates
    // each with the same target) every sample goes to action 0, so the target is r + gamma 10.
    let mut q = QTable::new(2, 2, 0.0).unwrap();
    let mut rule = WeightedQLearning::builder().samples(50).build(&q).unwrap();
    let mut rng = StdRng::seed_from_u64(9);
    let (s0, s1) = (StateId::new(0), StateId::new(1));
    let terminal = |a: usize, r: f64| Transition::new(s1, ActionId::new(a), r, s1, true);
    let alpha = 0.5;
    // mushroom-rl's recursions, by hand, for the targets 10, 10 of (s1, a0) from Q = Q2 = 0:
    // Q: 5, 7.5. Q2: 50, 75. w1: 0.5, 0.75. w2: 0.25, 0.25^2 + 0.25 = 0.3125.
    // var = 75 - 56.25 = 18.75, var_est = 18.75 * 0.3125 / (2 * 0.75 + 1e-10).
    for _ in 0..2 {
        rule.update(&mut q, &terminal(0, 10.0), None, alpha, 0.9, 0, &mut rng)
            .unwrap();
    }
    let var_est: f64 = 18.75 * 0.3125 / (2.0 * 0.75 + 1e-10);
    let sd = rule.sd(1, 0).unwrap();
    assert!(
        (sd - var_est.sqrt()).abs() < 1e-12 * sd,
        "{sd} vs {}",
        var_est.sqrt()
    );
    assert_eq!(q.get(s1, ActionId::new(0)).unwrap(), 7.5);
    // One update: still the prior 1e10.
    rule.update(&mut q, &terminal(1, -10.0), None, alpha, 0.9, 0, &mut rng)
        .unwrap();
    assert_eq!(rule.sd(1, 1), Some(1e10));
    // Action 1 at -5 with sd 1e10 against action 0 at 7.5 with sd 1.98: about half the samples
    // each. The target is r + gamma (w0 7.5 + w1 (-5)) with w0 + w1 = 1 and w0 = k / 50.
    let t = Transition::new(s0, ActionId::new(0), 1.0, s1, false);
    let td = rule
        .update(&mut q, &t, None, 1.0, 0.9, 0, &mut rng)
        .unwrap();
    let target = td; // Q(s0, a0) was 0 and alpha 1: the new value is the target.
    let w0 = ((target - 1.0) / 0.9 + 5.0) / 12.5;
    let k = w0 * 50.0;
    assert!(
        (k - k.round()).abs() < 1e-9,
        "w0 = {w0}: a multiple of 1/50"
    );
    assert!(
        (10.0..=40.0).contains(&k.round()),
        "w0 = {w0}: about one half"
    );
    assert_eq!(q.get(s0, ActionId::new(0)).unwrap(), target);
    // The paper's variance of a weighted mean: 18.75 * 0.3125 / 0.75^2.
    let mut q2 = QTable::new(2, 2, 0.0).unwrap();
    let mut paper = WeightedQLearning::builder()
        .variance_weights(VarianceWeights::WeightedMean)
        .build(&q2)
        .unwrap();
    for _ in 0..2 {
        paper
            .update(&mut q2, &terminal(0, 10.0), None, alpha, 0.9, 0, &mut rng)
            .unwrap();
    }
    let want = (18.75f64 * 0.3125 / 0.5625).sqrt();
    let sd = paper.sd(1, 0).unwrap();
    assert!((sd - want).abs() < 1e-12 * want, "{sd} vs {want}");
}

/// A continuing task shaped like obstacle avoidance: in the open (state 0) driving on pays 1
/// and meets an obstacle (state 1) with probability 0.2; turning pays 0. At the obstacle,
/// turning clears it with probability 0.9; driving on crashes (-10) into state 2, from which
/// any action recovers to the open at -1. It never terminates.
#[derive(Clone)]
struct Avoidance {
    s: usize,
}

/// (probability, reward, next state) of each outcome.
fn avoidance_model(s: usize, a: usize) -> Vec<(f64, f64, usize)> {
    match (s, a) {
        (0, 0) => vec![(0.8, 1.0, 0), (0.2, 1.0, 1)],
        (0, _) => vec![(1.0, 0.0, 0)],
        (1, 0) => vec![(1.0, -10.0, 2)],
        (1, _) => vec![(0.9, 0.0, 0), (0.1, 0.0, 1)],
        _ => vec![(1.0, -1.0, 0)],
    }
}

impl Environment for Avoidance {
    type Observation = StateId;
    type Error = qlearn::Error;
    fn n_actions(&self) -> usize {
        2
    }
    fn reset<R: rand::Rng + ?Sized>(&mut self, _rng: &mut R) -> qlearn::Result<StateId> {
        self.s = 0;
        Ok(StateId::new(0))
    }
    fn step<R: rand::Rng + ?Sized>(
        &mut self,
        a: ActionId,
        rng: &mut R,
    ) -> qlearn::Result<Step<StateId>> {
        use rand::RngExt;
        let u: f64 = rng.random();
        let mut acc = 0.0;
        let outcomes = avoidance_model(self.s, a.index());
        let mut pick = outcomes[outcomes.len() - 1];
        for o in &outcomes {
            acc += o.0;
            if u < acc {
                pick = *o;
                break;
            }
        }
        self.s = pick.2;
        Ok(Step::new(StateId::new(pick.2), pick.1, false, false))
    }
}

/// The optimal average reward and a gain-optimal policy, by relative value iteration.
fn avoidance_optimum() -> (f64, [usize; 3]) {
    let mut h = [0.0f64; 3];
    let q_of = |h: &[f64; 3], s, a| {
        avoidance_model(s, a)
            .iter()
            .map(|&(p, r, s2)| p * (r + h[s2]))
            .sum::<f64>()
    };
    for _ in 0..100_000 {
        let mut next = [0.0; 3];
        for (s, n) in next.iter_mut().enumerate() {
            *n = q_of(&h, s, 0).max(q_of(&h, s, 1));
        }
        let rho = next[0];
        let done = (0..3).all(|s| (next[s] - rho - h[s]).abs() < 1e-13);
        h = next.map(|v| v - rho);
        if done {
            let policy = [0, 1, 2].map(|s| usize::from(q_of(&h, s, 1) > q_of(&h, s, 0)));
            return (rho, policy);
        }
    }
    panic!("relative value iteration did not converge")
}

#[test]
fn r_learning_finds_the_optimal_average_reward_of_a_continuing_task() {
    let (rho_star, policy) = avoidance_optimum();
    assert_eq!(
        &policy[..2],
        &[0, 1],
        "drive on in the open, turn at the obstacle"
    );
    for update in [RhoUpdate::AfterUpdate, RhoUpdate::BeforeUpdate] {
        let rule = RLearning::new(Constant::new(0.002).unwrap())
            .unwrap()
            .with_rho_update(update);
        let mut a = agent(table(3, 2), rule, 0.1, visit_step(), 1.0);
        // Truncated, never terminated: R-learning bootstraps across the time limit.
        train(&mut Avoidance { s: 0 }, &mut a, 20, 5000, 10);
        let rho = a.rule().rho();
        println!("{update:?}: rho {rho}, rho* {rho_star}");
        // rho estimates the greedy policy's average reward from the greedy steps of an
        // epsilon-greedy run (0.802 for rho* = 0.818 when this was written: the values it
        // learns from carry the exploration's cost).
        assert!(
            (rho - rho_star).abs() < 0.03,
            "{update:?}: rho {rho} vs rho* {rho_star}"
        );
        let greedy = a.table().greedy_policy();
        assert_eq!(greedy[0].index(), policy[0], "{update:?}");
        assert_eq!(greedy[1].index(), policy[1], "{update:?}");
    }
}

/// Two runs of each rule from one seed give the same table bit for bit; the values match those
/// recorded when the rules were written (`cargo test -p qlearn --all-features --test more_rules
/// seeded -- --nocapture` prints them), to 1e-12: weighted Q-learning draws Gaussians through
/// `ln` and `sin_cos`, which may differ in the last bit across platforms' libm.
#[test]
fn seeded_runs_are_stable() {
    fn run<U: UpdateRule>(rule: impl Fn(&QTable) -> U, gamma: f64) -> Vec<f64> {
        let mut env = Chain::new(5, 1.0).unwrap().with_slip(0.2).unwrap();
        let t = table(5, 2);
        let mut a = agent(t.clone(), rule(&t), 0.3, constant_step(0.2), gamma);
        train(&mut env, &mut a, 50, 200, 11);
        a.into_table().values().to_vec()
    }
    type Run = Box<dyn Fn() -> Vec<f64>>;
    let c = |v: f64| Constant::new(v).unwrap();
    let runs: Vec<(&str, Run, [f64; 8])> = vec![
        (
            "hysteretic",
            Box::new(move || run(|_| HystereticQLearning::new(c(0.02)).unwrap(), GAMMA)),
            [
                0.5972324908538967,
                0.7181482148636541,
                0.6142947755479808,
                0.8000382588596124,
                0.6373807442347637,
                0.8928707991625278,
                0.5452026910606385,
                0.9958630347615993,
            ],
        ),
        (
            "maxmin",
            Box::new(|| {
                let rule = |t: &QTable| MaxminQLearning::builder().estimates(3).build(t).unwrap();
                run(rule, GAMMA)
            }),
            [
                0.026143523164644283,
                0.13589802738799173,
                0.04321540508801524,
                0.2555179920087334,
                0.04732396762162275,
                0.4563803916213944,
                0.17498372575769436,
                0.8714867114647343,
            ],
        ),
        (
            "weighted",
            Box::new(|| {
                let rule = |t: &QTable| WeightedQLearning::builder().samples(100).build(t).unwrap();
                run(rule, GAMMA)
            }),
            [
                0.47066550649214095,
                0.48576485360135613,
                0.4805074311847961,
                0.6333813818115978,
                0.5567333367480936,
                0.7693173806568441,
                0.6860018675206798,
                0.932849904484394,
            ],
        ),
        (
            "speedy",
            Box::new(|| {
                run(
                    |t: &QTable| SpeedyQLearning::builder().build(t).unwrap(),
                    GAMMA,
                )
            }),
            [
                0.09445265992712285,
                0.4700627932083075,
                0.3341009353129306,
                0.608856857211543,
                0.2582453101664138,
                0.7951407593487433,
                0.5184951148770144,
                0.9352797385601512,
            ],
        ),
        (
            "r-learning",
            Box::new(move || run(|_| RLearning::new(c(0.05)).unwrap(), 1.0)),
            [
                -0.3917245649304513,
                -0.25108967542466226,
                -0.35256345669746136,
                -0.08019592620186328,
                -0.08774148597345649,
                0.34161356114091057,
                0.19404003369972367,
                0.7180397106394776,
            ],
        ),
    ];
    for (name, f, recorded) in &runs {
        let (a, b) = (f(), f());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{name}");
        println!("{name}: {a:?}");
        for (x, r) in a.iter().zip(recorded) {
            assert!((x - r).abs() <= 1e-12 * r.abs().max(1.0), "{name}: {a:?}");
        }
    }
}

/// Rewards near f64::MAX: every rule refuses the update that overflows with Error::Overflow and
/// leaves the table, and its own state, as they were.
#[test]
fn overflowing_updates_leave_every_rule_and_table_unchanged() {
    fn check<U: UpdateRule + Clone + PartialEq + std::fmt::Debug>(
        name: &str,
        mut rule: U,
        gamma: f64,
    ) {
        let mut q = QTable::new(2, 2, 0.0).unwrap();
        q.set(StateId::new(1), ActionId::new(0), f64::MAX).unwrap();
        q.set(StateId::new(1), ActionId::new(1), f64::MAX).unwrap();
        let t = Transition::new(
            StateId::new(0),
            ActionId::new(0),
            f64::MAX,
            StateId::new(1),
            false,
        );
        let (q0, r0) = (q.clone(), rule.clone());
        let mut rng = StdRng::seed_from_u64(12);
        let e = rule.update(&mut q, &t, None, 1.0, gamma, 0, &mut rng);
        assert!(
            matches!(e, Err(qlearn::Error::Overflow { .. })),
            "{name}: {e:?}"
        );
        assert_eq!(q, q0, "{name}");
        assert_eq!(rule, r0, "{name}");
    }
    let t = QTable::new(2, 2, 0.0).unwrap();
    let c = |v: f64| Constant::new(v).unwrap();
    check("hysteretic", HystereticQLearning::new(c(0.1)).unwrap(), 1.0);
    // N = 1: maxmin's other estimates would have to be as large for the min to overflow.
    let mm = MaxminQLearning::builder().estimates(1).build(&t).unwrap();
    check("maxmin", mm, 1.0);
    check(
        "weighted",
        WeightedQLearning::builder().samples(10).build(&t).unwrap(),
        1.0,
    );
    check("speedy", SpeedyQLearning::builder().build(&t).unwrap(), 1.0);
    check("r-learning", RLearning::new(c(0.1)).unwrap(), 1.0);
}

#[test]
fn parameters_are_checked_where_they_are_given() {
    let t = QTable::new(2, 2, 0.0).unwrap();
    let c = |v: f64| Constant::new(v).unwrap();
    assert!(HystereticQLearning::new(c(1.5)).is_err());
    assert!(HystereticQLearning::new(c(0.0)).is_ok());
    assert!(RLearning::new(c(0.0)).is_err());
    assert!(RLearning::new(c(0.1)).unwrap().with_rho(f64::NAN).is_err());
    assert!(MaxminQLearning::builder().estimates(0).build(&t).is_err());
    assert!(
        MaxminQLearning::builder()
            .estimates(1025)
            .build(&t)
            .is_err()
    );
    assert!(WeightedQLearning::builder().samples(0).build(&t).is_err());
    assert!(
        WeightedQLearning::builder()
            .prior_sd(0.0)
            .build(&t)
            .is_err()
    );
    assert!(
        WeightedQLearning::builder()
            .prior_sd(f64::INFINITY)
            .build(&t)
            .is_err()
    );
    // R-learning is undiscounted: another gamma is refused, the table unchanged.
    let mut q = t.clone();
    let mut rule = RLearning::new(c(0.1)).unwrap();
    let tr = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        1.0,
        StateId::new(1),
        false,
    );
    let e = rule.update(
        &mut q,
        &tr,
        None,
        0.5,
        0.9,
        0,
        &mut StdRng::seed_from_u64(0),
    );
    assert!(
        matches!(e, Err(qlearn::Error::InvalidParameter(_))),
        "{e:?}"
    );
    assert_eq!(q, t);
    // A rule with tables of its own refuses an agent table of another shape.
    let other = QTable::new(3, 2, 0.0).unwrap();
    let build = |rule| {
        Agent::builder()
            .fixed(Tabular::new(2))
            .policy(EpsilonGreedy::new(c(0.1)).unwrap())
            .update_rule(rule)
            .step_size(constant_step(0.1))
            .gamma(0.9)
            .table(QTable::new(2, 3, 0.0).unwrap())
            .build()
            .map(|_| ())
    };
    assert!(
        build(
            MaxminQLearning::builder()
                .estimates(2)
                .build(&other)
                .unwrap()
        )
        .is_err()
    );
}

/// Each rule's state survives a save and a load; crafted files are errors, not rules that
/// misbehave later.
#[cfg(feature = "serde")]
#[test]
fn saved_rules_load_back_and_crafted_ones_are_refused() {
    use serde::{Serialize, de::DeserializeOwned};
    fn round<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(v: &T) -> String {
        let json = serde_json::to_string(v).unwrap();
        let back: T = serde_json::from_str(&json).unwrap();
        assert_eq!(&back, v);
        json
    }
    fn refused<T: DeserializeOwned>(json: &str) {
        assert!(serde_json::from_str::<T>(json).is_err(), "{json}");
    }
    // Rules that have learned something: a few seeded steps of an agent each.
    let env = Chain::new(4, 1.0).unwrap().with_slip(0.2).unwrap();
    let c = |v: f64| Constant::new(v).unwrap();
    let t = table(4, 2);
    macro_rules! learned {
        ($rule:expr, $gamma:expr) => {{
            let mut a = agent(t.clone(), $rule, 0.5, constant_step(0.3), $gamma);
            train(&mut env.clone(), &mut a, 5, 50, 13);
            a.rule().clone()
        }};
    }
    let h = learned!(HystereticQLearning::new(c(0.05)).unwrap(), GAMMA);
    let json = round(&h);
    refused::<HystereticQLearning<Constant>>(&json.replace("0.05", "1.5"));

    let m = learned!(
        MaxminQLearning::builder().estimates(3).build(&t).unwrap(),
        GAMMA
    );
    let json = round(&m);
    // One estimate with a state fewer than the other.
    let other = serde_json::to_string(&QTable::new(3, 2, 0.0).unwrap()).unwrap();
    let first = serde_json::to_string(&m.others()[0]).unwrap();
    refused::<MaxminQLearning>(&format!("{{\"others\":[{first},{other}]}}"));
    assert!(json.starts_with("{\"others\":["));

    let w = learned!(
        WeightedQLearning::builder().samples(20).build(&t).unwrap(),
        GAMMA
    );
    let json = round(&w);
    refused::<WeightedQLearning>(&json.replace("\"samples\":20", "\"samples\":0"));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let mut bad = v.clone();
    bad["stats"][0]["w1"] = serde_json::json!(2.0);
    refused::<WeightedQLearning>(&bad.to_string());
    let mut bad = v.clone();
    bad["stats"][0]["sd"] = serde_json::json!(-1.0);
    refused::<WeightedQLearning>(&bad.to_string());
    let mut bad = v;
    bad["stats"].as_array_mut().unwrap().pop();
    refused::<WeightedQLearning>(&bad.to_string());

    for previous in [SpeedyPrevious::PerEntry, SpeedyPrevious::LastStep] {
        let s = learned!(
            SpeedyQLearning::builder()
                .previous(previous)
                .build(&t)
                .unwrap(),
            GAMMA
        );
        let json = round(&s);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let mut bad = v.clone();
        bad["updates"].as_array_mut().unwrap().pop();
        refused::<SpeedyQLearning>(&bad.to_string());
        let mut bad = v;
        match previous {
            SpeedyPrevious::PerEntry => bad["before"][0] = serde_json::Value::Null,
            _ => bad["previous"] = serde_json::json!({"index": 99, "value": 0.0}),
        }
        refused::<SpeedyQLearning>(&bad.to_string());
    }

    let r = learned!(RLearning::new(c(0.05)).unwrap(), 1.0);
    assert_ne!(r.rho(), 0.0);
    let json = round(&r);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let mut bad = v.clone();
    bad["rho"] = serde_json::Value::Null;
    refused::<RLearning<Constant>>(&bad.to_string());
    let mut bad = v;
    bad["beta"] = serde_json::to_value(c(0.0)).unwrap();
    refused::<RLearning<Constant>>(&bad.to_string());
}

#[test]
fn speedy_q_learning_built_from_another_table_steps_as_from_the_agents_own() {
    // The previous iterate of an entry not yet updated is the agent's table's value: a rule
    // built from a table of another initial value (or a rule grown with the agent's table)
    // took the other table's instead, silently (1.0 here where the first step gives 5.5).
    let t = Transition::new(
        StateId::new(0),
        ActionId::new(0),
        1.0,
        StateId::new(1),
        false,
    );
    for previous in [SpeedyPrevious::PerEntry, SpeedyPrevious::LastStep] {
        let mut answers = Vec::new();
        for built_from in [
            QTable::new(2, 2, 5.0).unwrap(),
            QTable::new(2, 2, 0.0).unwrap(),
        ] {
            let mut rule = SpeedyQLearning::builder()
                .previous(previous)
                .build(&built_from)
                .unwrap();
            let mut q = QTable::new(2, 2, 5.0).unwrap();
            let mut rng = StdRng::seed_from_u64(0);
            rule.update(&mut q, &t, None, 0.5, 0.9, 0, &mut rng)
                .unwrap();
            answers.push(q.get(StateId::new(0), ActionId::new(0)).unwrap());
        }
        assert_eq!(answers, [5.5, 5.5], "{previous:?}");
    }
}
