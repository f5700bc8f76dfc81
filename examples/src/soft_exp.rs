//! Values shared between neighbouring units: Q-learning on a SOM's hard states (the winner)
//! against a soft encoding of the same map (`som_core::SoftSom` with `qlearn::SoftAgent`), on a
//! small continuous world, over seeds.

use crate::stats::{Summary, Welch, welch};
use qlearn::{Agent, EpsilonGreedy, QTable, Rewards, SoftAgent, StepSize};
use rand::rngs::StdRng;
use rand::{Rng, RngExt, SeedableRng};
use serde::Serialize;
use som_core::{Dataset, Gaussian, Membership, SoftSom, Som};
use somrl_traits::{ActionId, Constant, Environment, Step};

/// A point robot in the unit square: four actions move it 0.07 along +x, -x, +y, -y (with
/// uniform noise of +-0.02 on each axis, walls clamp), -1 per step, the episode ends in the
/// disc of radius 0.12 around (0.85, 0.85) or after 300 steps. Starts near (0.1, 0.1).
#[derive(Debug, Clone, Default)]
pub struct Plane {
    pos: [f64; 2],
    t: u64,
}

/// Most steps of an episode.
pub const LIMIT: u64 = 300;
const GOAL: [f64; 2] = [0.85, 0.85];

impl Environment for Plane {
    type Observation = [f64; 2];
    type Error = std::convert::Infallible;
    fn n_actions(&self) -> usize {
        4
    }
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<[f64; 2], Self::Error> {
        self.pos = [
            0.1 + rng.random_range(-0.05..0.05),
            0.1 + rng.random_range(-0.05..0.05),
        ];
        self.t = 0;
        Ok(self.pos)
    }
    fn step<R: Rng + ?Sized>(
        &mut self,
        action: ActionId,
        rng: &mut R,
    ) -> Result<Step<[f64; 2]>, Self::Error> {
        let (axis, sign) = (action.index() / 2, [1.0, -1.0][action.index() % 2]);
        for (k, p) in self.pos.iter_mut().enumerate() {
            let drive = if k == axis { 0.07 * sign } else { 0.0 };
            *p = (*p + drive + rng.random_range(-0.02..0.02)).clamp(0.0, 1.0);
        }
        self.t += 1;
        let d2 = (self.pos[0] - GOAL[0]).powi(2) + (self.pos[1] - GOAL[1]).powi(2);
        let terminated = d2 <= 0.12 * 0.12;
        Ok(Step::new(
            self.pos,
            -1.0,
            terminated,
            !terminated && self.t >= LIMIT,
        ))
    }
}

/// How the map's answer reaches the learner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Encoding {
    /// The winner only: tabular Q-learning on the best-matching unit.
    Hard,
    /// A Gaussian of the lattice distance around the winner, sigma in grid spacings.
    LatticeGaussian(f64),
    /// Inverse distances d^-power over the k nearest units.
    InverseDistance(f64, usize),
}

impl Encoding {
    /// The arms compared.
    pub const ALL: [Encoding; 4] = [
        Encoding::Hard,
        Encoding::LatticeGaussian(0.5),
        Encoding::LatticeGaussian(1.0),
        Encoding::InverseDistance(2.0, 4),
    ];

    /// A name for tables.
    pub fn name(self) -> String {
        match self {
            Encoding::Hard => "hard (winner)".into(),
            Encoding::LatticeGaussian(s) => format!("lattice Gaussian sigma {s}"),
            Encoding::InverseDistance(p, k) => format!("inverse distance^{p}, k {k}"),
        }
    }
}

/// An 8 x 8 map trained on 2,000 uniform points of the square (MiniSom's schedule, PCA start).
pub fn train_map(rng: &mut StdRng) -> Result<Som<f64>, som_core::Error> {
    let flat: Vec<f64> = (0..4000).map(|_| rng.random_range(0.0..1.0)).collect();
    let data = Dataset::new(&flat, 2)?;
    let steps = 10_000;
    let mut som = Som::<f64>::builder()
        .rows(8)
        .cols(8)
        .dim(2)
        .neighborhood(Gaussian::minisom(2.0, 0.5, steps)?)
        .init_pca(&data)
        .build()?;
    som.train_ordered(&data, steps)?;
    Ok(som)
}

