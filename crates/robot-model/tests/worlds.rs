//! The three worlds: rewards, sensors, reproducibility.

use rand::SeedableRng;
use rand::rngs::StdRng;
use robot_model::{
    Arena, Body, Error, Infrared, KoConfig, KoWorld, NxtConfig, NxtObservation, NxtWorld, Point,
    Polygon, Pose, ScalarField, Tactile, Ultrasonic, VsamConfig, VsamWorld,
};
use somrl_traits::{ActionId, Environment, StateId};

/// A body of `radius` cm at `pose`, which must fit in `arena`.
fn body(arena: &Arena, pose: Pose, radius: f64) -> Body {
    Body::place(arena, pose, radius).unwrap()
}

#[test]
fn sensors_read_from_a_body_whose_radius_is_checked() {
    // Before, the sensors took a raw radius and a NaN or negative one read as no contact
    // (Tactile::pressed(.., f64::NAN) was false against a wall): they now take the body, and a
    // body cannot hold such a radius.
    let arena = Arena::new(100.0, 100.0).unwrap();
    let at_wall = Pose::new(94.5, 50.0, 0.0).unwrap();
    for bad in [f64::NAN, -5.0, 0.0, f64::INFINITY] {
        match Body::place(&arena, at_wall, bad) {
            Err(Error::InvalidParameter(p)) => assert_eq!(p.name, "radius", "{bad}"),
            other => panic!("radius {bad}: {other:?}"),
        }
    }
    let robot = body(&arena, at_wall, 5.0);
    let mut rng = StdRng::seed_from_u64(0);
    assert!(Tactile::front_left().pressed(&arena, &robot));
    // The sonar sits on the rim, 0.5 cm from the wall: below its minimum range of 3.
    assert_eq!(Ultrasonic::nxt().read(&arena, &robot, &mut rng), 3);
    let ir = Infrared::sharp(0.0).unwrap();
    assert_eq!(ir.value(&arena, &robot), ir.response(0.5));
}

#[test]
fn the_nxt_reward_function() {
    let obs = |sonar, bump, l: f64, r: f64| NxtObservation::new(sonar, [bump, false], [l, r]);
    assert_eq!(NxtWorld::reward(&obs(100, true, 540.0, 540.0)), 0.0);
    assert_eq!(NxtWorld::reward(&obs(100, false, 540.0, 540.0)), 1.0);
    assert_eq!(NxtWorld::reward(&obs(100, false, -540.0, 0.0)), 0.5);
    assert_eq!(NxtWorld::reward(&obs(21, false, 540.0, 540.0)), 1.0);
    assert_eq!(NxtWorld::reward(&obs(20, false, 540.0, 540.0)), 1.0);
    assert_eq!(NxtWorld::reward(&obs(10, false, 540.0, 540.0)), 0.5);
    assert_eq!(NxtWorld::reward(&obs(10, false, 0.0, -540.0)), 0.25);
    assert_eq!(NxtWorld::reward(&obs(0, false, 540.0, 540.0)), 0.0);
    // Scaling of the SOM input: 100 / (max - min).
    let o = obs(255, true, 900.0, -900.0);
    assert_eq!(o.scaled(true), vec![100.0, 100.0, 0.0, 50.0, -50.0]);
    assert_eq!(o.scaled(false).len(), 3);
}

