//! qlearn's full learning loop (environment step + policy + update) on a 10 x 10 gridworld:
//! one-step Q-learning, and SARSA(lambda) with lambda 0.9 and sparse traces.
//!
//! `cargo bench -p somrl-benches --bench qlearn`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use qlearn::traces::Trace;
use rand::SeedableRng;
use somrl_benches::grid;
use std::hint::black_box;

const UPDATES: u64 = 100_000;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("qlearn_grid_10x10");
    g.throughput(Throughput::Elements(UPDATES));
    g.bench_function("q_learning_epsilon_greedy_stdrng", |b| {
        let mut env = grid::world();
        let mut agent = grid::agent();
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        b.iter(|| black_box(grid::learn(&mut env, &mut agent, UPDATES, &mut rng)))
    });
    for (name, trace) in [
        ("sarsa_lambda_0.9_accumulating", Trace::Accumulating),
        ("sarsa_lambda_0.9_replacing", Trace::Replacing),
    ] {
        g.bench_function(name, |b| {
            let mut env = grid::world();
            let mut agent = grid::sarsa_lambda_agent(trace);
            let mut rng = rand::rngs::StdRng::seed_from_u64(1);
            b.iter(|| black_box(grid::learn(&mut env, &mut agent, UPDATES, &mut rng)))
        });
    }
    g.finish();
}

criterion_group!(qlearn_benches, benches);
criterion_main!(qlearn_benches);