/// Steps of each of `episodes` learning episodes of one seed (epsilon 0.1, alpha 0.3,
/// gamma 0.95, Q starting at 0).
pub fn run(
    encoding: Encoding,
    episodes: usize,
    seed: u64,
) -> Result<Vec<f64>, Box<dyn std::error::Error>> {
    let mut rng = StdRng::seed_from_u64(seed);
    let som = train_map(&mut rng)?;
    let policy = EpsilonGreedy::new(Constant::new(0.1)?)?;
    let alpha = StepSize::global(Constant::new(0.3)?)?;
    let table = QTable::builder()
        .n_states(som.n_units())
        .n_actions(4)
        .build()?;
    let mut env = Plane::default();
    let mut steps = Vec::with_capacity(episodes);
    match encoding {
        Encoding::Hard => {
            let mut agent = Agent::builder()
                .fixed(som)
                .policy(policy)
                .step_size(alpha)
                .gamma(0.95)
                .table(table)
                .build()?;
            for _ in 0..episodes {
                let ep =
                    qlearn::run_episode(&mut env, &mut agent, LIMIT, Rewards::Total, &mut rng)?;
                steps.push(ep.steps as f64);
            }
        }
        Encoding::LatticeGaussian(_) | Encoding::InverseDistance(..) => {
            let rule = match encoding {
                Encoding::LatticeGaussian(sigma) => Membership::lattice_gaussian(sigma)?,
                Encoding::InverseDistance(p, k) => Membership::inverse_distance(p, k)?,
                Encoding::Hard => unreachable!("matched above"),
            };
            let mut agent = SoftAgent::builder()
                .quantizer(SoftSom::new(som, rule)?)
                .policy(policy)
                .step_size(alpha)
                .gamma(0.95)
                .table(table)
                .build()?;
            for _ in 0..episodes {
                let ep = agent.run_episode(&mut env, LIMIT, Rewards::Total, &mut rng)?;
                steps.push(ep.steps as f64);
            }
        }
    }
    Ok(steps)
}

/// One arm over the seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Arm {
    /// The encoding.
    pub encoding: Encoding,
    /// Mean steps per episode over the first third of the episodes, one value per seed.
    pub early: Summary,
    /// The same over the last third.
    pub late: Summary,
    /// Total steps of all the episodes (how long learning took), per seed.
    pub total: Summary,
    /// Welch's test of `early` against the hard encoding's (none for the hard arm).
    pub early_vs_hard: Option<Welch>,
    /// The mean over seeds of each episode's steps: the learning curve.
    pub curve: Vec<f64>,
}

/// The whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Study {
    /// Seeds run (1..=seeds offset by the --seed).
    pub seeds: Vec<u64>,
    /// Episodes per seed.
    pub episodes: usize,
    /// One per encoding, hard first.
    pub arms: Vec<Arm>,
}

/// Every arm over seeds `seed..seed + n` (10 seeds and 150 episodes, 3 and 45 with `quick`).
pub fn study(
    quick: bool,
    seed: u64,
    mut tick: impl FnMut(),
) -> Result<Study, Box<dyn std::error::Error>> {
    let (n, episodes) = if quick { (3, 45) } else { (10, 150) };
    let seeds: Vec<u64> = (seed..seed + n).collect();
    let third = episodes / 3;
    let mut arms: Vec<Arm> = Vec::new();
    let mut hard_early: Vec<f64> = Vec::new();
    for encoding in Encoding::ALL {
        let mut runs = Vec::new();
        for &s in &seeds {
            runs.push(run(encoding, episodes, s)?);
            tick();
        }
        let mean = |r: &[f64]| r.iter().sum::<f64>() / r.len() as f64;
        let early: Vec<f64> = runs.iter().map(|r| mean(&r[..third])).collect();
        let late: Vec<f64> = runs.iter().map(|r| mean(&r[episodes - third..])).collect();
        let total: Vec<f64> = runs.iter().map(|r| r.iter().sum()).collect();
        let curve = (0..episodes)
            .map(|e| runs.iter().map(|r| r[e]).sum::<f64>() / runs.len() as f64)
            .collect();
        let early_vs_hard = if encoding == Encoding::Hard {
            hard_early = early.clone();
            None
        } else {
            welch(&early, &hard_early)
        };
        arms.push(Arm {
            encoding,
            early: Summary::of(&early),
            late: Summary::of(&late),
            total: Summary::of(&total),
            early_vs_hard,
            curve,
        });
    }
    Ok(Study {
        seeds,
        episodes,
        arms,
    })
}

/// The study as a text table.
pub fn table(s: &Study) -> String {
    let third = s.episodes / 3;
    let mut out = format!(
        "{:<30} {:>26} {:>26} {:>30} {:>10}\n",
        "encoding",
        format!("steps/episode, 1-{third}"),
        format!("steps/episode, last {third}"),
        format!("total steps, {} episodes", s.episodes),
        "p (early)"
    );
    for a in &s.arms {
        let p = a
            .early_vs_hard
            .map_or("-".into(), |w| format!("{:.2e}", w.p));
        out += &format!(
            "{:<30} {:>26} {:>26} {:>30} {:>10}\n",
            a.encoding.name(),
            a.early.mean_ci(1),
            a.late.mean_ci(1),
            a.total.mean_ci(0),
            p
        );
    }
    out
}
