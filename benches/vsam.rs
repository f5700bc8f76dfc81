//! vsam: value iteration on a model of the VSAM experiment's size, recording 600 random steps
//! from the VSAM world through a SOM, and a Dyna-Q step (a real step of a Q-learning agent and
//! 10 planning updates) on Sutton and Barto's Dyna maze.
//!
//! `cargo bench -p somrl-benches --bench vsam`

use criterion::{Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use robot_model::{VsamConfig, VsamWorld};
use som_core::{Gaussian, Lattice, Som};
use std::hint::black_box;
use vsam::{StateActionMap, Unvisited, ValueIteration, record_random};

/// The SOM as a quantizer of the VSAM observation's image features.
struct Features(Som<f32>);

impl somrl_traits::Quantizer<robot_model::VsamObservation> for Features {
    type Error = som_core::Error;
    fn n_states(&self) -> usize {
        self.0.n_units()
    }
    fn quantize(
        &self,
        x: &robot_model::VsamObservation,
    ) -> Result<somrl_traits::StateId, som_core::Error> {
        self.0
            .best_matching_unit(&x.features)
            .map(somrl_traits::StateId::new)
    }
}

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("vsam");
    let model = somrl_benches::random_model(70, 6, 3, 7);
    let planner = ValueIteration::builder()
        .gamma(0.9)
        .tolerance(1e-9)
        .max_sweeps(100_000)
        .unvisited(Unvisited::Ignore)
        .build()
        .unwrap();
    g.bench_function("value_iteration_70x6x3_gamma0.9_tol1e-9", |b| {
        b.iter(|| black_box(planner.run(&model).unwrap()))
    });
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let mut som = Som::<f32>::new(
        Lattice::rectangular(10, 10).unwrap(),
        108,
        Gaussian::minisom(2.0, 0.5, 200).unwrap().into(),
    )
    .unwrap();
    let flat = somrl_benches::som_data(201, 108, 5);
    som.init_random_samples(&som_core::Dataset::new(&flat, 108).unwrap(), &mut rng)
        .unwrap();
    let quantizer = Features(som);
    g.sample_size(20);
    g.bench_function("record_600_random_steps_vsam_world", |b| {
        let mut world = VsamWorld::new(VsamConfig::paper().unwrap()).unwrap();
        b.iter(|| {
            let mut map = StateActionMap::new(100, 6).unwrap();
            black_box(record_random(&mut world, &quantizer, &mut map, 600, &mut rng).unwrap())
        })
    });
    g.finish();
    dyna_q_step(c);
}

/// One real step of a Q-learning agent in the Dyna maze with vsam's `DynaQPlanner` making 10
/// planning updates after it, through `Agent::step_planned` (the step `Trainer::train_planned`
/// makes), after 20 episodes of learning, so that the model holds the maze (the cost of an
/// update does not depend on the model's size, the draw of a state and an action does not
/// either). An episode's end costs a reset and a start, in the iteration that reaches the goal.
fn dyna_q_step(c: &mut Criterion) {
    use qlearn::{Agent, EpsilonGreedyRandomTies, GridWorld, QTable, StepSize, Tabular, Trainer};
    use somrl_traits::{Constant, Environment};
    let mut env = GridWorld::dyna_maze();
    let mut agent = Agent::builder()
        .fixed(Tabular::new(54))
        .policy(EpsilonGreedyRandomTies::new(Constant::new(0.1).unwrap()).unwrap())
        .step_size(StepSize::global(Constant::new(0.1).unwrap()).unwrap())
        .gamma(0.95)
        .table(QTable::builder().n_states(54).n_actions(4).build().unwrap())
        .build()
        .unwrap();
    let mut planner = vsam::DynaQPlanner::builder(54, 4)
        .alpha(0.1)
        .gamma(0.95)
        .planning(10)
        .build()
        .unwrap();
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    Trainer::builder()
        .episodes(20)
        .max_steps(100_000)
        .build()
        .unwrap()
        .train_planned(&mut env, &mut agent, &mut planner, &mut (), &mut rng)
        .unwrap();
    let mut a = agent
        .start(&env.reset(&mut rng).unwrap(), &mut rng)
        .unwrap();
    c.bench_function("vsam/dyna_q_step_planning10_dyna_maze", |b| {
        b.iter(|| {
            let out = env.step(a, &mut rng).unwrap();
            let next = agent
                .step_planned(
                    out.reward,
                    &out.observation,
                    out.terminated,
                    out.truncated,
                    &mut planner,
                    &mut rng,
                )
                .unwrap();
            a = match next {
                Some(next) => next,
                None => agent
                    .start(&env.reset(&mut rng).unwrap(), &mut rng)
                    .unwrap(),
            };
            black_box(a)
        })
    });
}

criterion_group!(vsam_benches, benches);
criterion_main!(vsam_benches);
