//! FiniteMdp's checks and sampling, FrozenLake's and Taxi's behaviour beyond their tables.

use qlearn::{Error, FiniteMdp, FrozenLake, Taxi};
use rand::SeedableRng;
use rand::rngs::StdRng;
use somrl_traits::{ActionId, Environment, Outcome, StateId};

fn s(i: usize) -> StateId {
    StateId::new(i)
}
fn a(i: usize) -> ActionId {
    ActionId::new(i)
}

/// One state, one action: a self-loop with the given probability.
fn one(p: f64) -> Result<FiniteMdp, Error> {
    FiniteMdp::builder()
        .n_states(1)
        .n_actions(1)
        .outcome(s(0), a(0), Outcome::new(s(0), p, 0.0, false))
        .build()
}

#[test]
fn the_builder_refuses_what_is_not_an_mdp() {
    assert!(matches!(
        FiniteMdp::builder().n_actions(1).build(),
        Err(Error::MissingPart { part: "n_states" })
    ));
    assert!(matches!(
        FiniteMdp::builder().n_states(1).build(),
        Err(Error::MissingPart { part: "n_actions" })
    ));
    assert!(matches!(
        FiniteMdp::builder().n_states(0).n_actions(1).build(),
        Err(Error::InvalidParameter(_))
    ));
    assert!(matches!(
        FiniteMdp::builder().n_states(1).n_actions(0).build(),
        Err(Error::NoActions)
    ));
    for p in [-0.1, 1.5, f64::NAN, f64::INFINITY] {
        assert!(matches!(one(p), Err(Error::InvalidParameter(_))), "{p}");
    }
    // Sums: 1 within 1e-9 passes, 0.9 and 1 + 2e-9 do not.
    assert!(one(1.0 - 5e-10).is_ok());
    for p in [0.9, 0.0] {
        assert!(
            matches!(
                one(p),
                Err(Error::InvalidModel {
                    state: 0,
                    action: Some(0),
                    ..
                })
            ),
            "{p}"
        );
    }
    assert_eq!(
        one(0.9).unwrap_err().to_string(),
        "invalid model at state 0, action 0: the outcomes' probabilities sum to a value other \
         than 1 (expected 1 within 1e-9), found 0.9"
    );
    let over = FiniteMdp::builder()
        .n_states(1)
        .n_actions(1)
        .outcome(s(0), a(0), Outcome::new(s(0), 0.5, 0.0, false))
        .outcome(s(0), a(0), Outcome::new(s(0), 0.5 + 2e-9, 0.0, false))
        .build();
    assert!(matches!(over, Err(Error::InvalidModel { .. })));
    // A NaN or infinite reward, indices out of range.
    let bad_reward = FiniteMdp::builder()
        .n_states(1)
        .n_actions(1)
        .outcome(s(0), a(0), Outcome::new(s(0), 1.0, f64::NAN, false))
        .build();
    assert!(matches!(bad_reward, Err(Error::NonFinite(_))));
    let far = |st: usize, ac: usize, next: usize| {
        FiniteMdp::builder()
            .n_states(2)
            .n_actions(1)
            .outcome(s(st), a(ac), Outcome::new(s(next), 1.0, 0.0, true))
            .build()
    };
    assert!(matches!(
        far(2, 0, 0),
        Err(Error::StateOutOfRange { state: 2, .. })
    ));
    assert!(matches!(
        far(0, 0, 7),
        Err(Error::StateOutOfRange { state: 7, .. })
    ));
    assert!(matches!(
        far(0, 1, 0),
        Err(Error::ActionOutOfRange { action: 1, .. })
    ));
    // Outcomes for one action of a state but not the other.
    let partial = FiniteMdp::builder()
        .n_states(1)
        .n_actions(2)
        .outcome(s(0), a(0), Outcome::new(s(0), 1.0, 0.0, false))
        .build();
    assert!(matches!(
        partial,
        Err(Error::InvalidModel {
            action: Some(1),
            ..
        })
    ));
    // A non-terminal outcome into an absorbing state.
    let leak = FiniteMdp::builder()
        .n_states(2)
        .n_actions(1)
        .outcome(s(0), a(0), Outcome::new(s(1), 1.0, 0.0, false))
        .build();
    assert!(matches!(leak, Err(Error::InvalidModel { state: 0, .. })));
    // Start distributions: wrong length, not summing to 1, on an absorbing state.
    let two = || {
        FiniteMdp::builder().n_states(2).n_actions(1).outcome(
            s(0),
            a(0),
            Outcome::new(s(1), 1.0, 1.0, true),
        )
    };
    assert!(two().build().is_ok());
    assert!(matches!(
        two().start_distribution(vec![1.0]).build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(matches!(
        two().start_distribution(vec![0.5, 0.0]).build(),
        Err(Error::InvalidModel { .. })
    ));
    assert!(matches!(
        two().start_distribution(vec![0.5, 0.5]).build(),
        Err(Error::InvalidModel { state: 1, .. })
    ));
    assert!(matches!(
        two().start_distribution(vec![f64::NAN, 1.0]).build(),
        Err(Error::InvalidParameter(_))
    ));
    // Every state absorbing: nowhere to start.
    assert!(matches!(
        FiniteMdp::builder().n_states(3).n_actions(2).build(),
        Err(Error::InvalidModel { .. })
    ));
    // Sizes that overflow, or that no memory holds.
    assert!(matches!(
        FiniteMdp::builder()
            .n_states(usize::MAX / 16)
            .n_actions(1)
            .build(),
        Err(Error::TooManyStates)
    ));
    assert!(matches!(
        FiniteMdp::builder()
            .n_states(usize::MAX)
            .n_actions(2)
            .build(),
        Err(Error::TooManyStates)
    ));
}

#[test]
fn dense_arrays_are_read_as_mushroom_rl_reads_them() {
    // 3 states, 2 actions; state 2 absorbing (its rows are zero).
    #[rustfmt::skip]
    let p = vec![
        0.0, 0.5, 0.5,   1.0, 0.0, 0.0,
        0.2, 0.0, 0.8,   0.0, 1.0, 0.0,
        0.0, 0.0, 0.0,   0.0, 0.0, 0.0,
    ];
    #[rustfmt::skip]
    let r = vec![
        0.0, -1.0, 10.0,   0.0, 0.0, 0.0,
        0.0, 0.0, 10.0,    0.0, 3.0, 0.0,
        0.0, 0.0, 0.0,     0.0, 0.0, 0.0,
    ];
    let m = FiniteMdp::builder()
        .n_states(3)
        .n_actions(2)
        .dense(p.clone(), r.clone())
        .build()
        .unwrap();
    assert_eq!(
        m.outcomes(s(0), a(0)).unwrap(),
        [
            Outcome::new(s(1), 0.5, -1.0, false),
            Outcome::new(s(2), 0.5, 10.0, true)
        ]
    );
    assert_eq!(
        m.outcomes(s(1), a(1)).unwrap(),
        [Outcome::new(s(1), 1.0, 3.0, false)]
    );
    assert!(m.is_absorbing(s(2)) && !m.is_absorbing(s(0)) && !m.is_absorbing(s(9)));
    assert_eq!(m.start_distribution(), [0.5, 0.5, 0.0]);
    // A NaN reward is refused even where its probability is 0.
    let mut nan = r.clone();
    nan[0] = f64::NAN;
    assert!(matches!(
        FiniteMdp::builder()
            .n_states(3)
            .n_actions(2)
            .dense(p.clone(), nan)
            .build(),
        Err(Error::NonFinite(_))
    ));
    // Wrong lengths, and dense arrays with outcomes as well.
    assert!(matches!(
        FiniteMdp::builder()
            .n_states(3)
            .n_actions(2)
            .dense(p[..17].to_vec(), r.clone())
            .build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(matches!(
        FiniteMdp::builder()
            .n_states(3)
            .n_actions(2)
            .dense(p, r)
            .outcome(s(0), a(0), Outcome::new(s(0), 1.0, 0.0, false))
            .build(),
        Err(Error::ShapeMismatch(_))
    ));
}

#[test]
fn steps_need_a_reset_and_end_at_absorbing_states() {
    let mut m = FiniteMdp::builder()
        .n_states(2)
        .n_actions(2)
        .outcome(s(0), a(0), Outcome::new(s(0), 1.0, 0.0, false))
        .outcome(s(0), a(1), Outcome::new(s(1), 1.0, 5.0, true))
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    assert!(matches!(m.step(a(0), &mut rng), Err(Error::NotReset)));
    m.reset(&mut rng).unwrap();
    assert!(matches!(
        m.step(a(2), &mut rng),
        Err(Error::ActionOutOfRange { action: 2, .. })
    ));
    let last = m.step(a(1), &mut rng).unwrap();
    assert_eq!(
        (last.observation, last.reward, last.terminated),
        (s(1), 5.0, true)
    );
    assert_eq!(m.state(), None);
    assert!(matches!(m.step(a(0), &mut rng), Err(Error::NotReset)));
    assert_eq!(m.reset(&mut rng).unwrap(), s(0));
    assert!(matches!(
        m.outcomes(s(2), a(0)),
        Err(Error::StateOutOfRange { .. })
    ));
}

#[test]
fn outcomes_are_drawn_with_their_probabilities_and_the_same_seed_gives_the_same_episode() {
    let mut m = FiniteMdp::builder()
        .n_states(3)
        .n_actions(1)
        .outcome(s(0), a(0), Outcome::new(s(0), 0.2, 0.0, false))
        .outcome(s(0), a(0), Outcome::new(s(1), 0.5, 0.0, false))
        .outcome(s(0), a(0), Outcome::new(s(2), 0.3, 0.0, false))
        .outcome(s(1), a(0), Outcome::new(s(0), 1.0, 0.0, false))
        .outcome(s(2), a(0), Outcome::new(s(0), 1.0, 0.0, false))
        .start_distribution(vec![1.0, 0.0, 0.0])
        .build()
        .unwrap();
    let mut rng = StdRng::seed_from_u64(11);
    let n = 20_000;
    let mut counts = [0usize; 3];
    for _ in 0..n {
        m.reset(&mut rng).unwrap();
        counts[m.step(a(0), &mut rng).unwrap().observation.index()] += 1;
    }
    // Each frequency within 0.02 of its probability (> 4 standard deviations at n = 20000).
    for (c, p) in counts.iter().zip([0.2, 0.5, 0.3]) {
        let f = *c as f64 / n as f64;
        assert!((f - p).abs() < 0.02, "{counts:?}");
    }
    // Two runs of the slippery 8 x 8 lake from one seed: the same episodes, step for step.
    let run = |seed| {
        let mut lake = FrozenLake::eight_by_eight(true);
        let mut rng = StdRng::seed_from_u64(seed);
        let mut trace = vec![lake.reset(&mut rng).unwrap().index()];
        for t in 0..2000 {
            let step = lake.step(a(t % 4), &mut rng).unwrap();
            trace.push(step.observation.index());
            if step.terminated {
                trace.push(lake.reset(&mut rng).unwrap().index());
            }
        }
        trace
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

#[test]
fn taxi_starts_where_gymnasium_starts_and_pays_what_it_pays() {
    let mut taxi = Taxi::new();
    let mut rng = StdRng::seed_from_u64(3);
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..6000 {
        let st = taxi.reset(&mut rng).unwrap();
        let x = Taxi::decode(st).unwrap();
        assert!(x.passenger < 4 && x.passenger != x.destination);
        seen.insert(st.index());
    }
    assert_eq!(
        seen.len(),
        300,
        "6000 draws reach every one of the 300 start states"
    );
    // Pick up at R and drop off at G: -1 per move, +20 at the end.
    use qlearn::TaxiState;
    let start = TaxiState {
        taxi_row: 0,
        taxi_col: 0,
        passenger: 0,
        destination: 1,
    };
    let mut m = FiniteMdp::builder()
        .n_states(500)
        .n_actions(6)
        .start_distribution(
            (0..500)
                .map(|i| {
                    if i == Taxi::encode(start).unwrap().index() {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect(),
        );
    for st in 0..500 {
        for ac in 0..6 {
            m = m.outcome(
                s(st),
                a(ac),
                taxi.model().outcomes(s(st), a(ac)).unwrap()[0],
            );
        }
    }
    let mut m = m.build().unwrap();
    m.reset(&mut rng).unwrap();
    // Pick up; south twice (the walls of rows 0 and 1 between columns 1 and 2), east four
    // times, north twice; drop off.
    let (south, north, east, pick, drop) = (0, 1, 2, 4, 5);
    let mut total = 0.0;
    let mut last = None;
    for ac in [
        pick, south, south, east, east, east, east, north, north, drop,
    ] {
        let step = m.step(a(ac), &mut rng).unwrap();
        total += step.reward;
        last = Some(step);
    }
    let last = last.unwrap();
    assert!(last.terminated);
    assert_eq!(total, 20.0 - 9.0);
    // An illegal pick-up and drop-off cost 10.
    m.reset(&mut rng).unwrap();
    assert_eq!(m.step(a(drop), &mut rng).unwrap().reward, -10.0);
    m.step(a(east), &mut rng).unwrap();
    assert_eq!(m.step(a(pick), &mut rng).unwrap().reward, -10.0);
    // Encoding errors.
    assert!(Taxi::decode(s(500)).is_err());
    assert!(
        Taxi::encode(TaxiState {
            destination: 4,
            ..start
        })
        .is_err()
    );
}

#[test]
fn frozen_lake_maps_are_checked_and_random_maps_have_a_path() {
    assert!(matches!(
        FrozenLake::builder().map(&["SF", "F"]).build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(matches!(
        FrozenLake::builder().map::<&str>(&[]).build(),
        Err(Error::ShapeMismatch(_))
    ));
    assert!(matches!(
        FrozenLake::builder().map(&["FFG"]).build(),
        Err(Error::InvalidParameter(_))
    ));
    assert!(matches!(
        FrozenLake::builder().success_rate(1.5).build(),
        Err(Error::InvalidParameter(_))
    ));
    assert!(matches!(
        FrozenLake::builder()
            .reward_schedule(f64::NAN, 0.0, 0.0)
            .build(),
        Err(Error::NonFinite(_))
    ));
    // Two start cells: each half the time, as Gymnasium's normalized `desc == b"S"`.
    let two = FrozenLake::builder().map(&["SFS", "FHG"]).build().unwrap();
    assert_eq!(
        two.model().start_distribution(),
        [0.5, 0.0, 0.5, 0.0, 0.0, 0.0]
    );
    // Random maps: S and G in their corners, a path between them, reproducible for a seed.
    let mut rng = StdRng::seed_from_u64(9);
    for size in [2, 4, 8, 16] {
        let map = FrozenLake::random_map(size, 0.7, 10_000, &mut rng).unwrap();
        assert_eq!(map.len(), size);
        assert!(map[0].starts_with('S') && map[size - 1].ends_with('G'));
        let lake = FrozenLake::builder()
            .map(&map)
            .slippery(false)
            .build()
            .unwrap();
        // The goal is reachable: deterministic value iteration gives the start a value.
        assert!(reachable_goal(&lake), "{map:?}");
    }
    let again = |seed| FrozenLake::random_map(8, 0.8, 1000, &mut StdRng::seed_from_u64(seed));
    assert_eq!(again(1).unwrap(), again(1).unwrap());
    // A lake all holes never has a path; the tries are bounded.
    assert!(matches!(
        FrozenLake::random_map(6, 1e-9, 50, &mut rng),
        Err(Error::InvalidModel { .. })
    ));
    for (size, p, tries) in [(1, 0.5, 1), (8, 0.0, 1), (8, 1.5, 1), (8, 0.5, 0)] {
        assert!(FrozenLake::random_map(size, p, tries, &mut rng).is_err());
    }
}

/// Whether G can be reached from the start of a non-slippery lake (breadth-first over the model).
fn reachable_goal(lake: &FrozenLake) -> bool {
    let m = lake.model();
    let mut seen = vec![false; m.n_states()];
    let mut frontier = vec![0];
    seen[0] = true;
    while let Some(st) = frontier.pop() {
        for ac in 0..4 {
            let o = m.outcomes(s(st), a(ac)).unwrap()[0];
            if o.reward == 1.0 {
                return true;
            }
            if !o.terminal && !seen[o.next.index()] {
                seen[o.next.index()] = true;
                frontier.push(o.next.index());
            }
        }
    }
    false
}

#[cfg(feature = "serde")]
#[test]
fn a_saved_model_loads_equal_and_a_crafted_one_is_refused() {
    let taxi = Taxi::new().into_model();
    let json = serde_json::to_string(&taxi).unwrap();
    let back: FiniteMdp = serde_json::from_str(&json).unwrap();
    assert_eq!(back, taxi);
    let lake = FrozenLake::eight_by_eight(true).into_model();
    let back: FiniteMdp = serde_json::from_str(&serde_json::to_string(&lake).unwrap()).unwrap();
    assert_eq!(back, lake);
    // Crafted: probabilities that do not sum to 1, a next state out of range, a missing list.
    let ok = r#"{"n_states":1,"n_actions":1,"outcomes":[[{"next":0,"probability":1.0,"reward":0.0,"terminal":false}]],"start":[1.0]}"#;
    assert!(serde_json::from_str::<FiniteMdp>(ok).is_ok());
    for bad in [
        ok.replace(r#""probability":1.0"#, r#""probability":0.5"#),
        ok.replace(r#""next":0"#, r#""next":3"#),
        ok.replace(
            r#""outcomes":[[{"next":0,"probability":1.0,"reward":0.0,"terminal":false}]]"#,
            r#""outcomes":[]"#,
        ),
        ok.replace(r#""start":[1.0]"#, r#""start":[0.0]"#),
        ok.replace(r#""n_actions":1"#, r#""n_actions":0"#),
        ok.replace(r#""start":[1.0]"#, r#""start":[1.0],"x":1"#),
    ] {
        assert!(serde_json::from_str::<FiniteMdp>(&bad).is_err(), "{bad}");
    }
}

#[test]
fn the_worlds_and_wrappers_are_send_and_sync() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<FiniteMdp>();
    send_sync::<qlearn::FiniteMdpBuilder>();
    send_sync::<FrozenLake>();
    send_sync::<qlearn::FrozenLakeBuilder>();
    send_sync::<Taxi>();
    send_sync::<qlearn::TaxiState>();
    send_sync::<qlearn::TimeLimit<Taxi>>();
    send_sync::<qlearn::StickyActions<FrozenLake>>();
    send_sync::<qlearn::ObservationNoise<qlearn::TimeLimit<FrozenLake>>>();
}
