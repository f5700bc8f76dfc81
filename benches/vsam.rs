//! vsam: value iteration on a model of the VSAM experiment's size, and recording 600 random
//! steps from the VSAM world through a SOM.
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
}

criterion_group!(vsam_benches, benches);
criterion_main!(vsam_benches);
