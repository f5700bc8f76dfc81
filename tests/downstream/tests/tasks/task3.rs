//! Task 3: random exploration of the VSAM world recorded into a state-action map, offline
//! planning, and the greedy policy against a random one from the same starts.

use somrl::prelude::*;

#[test]
fn task3_vsam_greedy_policy_touches_the_wall_less_than_random() -> somrl::Result<()> {
    let mut rng = StdRng::seed_from_u64(1);
    let mut world = VsamWorld::new(VsamConfig::paper()?)?;
    // 201 camera images from random movement, then the paper's SOM (eq. 2-5).
    let mut flat = world.reset(&mut rng)?.features;
    for _ in 0..200 {
        let a = ActionId::new(rng.random_range(0..6));
        flat.extend(world.step(a, &mut rng)?.observation.features);
    }
    let data = Dataset::new(&flat, 108)?;
    let n = Linear::vsam(0.9, 3.0, 200)?;
    let mut som: Som<f32> = Som::new(Lattice::rectangular(10, 10)?, 108, n.into())?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, 200)?;
    let states = (&som).map_input_ref(|o: &VsamObservation| &o.features[..]);
    // 600 random actions into the state-action map, then offline Q-learning (eq. 6).
    let mut map = StateActionMap::new(states.n_states(), 6)?;
    record_random(&mut world, &states, &mut map, 600, &mut rng)?;
    let replay = ReplayQLearning::builder().max_updates(50_000).build()?;
    let (table, _) = replay.run(&map, &mut rng)?;
    // The greedy policy over the recorded actions against a random one, 100 steps from each of
    // 10 starts: the same seed gives the same start (a reset draws it first). A wall touch
    // costs 1, so the touches are minus the return.
    let policy = RecordedGreedy::new(&table, &map)?;
    let (mut greedy, mut random) = (0.0, 0.0);
    for seed in 0..10 {
        let start = || StdRng::seed_from_u64(seed);
        greedy -= rollout(&mut world, 100, &mut start(), |o, r| {
            Ok(policy.action(states.quantize(o)?, r)?)
        })?
        .total_reward;
        random -= rollout(&mut world, 100, &mut start(), |_, r| {
            Ok(ActionId::new(r.random_range(0..6)))
        })?
        .total_reward;
    }
    assert!(greedy < random, "touches {greedy} vs {random}");
    Ok(())
}
