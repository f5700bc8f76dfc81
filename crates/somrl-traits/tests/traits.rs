//! A toy environment, quantizer, table and policy used through the traits, as a user would.

use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::param::NonFinite;
use somrl_traits::{
    ActionId, ActionValues, AdaptiveQuantizer, Environment, Error, Policy, Quantizer, Rng, StateId,
    Step, Transition,
};

/// A ring of `n` cells; action 0 steps back, 1 forward; reaching cell 0 again ends the episode.
struct Ring {
    n: usize,
    pos: usize,
    steps: usize,
    limit: usize,
}

#[derive(Debug, PartialEq)]
struct BadAction(usize);
impl std::fmt::Display for BadAction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "action {} is out of range 0..2", self.0)
    }
}
impl std::error::Error for BadAction {}

impl Environment for Ring {
    type Observation = f64;
    type Error = BadAction;
    fn n_actions(&self) -> usize {
        2
    }
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<f64, BadAction> {
        self.pos = 1 + (rng.next_u64() as usize) % (self.n - 1);
        self.steps = 0;
        Ok(self.pos as f64)
    }
    fn step<R: Rng + ?Sized>(&mut self, a: ActionId, _rng: &mut R) -> Result<Step<f64>, BadAction> {
        self.pos = match a.index() {
            0 => (self.pos + self.n - 1) % self.n,
            1 => (self.pos + 1) % self.n,
            i => return Err(BadAction(i)),
        };
        self.steps += 1;
        let terminated = self.pos == 0;
        Ok(Step::new(
            self.pos as f64,
            if terminated { 1.0 } else { -0.1 },
            terminated,
            !terminated && self.steps >= self.limit,
        ))
    }
}

/// Cells to states, one per cell; adapting counts how often each state was seen.
struct CellQuantizer {
    n: usize,
    seen: Vec<u64>,
}

#[derive(Debug)]
struct BadCell;
impl std::fmt::Display for BadCell {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "bad cell")
    }
}
impl std::error::Error for BadCell {}

impl Quantizer<f64> for CellQuantizer {
    type Error = BadCell;
    fn n_states(&self) -> usize {
        self.n
    }
    fn quantize(&self, x: &f64) -> Result<StateId, BadCell> {
        if x.is_finite() && *x >= 0.0 && (*x as usize) < self.n {
            Ok(StateId::new(*x as usize))
        } else {
            Err(BadCell)
        }
    }
}
impl AdaptiveQuantizer<f64> for CellQuantizer {
    fn adapt(&mut self, x: &f64, _step: u64) -> Result<StateId, BadCell> {
        let s = self.quantize(x)?;
        self.seen[s.index()] += 1;
        Ok(s)
    }
}

struct Table {
    q: Vec<[f64; 2]>,
}
#[derive(Debug)]
struct NoSuchState;
impl std::fmt::Display for NoSuchState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "no such state")
    }
}
impl std::error::Error for NoSuchState {}
impl ActionValues for Table {
    type Error = NoSuchState;
    fn n_actions(&self) -> usize {
        2
    }
    fn value(&self, s: &StateId, a: ActionId) -> Result<f64, NoSuchState> {
        self.q
            .get(s.index())
            .and_then(|r| r.get(a.index()))
            .copied()
            .ok_or(NoSuchState)
    }
}

struct EpsilonGreedy(f64);
impl Policy for EpsilonGreedy {
    type Error = Error;
    fn choose<R: Rng + ?Sized>(&self, v: &[f64], _t: u64, rng: &mut R) -> Result<ActionId, Error> {
        if v.is_empty() {
            return Err(Error::NoActions);
        }
        if (rng.next_u64() as f64 / u64::MAX as f64) < self.0 {
            return Ok(ActionId::new(rng.next_u64() as usize % v.len()));
        }
        let mut best = 0;
        for (i, x) in v.iter().enumerate() {
            if !x.is_finite() {
                return Err(NonFinite::at("action value", i, *x).into());
            }
            if *x > v[best] {
                best = i;
            }
        }
        Ok(ActionId::new(best))
    }
}

