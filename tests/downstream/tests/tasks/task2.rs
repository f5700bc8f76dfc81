//! Task 2: a user-written environment (a 2-D point robot), a map as its quantizer, a
//! Q-learning agent trained over many episodes, and its greedy policy run without learning.

use somrl::prelude::*;

/// A point in the unit square moving 0.1 north, east, south or west; reward 1 and the end of
/// the episode near the goal (0.9, 0.9), -0.01 for every other step.
struct PointRobot([f32; 2]);

impl Environment for PointRobot {
    type Observation = [f32; 2]; // a map quantizes arrays as they are: no newtype, no Vec
    type Error = somrl::Error;
    fn n_actions(&self) -> usize {
        4
    }
    fn reset<R: Rng + ?Sized>(&mut self, rng: &mut R) -> somrl::Result<[f32; 2]> {
        self.0 = [rng.random_range(0.0..0.5), rng.random_range(0.0..0.5)];
        Ok(self.0)
    }
    fn step<R: Rng + ?Sized>(&mut self, a: ActionId, _: &mut R) -> somrl::Result<Step<[f32; 2]>> {
        somrl::traits::param::check("action", a.index() as f64, a.index() < 4, "0..4")?;
        // North, east, south, west.
        let [dx, dy] = [[0.0, 0.1], [0.1, 0.0], [0.0, -0.1], [-0.1, 0.0]][a.index()];
        self.0 = [self.0[0] + dx, self.0[1] + dy].map(|v| v.clamp(0.0, 1.0));
        let goal = (self.0[0] - 0.9).hypot(self.0[1] - 0.9) < 0.15;
        Ok(Step::new(self.0, if goal { 1.0 } else { -0.01 }, goal, false))
    }
}

#[test]
fn task2_own_environment_som_quantizer_q_learning() -> somrl::Result<()> {
    let mut rng = StdRng::seed_from_u64(3);
    let flat: Vec<f32> = (0..2000).map(|_| rng.random_range(0.0..1.0)).collect();
    let data = Dataset::new(&flat, 2)?;
    let g = Gaussian::minisom(1.5, 0.5, 2000)?;
    let mut som: Som<f32> = Som::new(Lattice::rectangular(6, 6)?, 2, g.into())?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, 2000)?;
    let mut agent = Agent::builder()
        .fixed(&som)
        .policy(EpsilonGreedy::new(Constant::new(0.1)?)?)
        .step_size(StepSize::global(Constant::new(0.5)?)?)
        .gamma(0.95)
        .table(QTable::builder().n_actions(4).build()?) // grows to the map's 36 states
        .build()?;
    let mut env = PointRobot([0.0; 2]);
    let trainer = Trainer::builder().episodes(300).max_steps(200).build()?;
    trainer.train(&mut env, &mut agent, &mut (), &mut rng)?;
    // The greedy policy, without learning, from 20 random starts.
    let greedy = Trainer::builder().episodes(20).max_steps(100).build()?;
    let runs = greedy.evaluate(&mut env, &agent, &Greedy, &mut rng)?;
    assert!(runs.terminated() >= 18, "{} of 20", runs.terminated());
    Ok(())
}