fn nxt_run(seed: u64) -> (Vec<(u64, u64)>, f64) {
    let mut world = NxtWorld::new(NxtConfig::paper().unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(seed);
    world.reset(&mut rng).unwrap();
    let mut total = 0.0;
    let mut poses = Vec::new();
    for i in 0..800u64 {
        let a = if i % 7 < 5 { 0 } else { 1 + (i % 2) as usize };
        let s = world.step(ActionId::new(a), &mut rng).unwrap();
        total += s.reward;
        let p = world.pose().unwrap();
        poses.push((p.x().to_bits(), p.y().to_bits()));
        assert_eq!(s.truncated, i == 799);
    }
    (poses, total)
}

#[test]
fn seeded_nxt_runs_are_bit_identical() {
    let (a, ta) = nxt_run(12);
    let (b, tb) = nxt_run(12);
    assert_eq!(a, b);
    assert_eq!(ta.to_bits(), tb.to_bits());
    let (c, _) = nxt_run(13);
    assert_ne!(a, c);
    assert!((0.0..=800.0).contains(&ta));
}

#[test]
fn driving_into_a_wall_presses_the_bumpers_and_zeroes_the_reward() {
    let mut world = NxtWorld::new(NxtConfig::paper().unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    // Facing the east wall (x = 240) from x = 200.
    world
        .reset_at(Pose::new(200.0, 160.0, 0.0).unwrap(), &mut rng)
        .unwrap();
    let mut last = None;
    for _ in 0..20 {
        last = Some(world.step(ActionId::new(0), &mut rng).unwrap());
    }
    let last = last.unwrap();
    assert!(last.observation.bumpers[0] && last.observation.bumpers[1]);
    assert_eq!(last.reward, 0.0);
    assert!(
        last.observation.sonar <= 5,
        "sonar {}",
        last.observation.sonar
    );
    // The paper's full speed (-900..900 deg/s), not the 540 of the reproduction before issue 16.
    assert_eq!(last.observation.motor_speeds, [900.0, 900.0]);
}

#[test]
fn the_sonar_reads_255_without_echo_and_respects_noise_and_minimum() {
    let arena = Arena::new(1000.0, 1000.0).unwrap();
    let mut rng = StdRng::seed_from_u64(1);
    let sonar = Ultrasonic::nxt();
    assert_eq!(
        sonar.read(
            &arena,
            &body(&arena, Pose::new(500.0, 500.0, 0.0).unwrap(), 8.0),
            &mut rng
        ),
        255
    );
    let small = Arena::new(100.0, 100.0).unwrap();
    let pose = Pose::new(40.0, 50.0, 0.0).unwrap(); // sensor at 48: 52 cm to the wall
    for _ in 0..200 {
        let r = sonar.read(&small, &body(&small, pose, 8.0), &mut rng);
        assert!((49..=55).contains(&r), "{r}");
    }
    let near = Pose::new(90.0, 50.0, 0.0).unwrap(); // sensor at 98: 2 cm, below the minimum
    assert_eq!(
        sonar.to_builder().noise(0.0).build().unwrap().read(
            &small,
            &body(&small, near, 8.0),
            &mut rng
        ),
        3
    );
    // The cone sees a wall the centre ray misses: looking along a wall 10 cm to the side.
    let cone = Ultrasonic::builder().noise(0.0).build().unwrap();
    let narrow = Ultrasonic::builder()
        .noise(0.0)
        .half_cone(0.0)
        .rays(1)
        .build()
        .unwrap();
    let corridor = Arena::new(1000.0, 20.0).unwrap();
    let p = body(&corridor, Pose::new(100.0, 10.0, 0.0).unwrap(), 5.0);
    assert!(cone.range(&corridor, &p).unwrap() < 50.0);
    assert_eq!(narrow.range(&corridor, &p), None);
    assert!(Ultrasonic::builder().half_cone(2.0).build().is_err());
    assert!(Ultrasonic::builder().noise(-1.0).build().is_err());
}

#[test]
fn segment_incidence_is_the_angle_from_the_normal() {
    let wall = robot_model::Segment::new(Point::new(10.0, -5.0), Point::new(10.0, 5.0)).unwrap();
    let at = |deg: f64| {
        wall.incidence(&robot_model::direction(deg.to_radians()))
            .to_degrees()
    };
    assert!(at(0.0).abs() < 1e-9);
    assert!((at(30.0) - 30.0).abs() < 1e-9);
    assert!((at(-50.0) - 50.0).abs() < 1e-9);
    assert!((at(90.0) - 90.0).abs() < 1e-9);
    assert!((at(180.0)).abs() < 1e-9); // from the other side, head-on too
    let cos60 = wall.incidence_cos(&robot_model::direction(60f64.to_radians()));
    assert!((cos60 - 0.5).abs() < 1e-12);
    // The arena's cast reports the piece it meets first, and its angle.
    let arena = Arena::new(100.0, 1000.0).unwrap();
    let (d, i) = arena
        .ray_cast_incidence(
            &Point::new(50.0, 500.0),
            &robot_model::direction(0.5),
            255.0,
        )
        .unwrap();
    assert!((d - 50.0 / 0.5f64.cos()).abs() < 1e-9 && (i - 0.5).abs() < 1e-12);
    assert_eq!(
        arena.ray_cast_incidence(&Point::new(50.0, 500.0), &robot_model::direction(0.5), 10.0),
        None
    );
    // Long walls and far-off coordinates keep it in [0, pi/2].
    let far = robot_model::Segment::new(Point::new(1e4, 0.0), Point::new(1e4, 1e6)).unwrap();
    for deg in [0.0, 1e-9, 45.0, 89.999] {
        let i = far.incidence(&robot_model::direction(f64::to_radians(deg)));
        assert!(
            (0.0..=std::f64::consts::FRAC_PI_2).contains(&i),
            "{deg} {i}"
        );
    }
}

#[test]
fn a_specular_sonar_hears_nothing_from_an_oblique_wall() {
    // A 300 x 1000 cm box: facing the x = 300 wall from (100, 500), the other walls out of range.
    let arena = Arena::new(300.0, 1000.0).unwrap();
    let mut rng = StdRng::seed_from_u64(2);
    let ideal = Ultrasonic::builder().noise(0.0).build().unwrap();
    let limit = 35f64.to_radians();
    let specular = ideal.to_builder().specular_limit(limit).build().unwrap();
    assert_eq!(specular.specular_limit(), Some(limit));
    assert_eq!(ideal.specular_limit(), None);
    let pose = |deg: f64| {
        body(
            &arena,
            Pose::new(100.0, 500.0, deg.to_radians()).unwrap(),
            8.0,
        )
    };
    // Head-on, both hear the wall 192 cm away (the sensor sits 8 cm in front of the centre).
    assert_eq!(ideal.read(&arena, &pose(0.0), &mut rng), 192);
    assert_eq!(specular.read(&arena, &pose(0.0), &mut rng), 192);
    // Within the limit plus the +-15 degree cone, the nearest returning ray still hears it.
    assert!(specular.read(&arena, &pose(45.0), &mut rng) < 255);
    // Beyond it (rays at 37 to 67 degrees), every ray glances off: the ideal cone reads the
    // 37-degree ray's 244 cm, the specular sonar its maximum.
    assert!(ideal.read(&arena, &pose(25.0), &mut rng) < 255);
    let oblique = pose(52.0);
    assert_eq!(ideal.read(&arena, &oblique, &mut rng), 244);
    assert_eq!(specular.range(&arena, &oblique), None);
    assert_eq!(specular.read(&arena, &oblique, &mut rng), 255);
    // without_specular restores the ideal cone.
    assert_eq!(specular.without_specular(), ideal);
    // Out-of-range limits are rejected with the range in the message.
    for bad in [
        0.0,
        -0.1,
        std::f64::consts::FRAC_PI_2,
        2.0,
        f64::NAN,
        f64::INFINITY,
        f64::MAX,
    ] {
        let e = ideal
            .to_builder()
            .specular_limit(bad)
            .build()
            .unwrap_err()
            .to_string();
        assert!(e.contains("max_incidence"), "{bad}: {e}");
    }
}

#[test]
fn the_nxt_world_loses_the_echo_off_an_oblique_wall_and_runs_at_900_deg_s() {
    let cfg = NxtConfig::paper().unwrap();
    assert_eq!(cfg.motor_speed, robot_model::NXT_FULL_SPEED);
    assert!((cfg.drive.max_speed() - 900f64.to_radians() * 2.8).abs() < 1e-12);
    assert_eq!(
        cfg.sonar.specular_limit(),
        Some(robot_model::NXT_SPECULAR_LIMIT_DEG.to_radians())
    );
    let mut world = NxtWorld::new(cfg.clone()).unwrap();
    let mut rng = StdRng::seed_from_u64(4);
    // In the open bottom-left of the course, facing the south wall 60 degrees off its normal.
    let obs = world
        .reset_at(
            Pose::new(30.0, 40.0, (-30f64).to_radians()).unwrap(),
            &mut rng,
        )
        .unwrap();
    assert_eq!(obs.sonar, 255);
    let mut ideal = cfg.clone();
    ideal.sonar = Ultrasonic::nxt();
    let obs = NxtWorld::new(ideal)
        .unwrap()
        .reset_at(
            Pose::new(30.0, 40.0, (-30f64).to_radians()).unwrap(),
            &mut rng,
        )
        .unwrap();
    assert!(obs.sonar < 230, "{}", obs.sonar);
    // The earlier speed stays available; the drive follows the motors.
    let slow = cfg.clone().with_motor_speed(540.0).unwrap();
    assert_eq!(slow.motor_speed, 540.0);
    assert!((slow.drive.max_speed() - 540f64.to_radians() * 2.8).abs() < 1e-12);
    assert_eq!(slow.drive.noise(), cfg.drive.noise());
    for bad in [0.0, -1.0, 900.5, 1e300, f64::NAN, f64::INFINITY] {
        assert!(cfg.clone().with_motor_speed(bad).is_err(), "{bad}");
    }
    // Both motor encodings: signed in -50..50, magnitude in 0..50.
    let o = NxtObservation::new(0, [false, false], [-900.0, 450.0]);
    use robot_model::MotorEncoding;
    assert_eq!(o.scaled_as(true, MotorEncoding::Signed)[3..], [-50.0, 25.0]);
    assert_eq!(
        o.scaled_as(true, MotorEncoding::Magnitude)[3..],
        [50.0, 25.0]
    );
    assert_eq!(o.scaled(true), o.scaled_as(true, MotorEncoding::Signed));
}

#[test]
fn tactile_ir_and_fields() {
    let arena = Arena::new(100.0, 100.0).unwrap();
    let touching = body(
        &arena,
        Pose::new(50.0, 94.5, std::f64::consts::FRAC_PI_2).unwrap(),
        5.0,
    );
    for t in Tactile::vsam_pair() {
        assert!(t.pressed(&arena, &touching));
    }
    // A wall at the back does not press a front switch.
    let back = body(
        &arena,
        Pose::new(50.0, 94.5, -std::f64::consts::FRAC_PI_2).unwrap(),
        5.0,
    );
    assert!(!Tactile::front_left().pressed(&arena, &back));
    let ir = Infrared::sharp(0.0).unwrap();
    assert_eq!(ir.response(0.0), 1000.0);
    assert_eq!(ir.response(2.5), 900.0);
    assert_eq!(ir.response(100.0), 0.0);
    assert!(Infrared::with_curve(0.0, vec![(1.0, 5.0), (2.0, 1.0)]).is_err());
    assert!(Infrared::with_curve(0.0, vec![(0.0, 5.0), (0.0, 1.0)]).is_err());
    let f = ScalarField::new(0.0)
        .unwrap()
        .with_region(Polygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap(), 1.0, 0.0)
        .unwrap();
    assert_eq!(f.value(&Point::new(5.0, 5.0)), 1.0);
    assert_eq!(f.value(&Point::new(15.0, 5.0)), 0.0);
    assert!(f.inside_region(&Point::new(1.0, 1.0)));
}

#[test]
fn the_vsam_world_punishes_touching_the_wall() {
    let mut world = VsamWorld::new(VsamConfig::paper().unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(2);
    // The body's rim 40 cm from the far wall, facing it; the hand's sensors reach 15 cm further:
    // a1 (10 cm a step) touches on the third step.
    world
        .reset_at(Pose::new(45.0, 130.0, std::f64::consts::FRAC_PI_2).unwrap())
        .unwrap();
    let mut rewards = Vec::new();
    for _ in 0..4 {
        rewards.push(world.step(ActionId::new(0), &mut rng).unwrap().reward);
    }
    assert_eq!(rewards, vec![0.0, 0.0, -1.0, -1.0]);
    // Backing off (a4) twice ends the contact.
    world.step(ActionId::new(3), &mut rng).unwrap();
    let s = world.step(ActionId::new(3), &mut rng).unwrap();
    assert_eq!(s.reward, 0.0);
    assert!(world.step(ActionId::new(6), &mut rng).is_err());
    let mut fresh = VsamWorld::new(VsamConfig::paper().unwrap()).unwrap();
    assert!(matches!(
        fresh.step(ActionId::new(0), &mut rng),
        Err(robot_model::Error::NotReset)
    ));
    assert!(fresh.reset_at(Pose::new(2.0, 2.0, 0.0).unwrap()).is_err());
}

#[test]
fn the_ko_world_has_a_way_to_the_goal_around_the_walls() {
    let mut world = KoWorld::new(KoConfig::paper().unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    world.reset(&mut rng).unwrap();
    // East is blocked by the first wall at x = 60 after two cells.
    let (n, e, s, _w) = (0, 1, 2, 3);
    let plan = [
        n, n, n, n, n, n, n, e, e, e, e, e, s, s, s, s, s, e, e, e, e, n, n, n, n, n, n, n,
    ];
    let mut total = 0.0;
    let mut last = None;
    for a in plan {
        let step = world.step(ActionId::new(a), &mut rng).unwrap();
        total += step.reward;
        last = Some(step);
    }
    let last = last.unwrap();
    assert!(last.terminated, "ended at {:?}", last.observation.pose);
    assert_eq!(last.observation.cell, StateId::new(99));
    assert!(total > 0.0, "{total}");
    // Walking into the wall: blocked, touch, bump reward.
    world.reset(&mut rng).unwrap();
    world.step(ActionId::new(e), &mut rng).unwrap();
    world.step(ActionId::new(e), &mut rng).unwrap();
    let bump = world.step(ActionId::new(e), &mut rng).unwrap();
    assert!(bump.observation.touch);
    assert_eq!(bump.reward, -5.0);
    assert_eq!(
        world.cell_of(&world.pose().unwrap().position()),
        StateId::new(2)
    );
}

#[test]
fn the_ko_light_costs_and_warms() {
    let mut world = KoWorld::new(KoConfig::paper().unwrap()).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    // From (150, 90) one step north enters the light (y 100-160).
    world
        .reset_at(Pose::new(150.0, 90.0, 0.0).unwrap())
        .unwrap();
    let s = world.step(ActionId::new(0), &mut rng).unwrap();
    assert_eq!(s.reward, -10.0);
    assert!(s.observation.temperature > 35.0);
    assert!(world.step(ActionId::new(4), &mut rng).is_err());
}

#[test]
fn a_sonar_fan_reads_to_the_sides_and_leaves_the_paper_world_as_it_was() {
    let paper = NxtConfig::paper().unwrap();
    assert!(paper.side_sonars.is_empty());
    // A fan of 1 is the paper's robot: the same observations, draw for draw, over a run.
    let one = paper.clone().with_sonar_fan(1, 0.5).unwrap();
    let five = paper.clone().with_sonar_fan(5, 30f64.to_radians()).unwrap();
    let degrees: Vec<f64> = five
        .side_sonars
        .iter()
        .map(|s| s.angle().to_degrees())
        .collect();
    assert!(
        degrees
            .iter()
            .zip([30.0, -30.0, 60.0, -60.0])
            .all(|(a, b)| (a - b).abs() < 1e-9),
        "{degrees:?}"
    );
    // Each side sonar is the forward one turned: same cone, noise and specular limit.
    assert!(five.side_sonars.iter().all(|s| {
        s.specular_limit() == paper.sonar.specular_limit()
            && s.rays() == paper.sonar.rays()
            && s.noise() == paper.sonar.noise()
    }));
    let run = |cfg: NxtConfig| {
        let mut world = NxtWorld::new(cfg).unwrap();
        let mut rng = StdRng::seed_from_u64(11);
        let mut seen = vec![world.reset(&mut rng).unwrap()];
        for i in 0..200u64 {
            seen.push(
                world
                    .step(ActionId::new((i % 3) as usize), &mut rng)
                    .unwrap()
                    .observation,
            );
        }
        seen
    };
    let (a, b) = (run(paper.clone()), run(one));
    assert_eq!(a, b);
    assert!(a.iter().all(|o| o.side_sonars().is_empty()));
    let fan = run(five.clone());
    assert!(fan.iter().all(|o| o.side_sonars().len() == 4));
    // The forward sonar of the fan reads what a lone one reads at the first pose (the side
    // sonars draw after it).
    assert_eq!(fan[0].sonar, a[0].sonar);
    assert_eq!(fan[0].scaled(true).len(), 9);

    // Facing east 50 cm from the east wall, noise off: the +90 degree sonar (left, north)
    // reads the north wall, the -90 degree one the south wall.
    let quiet = Ultrasonic::builder().noise(0.0).build().unwrap();
    let mut cfg = paper.clone();
    cfg.arena = Arena::new(200.0, 100.0).unwrap();
    cfg.sonar = quiet;
    let cfg = cfg.with_sonar_fan(3, 90f64.to_radians()).unwrap();
    let mut world = NxtWorld::new(cfg).unwrap();
    let mut rng = StdRng::seed_from_u64(0);
    let o = world
        .reset_at(Pose::new(150.0, 30.0, 0.0).unwrap(), &mut rng)
        .unwrap();
    // 8 cm body radius: forward 200 - 158 = 42, left 100 - 38 = 62, right 30 - 8 = 22.
    assert_eq!((o.sonar, o.side_sonars()), (42, &[62u8, 22][..]));
    // The reward reads the forward sonar only.
    let near_side = NxtObservation::new(100, [false, false], [900.0, 900.0])
        .with_side_sonars(&[5, 5])
        .unwrap();
    assert_eq!(NxtWorld::reward(&near_side), 1.0);

    // Refused: an even fan, one of more than 9, a spacing that is not finite and > 0 or that
    // turns the outermost sonar past 180 degrees, more than 8 side sonars set by hand.
    for (count, spacing) in [
        (2, 0.5),
        (11, 0.1),
        (3, 0.0),
        (3, f64::NAN),
        (5, 1.6),
        (3, f64::INFINITY),
    ] {
        assert!(
            matches!(
                paper.clone().with_sonar_fan(count, spacing),
                Err(Error::InvalidParameter(_))
            ),
            "{count} {spacing}"
        );
    }
    let mut crowded = paper;
    crowded.side_sonars = vec![Ultrasonic::nxt(); 9];
    assert!(matches!(
        NxtWorld::new(crowded),
        Err(Error::InvalidParameter(p)) if p.name == "side_sonars"
    ));
}