/// One tabular Q-learning run through the traits only; returns the table.
fn learn(seed: u64) -> Vec<[f64; 2]> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut env = Ring {
        n: 6,
        pos: 0,
        steps: 0,
        limit: 30,
    };
    let mut quant = CellQuantizer {
        n: 6,
        seen: vec![0; 6],
    };
    let mut table = Table {
        q: vec![[0.0; 2]; quant.n_states()],
    };
    let policy = EpsilonGreedy(0.2);
    let mut step = 0;
    for _ in 0..200 {
        let mut s = quant.adapt(&env.reset(&mut rng).unwrap(), step).unwrap();
        loop {
            let mut row = [0.0; 2];
            table.values_into(&s, &mut row).unwrap();
            let a = policy.choose(&row, step, &mut rng).unwrap();
            let out = env.step(a, &mut rng).unwrap();
            let s2 = quant.adapt(&out.observation, step).unwrap();
            let t = Transition::new(s, a, out.reward, s2, out.terminated);
            let target = if t.terminated {
                t.reward
            } else {
                t.reward + 0.9 * table.q[s2.index()].iter().cloned().fold(f64::MIN, f64::max)
            };
            let q = &mut table.q[t.state.index()][t.action.index()];
            *q += 0.5 * (target - *q);
            step += 1;
            s = s2;
            if out.done() {
                break;
            }
        }
    }
    assert!(quant.seen.iter().sum::<u64>() > 200);
    table.q
}

#[test]
fn a_toy_learner_through_the_traits_learns_the_short_way_round() {
    let q = learn(7);
    let table = Table { q };
    // From cell 1 the goal (cell 0) is one step back; from cell 5 one step forward.
    assert_eq!(table.greedy(&StateId::new(1)).unwrap(), ActionId::new(0));
    assert_eq!(table.greedy(&StateId::new(5)).unwrap(), ActionId::new(1));
}

#[test]
fn a_seeded_run_is_bit_identical() {
    let a = learn(42);
    let b = learn(42);
    let bits = |q: &Vec<[f64; 2]>| q.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn environment_errors_and_truncation() {
    let mut rng = StdRng::seed_from_u64(0);
    let mut env = Ring {
        n: 1000,
        pos: 0,
        steps: 0,
        limit: 3,
    };
    env.reset(&mut rng).unwrap();
    assert_eq!(env.step(ActionId::new(2), &mut rng), Err(BadAction(2)));
    let mut last = None;
    for _ in 0..3 {
        last = Some(env.step(ActionId::new(1), &mut rng).unwrap());
    }
    let last = last.unwrap();
    assert!(last.truncated && !last.terminated && last.done());
}

#[test]
fn quantizer_through_references_and_errors() {
    let mut q = CellQuantizer {
        n: 3,
        seen: vec![0; 3],
    };
    fn n_of<Q: Quantizer<f64>>(q: Q) -> usize {
        q.n_states()
    }
    assert_eq!(n_of(&q), 3);
    fn adapt_once<Q: AdaptiveQuantizer<f64>>(mut q: Q) -> StateId {
        q.adapt(&2.0, 0).unwrap()
    }
    assert_eq!(adapt_once(&mut q), StateId::new(2));
    assert_eq!(q.seen, vec![0, 0, 1]);
    assert!(q.quantize(&f64::NAN).is_err());
    assert!(q.quantize(&3.0).is_err());
}

#[test]
fn greedy_ties_go_to_the_lowest_index_and_errors_pass_through() {
    let t = Table {
        q: vec![[1.0, 1.0], [0.0, 2.0]],
    };
    assert_eq!(t.greedy(&StateId::new(0)).unwrap(), ActionId::new(0));
    assert_eq!(t.greedy(&StateId::new(1)).unwrap(), ActionId::new(1));
    assert!(t.greedy(&StateId::new(2)).is_err());
}

#[test]
fn policy_errors_are_typed() {
    let mut rng = StdRng::seed_from_u64(3);
    let p = EpsilonGreedy(0.0);
    assert_eq!(p.choose(&[], 0, &mut rng), Err(Error::NoActions));
    assert!(matches!(
        p.choose(&[0.0, f64::NAN], 0, &mut rng),
        Err(Error::NonFinite(e)) if e.index == Some(1) && e.value.is_nan()
    ));
    let msg = Error::NoActions.to_string();
    assert!(msg.contains("zero actions"));
}

#[test]
fn newtypes_convert_and_order() {
    let a = StateId::new(3);
    assert_eq!(a.index(), 3);
    assert_eq!(usize::from(a), 3);
    assert!(StateId::new(2) < a);
    assert_eq!(ActionId::from(5).to_string(), "5");
    assert_eq!(StateId::default().index(), 0);
}
