//! Schedules against their formulas at chosen steps, and their parameter checks.

use somrl_traits::{
    AnySchedule, Constant, Error, Exponential, InverseTime, LinearDecay, Scaled, Schedule,
};

fn assert_close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} != {b}");
}

#[test]
fn linear_decay_is_vsam_eq4_and_eq5() {
    let (alpha0, d0, t_max) = (0.9, 6.0, 200u64);
    let alpha = LinearDecay::new(alpha0, 0.0, t_max).unwrap();
    let n_c = LinearDecay::new(d0, 1.0, t_max).unwrap();
    for t in [0u64, 1, 37, 100, 199, 200] {
        let frac = t as f64 / t_max as f64;
        assert_close(alpha.value(t), alpha0 * (1.0 - frac));
        assert_close(n_c.value(t), (d0 - 1.0) * (1.0 - frac) + 1.0);
    }
    // Past T the value stays at its end, it does not go negative.
    assert_eq!(alpha.value(201), 0.0);
    assert_eq!(n_c.value(10_000), 1.0);
}

#[test]
fn inverse_time_is_the_nxt_learning_rate() {
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    for t in [0u64, 1, 50, 100, 799] {
        assert_close(lr.value(t), 1.0 / (1.0 + t as f64 / 100.0));
    }
    assert_eq!(lr.value(100), 0.5);
}

#[test]
fn minisom_asymptotic_decay_uses_half_the_steps() {
    // MiniSom: learning_rate / (1 + t / (max_iter / 2)) with true division.
    let s = InverseTime::minisom(0.5, 7).unwrap();
    assert_close(s.value(3), 0.5 / (1.0 + 3.0 / 3.5));
}

#[test]
fn exponential_matches_its_formula_and_its_endpoints() {
    let s = Exponential::new(2.0, 30.0).unwrap();
    for t in [0u64, 10, 30, 90] {
        assert_close(s.value(t), 2.0 * (-(t as f64) / 30.0).exp());
    }
    let b = Exponential::between(5.0, 0.5, 40).unwrap();
    assert_close(b.value(0), 5.0);
    assert_close(b.value(40), 0.5);
    assert!(b.value(20) < 5.0 && b.value(20) > 0.5);
}

#[test]
fn scaled_follows_its_inner_schedule() {
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    let radius = Scaled::new(lr, 3.0).unwrap();
    let epsilon = Scaled::new(lr, 0.25).unwrap();
    for t in [0u64, 100, 300] {
        assert_close(radius.value(t), 3.0 * lr.value(t));
        assert_close(epsilon.value(t), lr.value(t) / 4.0);
    }
}

#[test]
fn constant_never_changes() {
    let s = Constant::new(0.9).unwrap();
    assert_eq!(s.value(0), s.value(u64::MAX));
}

#[test]
fn any_schedule_gives_the_same_values_as_the_concrete_one() {
    let lr = InverseTime::new(1.0, 100.0).unwrap();
    let scaled = Scaled::new(lr, 3.0).unwrap();
    let any: AnySchedule = scaled.into();
    let boxed: Box<dyn Schedule> = Box::new(scaled);
    for t in [0u64, 5, 500] {
        assert_eq!(any.value(t), scaled.value(t));
        assert_eq!(boxed.value(t), scaled.value(t));
        let by_ref: &dyn Schedule = &&scaled;
        assert_eq!(by_ref.value(t), scaled.value(t));
    }
}

#[test]
fn bad_parameters_are_typed_errors_that_name_the_parameter() {
    let cases: Vec<(Error, &str)> = vec![
        (Constant::new(-0.1).unwrap_err(), "value"),
        (Constant::new(f64::INFINITY).unwrap_err(), "value"),
        (LinearDecay::new(f64::NAN, 0.0, 10).unwrap_err(), "start"),
        (LinearDecay::new(1.0, -1.0, 10).unwrap_err(), "end"),
        (LinearDecay::new(1.0, 0.0, 0).unwrap_err(), "steps"),
        (InverseTime::new(-1.0, 10.0).unwrap_err(), "initial"),
        (InverseTime::new(1.0, 0.0).unwrap_err(), "k"),
        (InverseTime::minisom(1.0, 0).unwrap_err(), "steps"),
        (Exponential::new(1.0, -5.0).unwrap_err(), "time_constant"),
        (Exponential::between(1.0, 2.0, 10).unwrap_err(), "end"),
        (Exponential::between(1.0, 0.0, 10).unwrap_err(), "end"),
        (Exponential::between(2.0, 1.0, 0).unwrap_err(), "steps"),
        (
            Scaled::new(Constant::new(1.0).unwrap(), f64::NAN).unwrap_err(),
            "factor",
        ),
    ];
    for (err, name) in cases {
        match &err {
            Error::InvalidParameter(p) => assert_eq!(p.name, name),
            other => panic!("unexpected error {other:?}"),
        }
        assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
    }
}

mod props {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every decaying schedule is non-increasing and stays within [end, start].
        #[test]
        fn decays_are_monotone(a0 in 0.0f64..10.0, k in 0.1f64..1e4, t in 0u64..1_000_000,
                               dt in 0u64..1000, steps in 1u64..10_000) {
            let inv = InverseTime::new(a0, k).unwrap();
            prop_assert!(inv.value(t + dt) <= inv.value(t));
            prop_assert!(inv.value(t) <= a0 && inv.value(t) >= 0.0);
            let lin = LinearDecay::new(a0, 0.0, steps).unwrap();
            prop_assert!(lin.value(t + dt) <= lin.value(t));
            prop_assert!(lin.value(t) >= 0.0);
            let exp = Exponential::new(a0, k).unwrap();
            prop_assert!(exp.value(t + dt) <= exp.value(t));
        }

        /// Constructors return `Ok` or a typed `Err` for any input, never a panic, and an `Ok`
        /// schedule only gives finite values.
        #[test]
        fn constructors_never_panic(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY,
                                    steps in any::<u64>(), t in any::<u64>()) {
            for s in [
                Constant::new(a).map(AnySchedule::from),
                LinearDecay::new(a, b, steps).map(AnySchedule::from),
                InverseTime::new(a, b).map(AnySchedule::from),
                Exponential::new(a, b).map(AnySchedule::from),
                Exponential::between(a, b, steps).map(AnySchedule::from),
            ].into_iter().flatten() {
                prop_assert!(s.value(t).is_finite());
            }
        }
    }
}

/// `bounds` holds every value the schedule takes, over a wide sweep of steps.
#[test]
fn bounds_hold_every_value() {
    let schedules: Vec<AnySchedule> = vec![
        Constant::new(0.3).unwrap().into(),
        LinearDecay::new(0.9, 0.1, 50).unwrap().into(),
        LinearDecay::new(0.1, 0.9, 50).unwrap().into(),
        InverseTime::new(2.0, 10.0).unwrap().into(),
        Exponential::new(1.5, 20.0).unwrap().into(),
        AnySchedule::from(LinearDecay::new(0.2, 0.8, 7).unwrap())
            .scaled(3.0)
            .unwrap(),
    ];
    for s in &schedules {
        let (low, high) = s
            .bounds()
            .expect("every schedule of the module knows its bounds");
        assert!(low <= high, "{s:?}");
        for step in (0..200).chain([1_000, 1 << 20, u64::MAX]) {
            let v = s.value(step);
            assert!(
                (low..=high).contains(&v),
                "{s:?} at {step}: {v} not in [{low}, {high}]"
            );
        }
    }
}
