//! Eligibility traces: lambda = 0 is the one-step rule bit for bit; true online TD(lambda) and
//! true online SARSA(lambda) equal the online lambda-return algorithm (computed directly here);
//! the sparse traces equal a dense reference; parameters, errors, episode ends, the active set's
//! bound.

use proptest::prelude::*;
use qlearn::traces::{
    DEFAULT_CUTOFF, SarsaLambda, TdLambda, Trace, TrueOnlineSarsaLambda, TrueOnlineTdLambda,
    WatkinsQLambda,
};
use qlearn::{
    Agent, EpsilonGreedy, Error, GridWorld, QLearning, QTable, Rewards, Sarsa, StepSize, Tabular,
    Trainer, UpdateRule, run_episode,
};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use somrl_traits::{ActionId, Constant, Environment, StateId, Transition};

const TRACES: [Trace; 3] = [Trace::Accumulating, Trace::Replacing, Trace::Dutch];

fn bits(q: &QTable) -> Vec<u64> {
    q.values().iter().map(|v| v.to_bits()).collect()
}

/// A table trained on a 6 x 6 grid (-1 a step) by an epsilon-greedy agent with `rule`.
fn trained<U: UpdateRule>(rule: U, seed: u64) -> QTable {
    let mut env = GridWorld::new(6, 6).unwrap().with_goal(5, 5, 0.0).unwrap();
    let mut agent = Agent::builder()
        .fixed(Tabular::new(env.n_states()))
        .policy(EpsilonGreedy::new(Constant::new(0.2).unwrap()).unwrap())
        .update_rule(rule)
        .step_size(StepSize::global(Constant::new(0.3).unwrap()).unwrap())
        .gamma(0.9)
        .table(QTable::new(env.n_states(), env.n_actions(), 0.0).unwrap())
        .build()
        .unwrap();
    let trainer = Trainer::builder()
        .episodes(60)
        .max_steps(60)
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    trainer
        .train(&mut env, &mut agent, &mut (), &mut rng)
        .unwrap();
    agent.into_table()
}

#[test]
fn lambda_zero_is_one_step_sarsa_and_q_learning_bit_for_bit() {
    for seed in [1, 2] {
        let sarsa = trained(Sarsa, seed);
        let q_learning = trained(QLearning::default(), seed);
        assert!(sarsa.values().iter().any(|v| *v != 0.0));
        for trace in TRACES {
            for cutoff in [0.0, DEFAULT_CUTOFF] {
                let b = SarsaLambda::builder()
                    .lambda(0.0)
                    .trace(trace)
                    .cutoff(cutoff);
                assert_eq!(bits(&trained(b.build().unwrap(), seed)), bits(&sarsa));
                let b = WatkinsQLambda::builder()
                    .lambda(0.0)
                    .trace(trace)
                    .cutoff(cutoff);
                assert_eq!(bits(&trained(b.build().unwrap(), seed)), bits(&q_learning));
            }
        }
        // And lambda > 0 is not (the comparison can fail).
        let rule = SarsaLambda::builder().lambda(0.5).build().unwrap();
        assert_ne!(bits(&trained(rule, seed)), bits(&sarsa));
    }
}

