//! The drive, bodies and collisions against closed forms.

use proptest::prelude::*;
use rand::SeedableRng;
use robot_model::{Arena, Body, DiffDrive, Error, MotorCommand, NxtConfig, Polygon, Pose};
use std::f64::consts::{FRAC_PI_2, PI};

fn close(a: f64, b: f64) {
    assert!((a - b).abs() < 1e-9, "{a} != {b}");
}

#[test]
fn the_arc_update_matches_closed_form_poses() {
    let d = DiffDrive::new(10.0, 100.0).unwrap();
    let start = Pose::new(1.0, 2.0, 0.3).unwrap();
    // Straight: equal wheels.
    let p = d.advance(&start, 7.0, 7.0, 2.0).unwrap();
    close(p.x(), 1.0 + 14.0 * 0.3f64.cos());
    close(p.y(), 2.0 + 14.0 * 0.3f64.sin());
    close(p.theta(), 0.3);
    // In place: opposite wheels turn at (vr - vl) / L.
    let p = d.advance(&start, -5.0, 5.0, 0.5).unwrap();
    close(p.x(), 1.0);
    close(p.y(), 2.0);
    close(p.theta(), 0.3 + 0.5);
    // One wheel stopped: a circle of radius L/2 about the stopped wheel. A quarter turn.
    let p0 = Pose::new(0.0, 0.0, 0.0).unwrap();
    let w = 1.0; // right wheel at 10 cm/s over L = 10: omega = 1 rad/s
    let p = d.advance(&p0, 0.0, 10.0, FRAC_PI_2 / w).unwrap();
    // The left wheel sits at (0, 5): the centre pivots about (0, 5) to (5, 5).
    close(p.x(), 5.0);
    close(p.y(), 5.0);
    close(p.theta(), FRAC_PI_2);
    // A full circle returns to the start.
    let p = d.advance(&p0, 4.0, 6.0, 2.0 * PI / 0.2).unwrap();
    close(p.x(), 0.0);
    close(p.y(), 0.0);
}

#[test]
fn two_half_steps_make_one_step() {
    let d = DiffDrive::new(12.0, 30.0).unwrap();
    let p = Pose::new(50.0, 50.0, -1.0).unwrap();
    let whole = d.advance(&p, 3.0, 11.0, 1.0).unwrap();
    let half = d
        .advance(&d.advance(&p, 3.0, 11.0, 0.5).unwrap(), 3.0, 11.0, 0.5)
        .unwrap();
    close(whole.x(), half.x());
    close(whole.y(), half.y());
    close(whole.theta(), half.theta());
}

#[test]
fn wheel_noise_is_a_bounded_factor_and_reproducible() {
    let d = DiffDrive::new(10.0, 20.0).unwrap().with_noise(0.1).unwrap();
    let cmd = MotorCommand::new(1.0, -0.5).unwrap();
    let mut a = rand::rngs::StdRng::seed_from_u64(5);
    let mut b = rand::rngs::StdRng::seed_from_u64(5);
    for _ in 0..100 {
        let (l, r) = d.wheel_speeds(cmd, &mut a);
        assert!((18.0..=22.0).contains(&l) && (-11.0..=-9.0).contains(&r));
        assert_eq!((l, r), d.wheel_speeds(cmd, &mut b));
    }
    assert!(MotorCommand::new(1.5, 0.0).is_err());
    assert!(DiffDrive::new(10.0, 20.0).unwrap().with_noise(1.0).is_err());
    assert!(DiffDrive::new(-1.0, 20.0).is_err());
}

#[test]
fn a_body_stops_at_the_wall_and_never_enters_it() {
    let arena = Arena::new(100.0, 100.0)
        .unwrap()
        .with_obstacle(Polygon::rectangle(40.0, 40.0, 60.0, 60.0).unwrap())
        .unwrap();
    let d = DiffDrive::new(10.0, 50.0).unwrap();
    let mut b = Body::place(&arena, Pose::new(20.0, 50.0, 0.0).unwrap(), 5.0).unwrap();
    assert!(b.move_by(&arena, &d, 50.0, 50.0, 1.0).unwrap());
    // Stopped just short of the obstacle's face at x = 40 (centre at 35).
    assert!(
        b.pose().x() <= 35.0 && b.pose().x() > 34.9,
        "{}",
        b.pose().x()
    );
    assert!(arena.circle_fits(&b.pose().position(), 5.0));
    // Turning in place against the wall is always possible.
    assert!(!b.move_by(&arena, &d, -5.0, 5.0, 1.0).unwrap());
    assert!(matches!(
        Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), 5.0),
        Err(Error::RobotInObstacle { .. })
    ));
    assert!(Body::place(&arena, Pose::new(50.0, 50.0, 0.0).unwrap(), -1.0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random action sequences never leave the robot inside a wall or outside the arena.
    #[test]
    fn random_moves_stay_in_free_space(seed in any::<u64>(),
                                       moves in prop::collection::vec((-1.0f64..=1.0, -1.0f64..=1.0, 0.05f64..3.0), 1..60)) {
        let cfg = NxtConfig::paper().unwrap();
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let mut world = robot_model::NxtWorld::new(cfg.clone()).unwrap();
        use somrl_traits::Environment;
        world.reset(&mut rng).unwrap();
        let mut body = Body::place(&cfg.arena, world.pose().unwrap(), cfg.radius).unwrap();
        for (l, r, dt) in moves {
            let (vl, vr) = cfg.drive.wheel_speeds(MotorCommand::new(l, r).unwrap(), &mut rng);
            body.move_by(&cfg.arena, &cfg.drive, vl, vr, dt).unwrap();
            let p = body.pose().position();
            prop_assert!(cfg.arena.circle_fits(&p, cfg.radius), "inside a wall at {p:?}");
            prop_assert!(p.x > 0.0 && p.y > 0.0 && p.x < cfg.arena.width() && p.y < cfg.arena.height());
        }
    }
}
