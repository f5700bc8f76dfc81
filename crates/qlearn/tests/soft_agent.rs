//! The soft agent: tabular Q-learning exactly on one-hot memberships, the update shared by
//! membership otherwise, and typed errors for bad parts and bad memberships.

use qlearn::{
    Agent, EpsilonGreedy, Error, GridWorld, QTable, Rewards, SoftAgent, StepSize, Tabular,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{Constant, Environment, Quantizer, SoftQuantizer, StateId};

/// A tabular quantizer whose memberships are one-hot.
struct OneHot(Tabular);

impl Quantizer<StateId> for OneHot {
    type Error = <Tabular as Quantizer<StateId>>::Error;
    fn n_states(&self) -> usize {
        self.0.n_states()
    }
    fn quantize(&self, x: &StateId) -> Result<StateId, Self::Error> {
        self.0.quantize(x)
    }
}

impl SoftQuantizer<StateId> for OneHot {
    fn memberships(&self, x: &StateId, out: &mut [f64]) -> Result<StateId, Self::Error> {
        let s = self.0.quantize(x)?;
        out.fill(0.0);
        out[s.index()] = 1.0;
        Ok(s)
    }
}

/// Memberships of the user's own that break the contract.
#[derive(Debug)]
struct Broken(Vec<f64>);

impl Quantizer<StateId> for Broken {
    type Error = std::convert::Infallible;
    fn n_states(&self) -> usize {
        self.0.len()
    }
    fn quantize(&self, _: &StateId) -> Result<StateId, Self::Error> {
        Ok(StateId::new(0))
    }
}

impl SoftQuantizer<StateId> for Broken {
    fn memberships(&self, _: &StateId, out: &mut [f64]) -> Result<StateId, Self::Error> {
        out.copy_from_slice(&self.0);
        Ok(StateId::new(0))
    }
}

fn table(n_states: usize, n_actions: usize) -> QTable {
    QTable::builder()
        .n_states(n_states)
        .n_actions(n_actions)
        .build()
        .unwrap()
}

#[test]
fn one_hot_memberships_are_tabular_q_learning_bit_for_bit() {
    let mut env = GridWorld::new(5, 4).unwrap().with_goal(4, 3, 0.0).unwrap();
    let (n, k) = (env.n_states(), env.n_actions());
    let policy = || EpsilonGreedy::new(Constant::new(0.2).unwrap()).unwrap();
    let alpha = || StepSize::global(Constant::new(0.3).unwrap()).unwrap();
    let mut hard = Agent::builder()
        .fixed(Tabular::new(n))
        .policy(policy())
        .step_size(alpha())
        .gamma(0.9)
        .table(table(n, k))
        .build()
        .unwrap();
    let mut soft = SoftAgent::builder()
        .quantizer(OneHot(Tabular::new(n)))
        .policy(policy())
        .step_size(alpha())
        .gamma(0.9)
        .table(table(n, k))
        .build()
        .unwrap();
    let (mut r1, mut r2) = (StdRng::seed_from_u64(3), StdRng::seed_from_u64(3));
    for _ in 0..60 {
        let a = qlearn::run_episode(&mut env, &mut hard, 50, Rewards::EveryStep, &mut r1).unwrap();
        let b = soft
            .run_episode(&mut env, 50, Rewards::EveryStep, &mut r2)
            .unwrap();
        assert_eq!(a, b);
    }
    assert_eq!(hard.steps(), soft.steps());
    let (h, s) = (hard.table().values(), soft.table().values());
    assert!(h.iter().zip(s).all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(h.iter().any(|&v| v != 0.0));
}

#[test]
fn an_update_is_shared_by_membership() {
    let q = Broken(vec![0.25, 0.75, 0.0]);
    let mut agent = SoftAgent::builder()
        .quantizer(q)
        .policy(qlearn::Greedy)
        .step_size(StepSize::global(Constant::new(0.5).unwrap()).unwrap())
        .gamma(0.0)
        .table(table(0, 1))
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let a = agent.start(&StateId::new(0), &mut rng).unwrap();
    assert_eq!(
        agent
            .step(2.0, &StateId::new(0), true, false, &mut rng)
            .unwrap(),
        None
    );
    // delta = 2 - 0; q(s) += 0.5 mu_s 2.
    assert_eq!(agent.table().values(), &[0.25, 0.75, 0.0]);
    assert!(matches!(
        agent.step(1.0, &StateId::new(0), false, false, &mut rng),
        Err(Error::NotStarted)
    ));
    let _ = a;
}

#[test]
fn bad_memberships_and_parts_are_typed_errors() {
    let mut rng = StdRng::seed_from_u64(0);
    for (mu, name) in [
        (vec![f64::NAN, 1.0], "memberships"),
        (vec![-0.5, 1.5], "memberships"),
        (vec![0.5, 0.4], "memberships"),
    ] {
        let mut agent = SoftAgent::builder()
            .quantizer(Broken(mu))
            .policy(qlearn::Greedy)
            .step_size(StepSize::global(Constant::new(0.5).unwrap()).unwrap())
            .gamma(0.5)
            .table(table(2, 2))
            .build()
            .unwrap();
        let e = agent.start(&StateId::new(0), &mut rng).unwrap_err();
        let named = match &e {
            Error::NonFinite(p) => p.what == name,
            Error::InvalidParameter(p) => p.name == name,
            _ => false,
        };
        assert!(named, "{e}");
    }
    let e = SoftAgent::builder()
        .quantizer(Broken(vec![1.0]))
        .policy(qlearn::Greedy)
        .step_size(StepSize::visit_count(1.0).unwrap())
        .gamma(0.5)
        .table(table(1, 2))
        .build()
        .unwrap_err();
    assert!(matches!(e, Error::InvalidParameter(p) if p.name == "step_size"));
    let e = SoftAgent::builder()
        .quantizer(Broken(vec![1.0]))
        .policy(qlearn::Greedy)
        .step_size(StepSize::global(Constant::new(0.5).unwrap()).unwrap())
        .gamma(1.5)
        .table(table(1, 2))
        .build()
        .unwrap_err();
    assert!(matches!(e, Error::InvalidParameter(p) if p.name == "gamma"));
    // Rewards that overflow leave the table as it was.
    let mut agent = SoftAgent::builder()
        .quantizer(Broken(vec![0.5, 0.5]))
        .policy(qlearn::Greedy)
        .step_size(StepSize::global(Constant::new(1.0).unwrap()).unwrap())
        .gamma(1.0)
        .table(
            QTable::builder()
                .n_states(2)
                .n_actions(1)
                .initial_value(f64::MAX)
                .build()
                .unwrap(),
        )
        .build()
        .unwrap();
    agent.start(&StateId::new(0), &mut rng).unwrap();
    let before = agent.table().clone();
    let e = agent
        .step(f64::MAX, &StateId::new(0), false, false, &mut rng)
        .unwrap_err();
    assert!(matches!(e, Error::Overflow { .. }), "{e}");
    assert_eq!(agent.table(), &before);
}

/// Memberships [1, 0] for an observation of 0, and (0.5 + 4e-10) each (a sum 8e-10 above 1,
/// within the tolerance) otherwise.
struct Edge;

impl Quantizer<f64> for Edge {
    type Error = std::convert::Infallible;
    fn n_states(&self) -> usize {
        2
    }
    fn quantize(&self, x: &f64) -> Result<StateId, Self::Error> {
        Ok(StateId::new(usize::from(*x != 0.0)))
    }
}

impl SoftQuantizer<f64> for Edge {
    fn memberships(&self, x: &f64, out: &mut [f64]) -> Result<StateId, Self::Error> {
        if *x == 0.0 {
            out.copy_from_slice(&[1.0, 0.0]);
        } else {
            out.fill(0.5 + 4e-10);
        }
        self.quantize(x)
    }
}

#[test]
fn a_policy_error_after_the_update_keeps_the_update_as_documented() {
    // Every q at M: x = 1 blends to M (1 + 8e-10) < f64::MAX, so the target (gamma 0: the
    // reward, f64::MAX) is finite and q(0, 0) rises to f64::MAX; the next action's values at
    // x = 1 then blend beyond f64::MAX and Greedy refuses them.
    let m = f64::MAX * (1.0 - 1e-9);
    let mut agent = SoftAgent::builder()
        .quantizer(Edge)
        .policy(qlearn::Greedy)
        .step_size(StepSize::global(Constant::new(1.0).unwrap()).unwrap())
        .gamma(0.0)
        .table(
            QTable::builder()
                .n_actions(1)
                .initial_value(m)
                .build()
                .unwrap(),
        )
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let a = agent.start(&0.0, &mut rng).unwrap();
    let err = agent
        .step(f64::MAX, &1.0, false, false, &mut rng)
        .unwrap_err();
    assert!(matches!(err, Error::NonFinite(_)), "{err}");
    assert_eq!(agent.table().get(StateId::new(0), a).unwrap(), f64::MAX);
    assert_eq!(agent.table().get(StateId::new(1), a).unwrap(), m);
    assert_eq!(agent.steps(), 0);
    // A terminal step from the same place bootstraps nothing and succeeds.
    assert_eq!(agent.step(0.0, &1.0, true, false, &mut rng).unwrap(), None);
}