/// The online lambda-return algorithm (Sutton and Barto, 2nd ed., section 12.4; van Seijen et
/// al. 2016, eq. 9), computed directly: for every horizon h the updates of times 0..h are redone
/// from the episode's initial values w0 toward the truncated lambda-returns G^lambda_{t:h}, whose
/// n-step returns bootstrap from the values at time t + n - 1 (those of horizon t + n - 1). The
/// feature of time t is the one-hot index `idx[t]` (a state, or a state-action pair);
/// `idx[T]` is the successor of the last step, of value 0 when `terminal`. Returns the values of
/// every horizon 0..=T.
fn online_lambda_return(
    w0: &[f64],
    idx: &[usize],
    rewards: &[f64],
    terminal: bool,
    alpha: f64,
    gamma: f64,
    lambda: f64,
) -> Vec<Vec<f64>> {
    let big_t = rewards.len();
    let mut horizons = vec![w0.to_vec()];
    for h in 1..=big_t {
        // The value of the feature of time k under the values at time k - 1 (0 at the end).
        let boot = |k: usize, horizons: &Vec<Vec<f64>>| {
            if k == big_t && terminal {
                0.0
            } else {
                horizons[k - 1][idx[k]]
            }
        };
        let n_step = |t: usize, n: usize, horizons: &Vec<Vec<f64>>| {
            let mut g = 0.0;
            for i in 1..=n {
                g += gamma.powi(i as i32 - 1) * rewards[t + i - 1];
            }
            g + gamma.powi(n as i32) * boot(t + n, horizons)
        };
        let mut w = w0.to_vec();
        for t in 0..h {
            let mut g = 0.0;
            for n in 1..h - t {
                g += (1.0 - lambda) * lambda.powi(n as i32 - 1) * n_step(t, n, &horizons);
            }
            g += lambda.powi((h - t - 1) as i32) * n_step(t, h - t, &horizons);
            w[idx[t]] += alpha * (g - w[idx[t]]);
        }
        horizons.push(w);
    }
    horizons
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A recorded trajectory over `n` features: indices and rewards, random.
fn trajectory(n: usize, len: usize, rng: &mut StdRng) -> (Vec<usize>, Vec<f64>) {
    let idx = (0..=len).map(|_| rng.random_range(0..n)).collect();
    let rewards = (0..len).map(|_| rng.random_range(-1.0..1.0)).collect();
    (idx, rewards)
}

#[test]
fn true_online_td_lambda_is_the_online_lambda_return_algorithm() {
    let mut rng = StdRng::seed_from_u64(12);
    let mut checked = 0;
    for &(lambda, alpha, gamma) in &[
        (0.0, 0.3, 0.9),
        (0.5, 0.1, 1.0),
        (0.9, 0.5, 0.95),
        (1.0, 0.2, 0.9),
        (0.8, 1.0, 1.0),
    ] {
        for terminal in [true, false] {
            let (idx, rewards) = trajectory(5, 25, &mut rng);
            let w0: Vec<f64> = (0..5).map(|_| rng.random_range(-1.0..1.0)).collect();
            let expected =
                online_lambda_return(&w0, &idx, &rewards, terminal, alpha, gamma, lambda);
            let b = TrueOnlineTdLambda::builder().lambda(lambda).cutoff(0.0);
            let mut td = b.build().unwrap();
            let mut v = w0.clone();
            td.begin_episode();
            for t in 0..rewards.len() {
                let end = terminal && t + 1 == rewards.len();
                let next = (!end).then(|| StateId::new(idx[t + 1]));
                td.update(&mut v, StateId::new(idx[t]), rewards[t], next, alpha, gamma)
                    .unwrap();
                let d = max_diff(&v, &expected[t + 1]);
                assert!(d < 1e-12, "lambda {lambda} t {t}: {d}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 250);
}

#[test]
fn true_online_sarsa_lambda_is_the_online_lambda_return_algorithm_on_action_values() {
    let mut rng = StdRng::seed_from_u64(13);
    let (n_states, n_actions) = (4, 3);
    for &(lambda, alpha, gamma) in &[(0.7, 0.2, 0.9), (0.95, 0.6, 1.0), (0.3, 0.05, 0.5)] {
        let (idx, rewards) = trajectory(n_states * n_actions, 30, &mut rng);
        let w0: Vec<f64> = (0..n_states * n_actions)
            .map(|_| rng.random_range(-1.0..1.0))
            .collect();
        let expected = online_lambda_return(&w0, &idx, &rewards, true, alpha, gamma, lambda);
        let mut q = QTable::from_values(n_actions, 0.0, w0).unwrap();
        let b = TrueOnlineSarsaLambda::builder().lambda(lambda).cutoff(0.0);
        let mut rule = b.build().unwrap();
        rule.begin_episode();
        let pair = |i: usize| (StateId::new(i / n_actions), ActionId::new(i % n_actions));
        for t in 0..rewards.len() {
            let ((s, a), (s2, a2)) = (pair(idx[t]), pair(idx[t + 1]));
            let end = t + 1 == rewards.len();
            let tr = Transition::new(s, a, rewards[t], s2, end);
            rule.update(&mut q, &tr, Some(a2), alpha, gamma, t as u64, &mut rng)
                .unwrap();
            assert!(max_diff(q.values(), &expected[t + 1]) < 1e-12, "t {t}");
        }
    }
}

/// The tabular algorithms with a dense trace per entry, as the book writes them, with the same
/// cut-off (a trace at or below it is set to 0): the reference of the sparse traces. `watkins`
/// empties the traces when the transition's action is not greedy; `greedy_target` bootstraps
/// from max_b Q(s', b). `None` when a new value is not finite.
#[allow(clippy::too_many_arguments)]
fn dense_step(
    q: &mut [f64],
    z: &mut [f64],
    n_actions: usize,
    t: &Transition,
    a2: ActionId,
    watkins: bool,
    trace: Trace,
    (alpha, gamma, lambda, cutoff): (f64, f64, f64, f64),
) -> Option<()> {
    let (s, s2) = (
        t.state.index() * n_actions,
        t.next_state.index() * n_actions,
    );
    let i = s + t.action.index();
    let max = |row: &[f64]| row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if watkins && q[i] < max(&q[s..s + n_actions]) {
        z.iter_mut().for_each(|z| *z = 0.0);
    }
    let boot = if t.terminated {
        0.0
    } else if watkins {
        max(&q[s2..s2 + n_actions])
    } else {
        q[s2 + a2.index()]
    };
    let td = t.reward + gamma * boot - q[i];
    z[i] = match trace {
        Trace::Accumulating => z[i] + 1.0,
        Trace::Replacing => 1.0,
        _ => z[i] + (1.0 - alpha * z[i]),
    };
    let new: Vec<f64> = q
        .iter()
        .zip(z.iter())
        .map(|(q, z)| q + alpha * td * z)
        .collect();
    if new.iter().any(|v| !v.is_finite()) {
        return None;
    }
    q.copy_from_slice(&new);
    for z in z.iter_mut() {
        *z *= gamma * lambda;
        if *z <= cutoff || t.terminated {
            *z = 0.0;
        }
    }
    Some(())
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= 1e-12 * x.abs().max(1.0))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// SARSA(lambda) and Watkins's Q(lambda) with sparse traces equal the dense reference on a
    /// random trajectory of several episodes, for every trace, cut-off and scale of rewards
    /// (1, an offset of 1e4, 1e300); an overflow is refused by both at the same step.
    #[test]
    fn sparse_traces_equal_the_dense_reference(
        seed in 0u64..1000,
        watkins in any::<bool>(),
        trace in 0usize..3,
        lambda in prop_oneof![Just(0.0), Just(1.0), 0.0..1.0f64],
        gamma in prop_oneof![Just(1.0), 0.0..1.0f64],
        alpha in 0.01..1.0f64,
        cutoff in prop_oneof![Just(0.0), Just(1e-4), Just(0.05)],
        scale in prop_oneof![Just((1.0, 0.0)), Just((1.0, 1e4)), Just((1e300, 0.0))],
    ) {
        let (n_states, n_actions) = (6, 3);
        let trace = TRACES[trace];
        let mut rng = StdRng::seed_from_u64(seed);
        let mut q = QTable::new(n_states, n_actions, 0.0).unwrap();
        let (mut dense, mut z) = (q.values().to_vec(), vec![0.0; q.values().len()]);
        let b = SarsaLambda::builder().lambda(lambda).trace(trace).cutoff(cutoff);
        let (mut sarsa, mut q_lambda) = (b.build().unwrap(), {
            let b = WatkinsQLambda::builder().lambda(lambda).trace(trace).cutoff(cutoff);
            b.build().unwrap()
        });
        let mut s = rng.random_range(0..n_states);
        let mut a = rng.random_range(0..n_actions);
        for step in 0..120u64 {
            let s2 = rng.random_range(0..n_states);
            let a2 = ActionId::new(rng.random_range(0..n_actions));
            let end = rng.random_range(0..10) == 0;
            let r = scale.0 * rng.random_range(-1.0..1.0) + scale.1;
            let t = Transition::new(StateId::new(s), ActionId::new(a), r, StateId::new(s2), end);
            let params = (alpha, gamma, lambda, cutoff);
            let reference = dense_step(&mut dense, &mut z, n_actions, &t, a2, watkins, trace, params);
            let before = q.clone();
            let got = if watkins {
                q_lambda.update(&mut q, &t, Some(a2), alpha, gamma, step, &mut rng)
            } else {
                sarsa.update(&mut q, &t, Some(a2), alpha, gamma, step, &mut rng)
            };
            match (reference, got) {
                (Some(()), Ok(_)) => prop_assert!(close(q.values(), &dense), "step {step}"),
                (None, Err(Error::Overflow { .. })) => {
                    prop_assert_eq!(bits(&q), bits(&before));
                    break;
                }
                (r, g) => prop_assert!(false, "step {step}: reference {r:?}, sparse {g:?}"),
            }
            s = s2;
            a = a2.index();
        }
    }
}

#[test]
fn td_lambda_with_sparse_traces_equals_the_dense_reference() {
    let mut rng = StdRng::seed_from_u64(5);
    for trace in TRACES {
        let (n, alpha, gamma, lambda, cutoff) = (7, 0.3, 0.95, 0.8, 1e-3);
        let mut td = TdLambda::builder()
            .lambda(lambda)
            .trace(trace)
            .cutoff(cutoff)
            .build()
            .unwrap();
        let (mut v, mut dense, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        td.begin_episode();
        for _ in 0..300 {
            let (s, s2) = (rng.random_range(0..n), rng.random_range(0..n));
            let end = rng.random_range(0..8) == 0;
            let r = rng.random_range(-1.0..1.0);
            let next = (!end).then(|| StateId::new(s2));
            td.update(&mut v, StateId::new(s), r, next, alpha, gamma)
                .unwrap();
            // The dense reference: a state-value table with a trace per state.
            let delta = r + if end { 0.0 } else { gamma * dense[s2] } - dense[s];
            z[s] = match trace {
                Trace::Accumulating => z[s] + 1.0,
                Trace::Replacing => 1.0,
                _ => z[s] + (1.0 - alpha * z[s]),
            };
            for (v, z) in dense.iter_mut().zip(z.iter_mut()) {
                *v += alpha * delta * *z;
                *z *= gamma * lambda;
                if *z <= cutoff || end {
                    *z = 0.0;
                }
            }
            assert!(close(&v, &dense));
            assert_eq!(td.active(), z.iter().filter(|z| **z > 0.0).count());
        }
    }
}

#[test]
fn parameters_are_checked_at_construction() {
    let param = |e: Error| match e {
        Error::InvalidParameter(p) => p.name,
        e => panic!("{e}"),
    };
    for lambda in [-0.1, 1.5, f64::NAN] {
        assert_eq!(
            param(SarsaLambda::builder().lambda(lambda).build().unwrap_err()),
            "lambda"
        );
    }
    for cutoff in [-1e-3, 1.0, f64::NAN, f64::INFINITY] {
        let b = WatkinsQLambda::builder().lambda(0.5).cutoff(cutoff);
        assert_eq!(param(b.build().unwrap_err()), "cutoff");
    }
    for trace in [Trace::Accumulating, Trace::Replacing] {
        let b = TrueOnlineSarsaLambda::builder().lambda(0.5).trace(trace);
        assert_eq!(param(b.build().unwrap_err()), "trace");
        let b = TrueOnlineTdLambda::builder().lambda(0.5).trace(trace);
        assert_eq!(param(b.build().unwrap_err()), "trace");
    }
    assert!(matches!(
        TdLambda::builder().build(),
        Err(Error::MissingPart { part: "lambda" })
    ));
    let p = TrueOnlineTdLambda::builder().lambda(1.0).build().unwrap();
    assert_eq!(
        (p.params().trace(), p.params().cutoff()),
        (Trace::Dutch, DEFAULT_CUTOFF)
    );
}

#[test]
fn errors_leave_the_table_and_the_traces_unchanged() {
    let mut rng = StdRng::seed_from_u64(0);
    let mut q = QTable::new(3, 2, 0.0).unwrap();
    let mut rule = SarsaLambda::builder().lambda(0.9).build().unwrap();
    let (s0, s1, a0) = (StateId::new(0), StateId::new(1), ActionId::new(0));
    let t = Transition::new(s0, a0, 1.0, s1, false);
    rule.update(&mut q, &t, Some(a0), 0.5, 1.0, 0, &mut rng)
        .unwrap();
    let (saved_q, saved_rule) = (q.clone(), rule.clone());
    // A reward that overflows, a NaN reward, a state beyond the table, no next action.
    let huge = Transition::new(s1, a0, f64::MAX, s0, false);
    let huge_q = QTable::from_values(2, 0.0, vec![f64::MAX; 6]).unwrap();
    let mut q2 = huge_q.clone();
    assert!(matches!(
        rule.clone()
            .update(&mut q2, &huge, Some(a0), 1.0, 1.0, 1, &mut rng),
        Err(Error::Overflow { .. })
    ));
    assert_eq!(bits(&q2), bits(&huge_q));
    let bad = [
        Transition::new(s1, a0, f64::NAN, s0, false),
        Transition::new(s1, a0, 1.0, StateId::new(7), false),
    ];
    for t in &bad {
        assert!(
            rule.update(&mut q, t, Some(a0), 0.5, 1.0, 1, &mut rng)
                .is_err()
        );
    }
    let t = Transition::new(s1, a0, 1.0, s0, false);
    assert!(matches!(
        rule.update(&mut q, &t, None, 0.5, 1.0, 1, &mut rng),
        Err(Error::NotStarted)
    ));
    assert!(
        rule.update(&mut q, &t, Some(a0), 1.5, 1.0, 1, &mut rng)
            .is_err()
    );
    assert_eq!((bits(&q), &rule), (bits(&saved_q), &saved_rule));
    // The traces' table of another width is refused.
    let mut wide = QTable::new(3, 3, 0.0).unwrap();
    assert!(matches!(
        rule.update(&mut wide, &t, Some(a0), 0.5, 1.0, 1, &mut rng),
        Err(Error::ShapeMismatch(_))
    ));
    // Prediction: a value beyond, a non-finite value, an overflow.
    let mut td = TrueOnlineTdLambda::builder().lambda(0.5).build().unwrap();
    let mut v = vec![0.0, f64::NAN, f64::MAX];
    assert!(
        td.update(&mut v, StateId::new(3), 0.0, None, 0.5, 1.0)
            .is_err()
    );
    assert!(
        td.update(
            &mut v,
            StateId::new(0),
            0.0,
            Some(StateId::new(1)),
            0.5,
            1.0
        )
        .is_err()
    );
    assert!(matches!(
        td.update(
            &mut v,
            StateId::new(0),
            f64::MAX,
            Some(StateId::new(2)),
            1.0,
            1.0
        ),
        Err(Error::Overflow { .. })
    ));
    assert_eq!(v[0], 0.0);
}

#[test]
fn watkins_cuts_the_traces_after_an_exploratory_action() {
    let mut rng = StdRng::seed_from_u64(0);
    let mut q = QTable::new(3, 2, 0.0).unwrap();
    q.set(StateId::new(1), ActionId::new(1), 1.0).unwrap(); // action 1 greedy in state 1
    let mut rule = WatkinsQLambda::builder().lambda(0.9).build().unwrap();
    let (s0, s1, s2) = (StateId::new(0), StateId::new(1), StateId::new(2));
    let (a0, a1) = (ActionId::new(0), ActionId::new(1));
    rule.update(
        &mut q,
        &Transition::new(s0, a0, 0.0, s1, false),
        None,
        0.5,
        1.0,
        0,
        &mut rng,
    )
    .unwrap();
    assert_eq!(rule.active(), 1);
    // Greedy a1 in s1: the trace of (s0, a0) stays.
    let mut kept = rule.clone();
    let mut q_kept = q.clone();
    let t = Transition::new(s1, a1, 0.0, s2, false);
    kept.update(&mut q_kept, &t, None, 0.5, 1.0, 1, &mut rng)
        .unwrap();
    assert_eq!(kept.active(), 2);
    // Exploratory a0 in s1: only the new pair's trace.
    let t = Transition::new(s1, a0, 0.0, s2, false);
    rule.update(&mut q, &t, None, 0.5, 1.0, 1, &mut rng)
        .unwrap();
    assert_eq!(rule.active(), 1);
}

#[test]
fn traces_reset_at_an_episodes_start_and_stay_within_their_bound() {
    let mut env = GridWorld::new(10, 10)
        .unwrap()
        .with_goal(9, 9, 0.0)
        .unwrap();
    for (trace, z_max) in [(Trace::Replacing, 1.0), (Trace::Accumulating, 10.0)] {
        let (gamma, lambda) = (1.0, 0.9);
        let rule = SarsaLambda::builder()
            .lambda(lambda)
            .trace(trace)
            .build()
            .unwrap();
        let mut agent = Agent::builder()
            .fixed(Tabular::new(env.n_states()))
            .policy(EpsilonGreedy::new(Constant::new(0.3).unwrap()).unwrap())
            .update_rule(rule)
            .step_size(StepSize::global(Constant::new(0.1).unwrap()).unwrap())
            .gamma(gamma)
            .table(QTable::new(env.n_states(), env.n_actions(), 0.0).unwrap())
            .build()
            .unwrap();
        let mut rng = StdRng::seed_from_u64(4);
        // 1 + ln(c / z_max) / ln(gamma lambda): 88 and 110.
        let bound = 1.0 + (DEFAULT_CUTOFF / z_max).ln() / (gamma * lambda).ln();
        let mut most = 0;
        for _ in 0..20 {
            let mut a = agent
                .start(&env.reset(&mut rng).unwrap(), &mut rng)
                .unwrap();
            assert_eq!(agent.rule().active(), 0);
            for _ in 0..400 {
                let out = env.step(a, &mut rng).unwrap();
                let next = agent.step(
                    out.reward,
                    &out.observation,
                    out.terminated,
                    false,
                    &mut rng,
                );
                most = most.max(agent.rule().active());
                assert!((agent.rule().active() as f64) <= bound);
                match next.unwrap() {
                    Some(next) => a = next,
                    None => break,
                }
            }
        }
        assert!(most > 50, "the bound is approached: {most} of {bound}");
        // A truncated episode leaves traces; the next start empties them.
        let ep = run_episode(&mut env, &mut agent, 5, Rewards::Total, &mut rng).unwrap();
        assert_eq!(ep.steps, 5);
        assert!(agent.rule().active() > 0);
        agent
            .start(&env.reset(&mut rng).unwrap(), &mut rng)
            .unwrap();
        assert_eq!(agent.rule().active(), 0);
    }
}

#[cfg(feature = "serde")]
#[test]
fn the_saved_form_is_the_parameters_checked_on_load() {
    let rule = SarsaLambda::builder()
        .lambda(0.9)
        .trace(Trace::Replacing)
        .cutoff(1e-6)
        .build()
        .unwrap();
    let json = serde_json::to_string(&rule).unwrap();
    assert_eq!(
        json,
        r#"{"lambda":"0.9","trace":"replacing","cutoff":"1e-6"}"#
    );
    let back: SarsaLambda = serde_json::from_str(&json).unwrap();
    assert_eq!(back, rule);
    assert!(serde_json::from_str::<SarsaLambda>(&json.replace("0.9", "1.5")).is_err());
    assert!(serde_json::from_str::<WatkinsQLambda>(&json.replace("1e-6", "1.0")).is_err());
    assert!(serde_json::from_str::<TrueOnlineSarsaLambda>(&json).is_err()); // not dutch
    let dutch = json.replace("replacing", "dutch");
    assert!(serde_json::from_str::<TrueOnlineTdLambda>(&dutch).is_ok());
}

#[test]
fn the_learners_are_send_and_sync() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<SarsaLambda>();
    send_sync::<WatkinsQLambda>();
    send_sync::<TrueOnlineSarsaLambda>();
    send_sync::<TdLambda>();
    send_sync::<TrueOnlineTdLambda>();
    send_sync::<qlearn::traces::TracesBuilder<SarsaLambda>>();
}
