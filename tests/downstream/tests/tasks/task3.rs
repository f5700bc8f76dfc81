//! Task 3: random exploration of the VSAM world recorded into a state-action map, offline
//! planning, and the greedy policy against a random one from the same starts.

use somrl::prelude::*;
use somrl::vsam::{greedy_recorded, record_random, replay_q_learning};

#[test]
fn task3_vsam_greedy_policy_touches_the_wall_less_than_random() -> somrl::Result<()> {
    let mut rng = StdRng::seed_from_u64(1);
    let mut world = VsamWorld::new(VsamConfig::paper()?)?;

    // 201 camera images from random movement, then the paper's SOM (eq. 2-5).
    let mut flat = Vec::new();
    let mut obs = world.reset(&mut rng)?;
    for _ in 0..201 {
        flat.extend_from_slice(&obs.features);
        obs = world
            .step(ActionId::new(rng.random_range(0..6)), &mut rng)?
            .observation;
    }
    let data = Dataset::new(&flat, 108)?;
    let mut som = Som::<f32>::new(
        Lattice::rectangular(10, 10)?,
        108,
        Linear::vsam(0.9, 3.0, 200)?.into(),
    )?;
    som.init_random_samples(&data, &mut rng)?;
    som.train_ordered(&data, 200)?;
    let states = (&som).map_input_ref(|o: &VsamObservation| &o.features[..]);

    // 600 random actions into the state-action map, then offline Q-learning (eq. 6).
    let mut map = StateActionMap::new(states.n_states(), 6)?;
    record_random(&mut world, &states, &mut map, 600, &mut rng)?;
    let (table, _) = replay_q_learning(
        &map,
        0.9,
        &StepSize::visit_count(0.8)?,
        50_000,
        0.0,
        Unvisited::Ignore,
        &mut rng,
    )?;

    // The greedy policy over the recorded actions against a random one, from the same starts.
    let (mut greedy, mut random) = (0, 0);
    for _ in 0..10 {
        world.reset(&mut rng)?;
        let start = world
            .pose()
            .ok_or(somrl::Error::other("no pose after reset"))?;
        for use_greedy in [true, false] {
            let mut obs = world.reset_at(start)?;
            for _ in 0..100 {
                let a = if use_greedy {
                    greedy_recorded(&table, &map, states.quantize(&obs)?, &mut rng)?
                } else {
                    ActionId::new(rng.random_range(0..6))
                };
                let step = world.step(a, &mut rng)?;
                let touched = usize::from(step.reward < 0.0);
                if use_greedy {
                    greedy += touched;
                } else {
                    random += touched;
                }
                obs = step.observation;
            }
        }
    }
    assert!(
        greedy < random,
        "wall touches in 1,000 steps: greedy {greedy}, random {random}"
    );
    Ok(())
}
