//! robot-model: camera render plus VSAM preprocessing (frames per second, one core), each alone,
//! and the NXT world's step (steps per second).
//!
//! `cargo bench -p somrl-benches --bench robot`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use robot_model::{Arena, Camera, GrayImage, NxtConfig, NxtWorld, Pose, Preprocessor, Scene};
use somrl_traits::{ActionId, Environment};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("robot");
    g.throughput(Throughput::Elements(1));
    let arena = Arena::new(90.0, 180.0).unwrap();
    let cam = Camera::vsam().unwrap();
    let scene = Scene::vsam();
    let pre = Preprocessor::vsam();
    let mut img = GrayImage::new(160, 120, 0).unwrap();
    // The i-th pose of a sweep along the arena's middle, all headings.
    let pose = |i: u32| {
        let theta = (i % 628) as f64 / 100.0;
        Pose::new(45.0, 30.0 + (i % 120) as f64, theta).unwrap()
    };
    g.bench_function("camera_render_and_preprocess", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            cam.render_into(&arena, &pose(i), &scene, &mut img).unwrap();
            black_box(pre.features(&img).unwrap())
        })
    });
    // The two halves alone: the render, then the preprocessing of one rendered frame.
    g.bench_function("camera_render", |b| {
        let mut i = 0u32;
        b.iter(|| {
            i = i.wrapping_add(1);
            cam.render_into(&arena, &pose(i), &scene, &mut img).unwrap();
            black_box(img.pixels()[0])
        })
    });
    let frame = cam
        .render(&arena, &Pose::new(30.0, 150.0, 1.0).unwrap(), &scene)
        .unwrap();
    g.bench_function("vsam_preprocess", |b| {
        b.iter(|| black_box(pre.features(black_box(&frame)).unwrap()))
    });
    g.bench_function("nxt_world_step", |b| {
        let mut world = NxtWorld::new(NxtConfig::paper().unwrap()).unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(1);
        world.reset(&mut rng).unwrap();
        let mut i = 0usize;
        b.iter(|| {
            i += 1;
            let a = if i % 9 < 6 { 0 } else { 1 + i % 2 };
            let s = world.step(ActionId::new(a), &mut rng).unwrap();
            if s.truncated {
                world.reset(&mut rng).unwrap();
            }
            black_box(s.reward)
        })
    });
    g.finish();
}

criterion_group!(robot_benches, benches);
criterion_main!(robot_benches);
