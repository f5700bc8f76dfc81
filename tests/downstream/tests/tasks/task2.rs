//! Task 2: a user-written environment (a 2-D point robot), a map as its quantizer through
//! `map_input_ref`, a Q-learning agent.

use somrl::prelude::*;

/// A point in the unit square moving 0.1 north, east, south or west; reward 1 and the end of
/// the episode near the goal (0.9, 0.9), -0.01 for every other step.
struct PointRobot {
    pos: [f32; 2],
}

/// The robot's one error: an action it does not have.
#[derive(Debug)]
struct NoSuchAction(usize);

impl std::fmt::Display for NoSuchAction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "action {} is out of range: expected 0..4", self.0)
    }
}

impl std::error::Error for NoSuchAction {}

impl Environment for PointRobot {
    type Observation = [f32; 2];
    type Error = NoSuchAction;
    fn n_actions(&self) -> usize {
        4
    }
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<[f32; 2], NoSuchAction> {
        self.pos = [rng.random_range(0.0..0.5), rng.random_range(0.0..0.5)];
        Ok(self.pos)
    }
    fn step<R: Rng + ?Sized>(
        &mut self,
        a: ActionId,
        _: &mut R,
    ) -> Result<Step<[f32; 2]>, NoSuchAction> {
        let [dx, dy] = [[0.0, 0.1], [0.1, 0.0], [0.0, -0.1], [-0.1, 0.0]]
            .get(a.index())
            .ok_or(NoSuchAction(a.index()))?;
        self.pos = [
            (self.pos[0] + dx).clamp(0.0, 1.0),
            (self.pos[1] + dy).clamp(0.0, 1.0),
        ];
        let goal = (self.pos[0] - 0.9).hypot(self.pos[1] - 0.9) < 0.15;
        Ok(Step {
            observation: self.pos,
            reward: if goal { 1.0 } else { -0.01 },
            terminated: goal,
            truncated: false,
        })
    }
}

#[test]
fn task2_own_environment_som_quantizer_q_learning() -> somrl::Result<()> {
    let mut rng = StdRng::seed_from_u64(3);
    let flat: Vec<f32> = (0..2000).map(|_| rng.random_range(0.0..1.0)).collect();
    let data = Dataset::new(&flat, 2)?;
    let mut som = Som::<f32>::new(
        Lattice::rectangular(6, 6)?,
        2,
        Gaussian::minisom(0.5, 1.5, 2000)?.into(),
    )?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, 2000)?;

    // No newtype: the map quantizes the robot's observation through map_input_ref.
    let states = (&som).map_input_ref(|p: &[f32; 2]| &p[..]);
    let mut agent = Agent::new(
        Fixed(&states),
        EpsilonGreedy::new(Constant::new(0.1)?),
        QLearning::default(),
        StepSize::Global(Constant::new(0.5)?),
        0.95,
        QTable::new(states.n_states(), 4, 0.0)?,
    )?;
    let mut env = PointRobot { pos: [0.0; 2] };
    for _ in 0..300 {
        somrl::qlearn::run_episode(&mut env, &mut agent, 200, false, &mut rng)?;
    }

    // The greedy policy, without learning, from 20 random starts.
    let mut reached = 0;
    for _ in 0..20 {
        // The robot's own error type has no `From` into somrl::Error: `Error::other` boxes it.
        let mut obs = env.reset(&mut rng).map_err(somrl::Error::other)?;
        for _ in 0..100 {
            let a = agent.table().greedy(&states.quantize(&obs)?)?;
            let step = env.step(a, &mut rng).map_err(somrl::Error::other)?;
            obs = step.observation;
            if step.terminated {
                reached += 1;
                break;
            }
        }
    }
    assert!(
        reached >= 18,
        "the greedy policy reached the goal from {reached} of 20 starts"
    );
    Ok(())
}
