//! One error for the family: `?` across crates in one function, a user's boxed error, and the
//! shared parameter and non-finite errors found inside whatever wraps them.

use somrl::prelude::*;
use somrl::traits::{InvalidParameter, NonFinite};

/// Fails in the crate named by `which`; every `?` converts into `somrl::Error`.
fn fail_in(which: &str) -> somrl::Result<()> {
    match which {
        "som" => {
            Lattice::rectangular(0, 3)?;
        }
        "qlearn" => {
            QTable::new(3, 0, 0.0)?;
        }
        "vsam" => {
            StateActionMap::new(0, 6)?;
        }
        "robot" => {
            Pose::new(f64::NAN, 0.0, 0.0)?;
        }
        "traits" => {
            Constant::new(f64::NAN)?;
        }
        "param" => {
            somrl::traits::param::probability("epsilon", 1.5)?;
        }
        "save" => {
            somrl::traits::save::write_atomic(std::path::Path::new("/"), b"x")?;
        }
        "user" => {
            let e: Box<dyn std::error::Error + Send + Sync> = "the robot's battery is flat".into();
            Err(e)?;
        }
        _ => {}
    }
    Ok(())
}

#[test]
fn question_mark_works_across_every_crate_in_one_function() {
    let kind = |which| match fail_in(which) {
        Err(somrl::Error::Som(_)) => "som",
        Err(somrl::Error::Qlearn(_)) => "qlearn",
        Err(somrl::Error::Vsam(_)) => "vsam",
        Err(somrl::Error::Robot(_)) => "robot",
        Err(somrl::Error::Traits(_)) => "traits",
        Err(somrl::Error::InvalidParameter(_)) => "param",
        Err(somrl::Error::Save(_)) => "save",
        Err(somrl::Error::Other(_)) => "user",
        Err(e) => panic!("unexpected {e:?}"),
        Ok(()) => "none",
    };
    for which in [
        "som", "qlearn", "vsam", "robot", "traits", "param", "save", "user",
    ] {
        assert_eq!(kind(which), which);
    }
    assert_eq!(kind("nothing"), "none");
}

#[test]
fn the_message_is_the_wrapped_errors_own() {
    let inner = Lattice::rectangular(0, 3).unwrap_err();
    let outer = somrl::Error::from(inner.clone());
    assert_eq!(outer.to_string(), inner.to_string());
    let user = fail_in("user").unwrap_err();
    assert_eq!(user.to_string(), "the robot's battery is flat");
}

#[cfg(feature = "svm")]
#[test]
fn the_svm_crates_error_converts_too() {
    fn fit() -> somrl::Result<()> {
        SvmParams::new(-1.0, Kernel::Linear)?;
        Ok(())
    }
    assert!(matches!(fit(), Err(somrl::Error::Svm(_))));
}

#[cfg(feature = "plot")]
#[test]
fn the_plot_crates_error_converts_and_its_parameter_is_found() {
    fn picture() -> somrl::Result<somrl::plot::Picture> {
        Ok(somrl::plot::Picture::builder().cell_pixels(0).build()?)
    }
    let err = picture().unwrap_err();
    assert!(matches!(err, somrl::Error::Plot(_)));
    assert_eq!(err.invalid_parameter().map(|p| p.name), Some("cell_pixels"));
}

#[test]
fn invalid_parameter_is_found_through_every_wrapping() {
    let p = InvalidParameter::new("k", -1.0, "a finite number > 0");
    let traits = || somrl_traits_error(p);
    let cases: Vec<somrl::Error> = vec![
        p.into(),
        traits().into(),
        // Each crate's own parameter variant, the shared type inside.
        somrl::som::Error::InvalidParameter(p).into(),
        somrl::qlearn::Error::InvalidParameter(p).into(),
        somrl::vsam::Error::InvalidParameter(p).into(),
        somrl::robot::Error::InvalidParameter(p).into(),
        somrl::vsam::Error::Qlearn(somrl::qlearn::Error::InvalidParameter(p)).into(),
        // A chooser of the user's own failing with a family error, boxed by qlearn::rollout.
        somrl::qlearn::Error::Policy(Box::new(somrl::som::Error::InvalidParameter(p))).into(),
        somrl::som::Error::Schedule(traits()).into(),
        somrl::qlearn::Error::Traits(traits()).into(),
        somrl::vsam::Error::Traits(traits()).into(),
        somrl::vsam::Error::Qlearn(somrl::qlearn::Error::Traits(traits())).into(),
        somrl::robot::Error::Traits(traits()).into(),
        // A user's encoder failing with a schedule error, boxed by the agent.
        somrl::qlearn::Error::Encoder(Box::new(somrl::som::Error::Schedule(traits()))).into(),
        // A user's own error whose source is a family error.
        somrl::Error::other(UserError(somrl::som::Error::Schedule(traits()))),
    ];
    #[cfg(feature = "svm")]
    let cases = {
        let mut cases = cases;
        cases.push(somrl::svm::Error::InvalidParameter(p).into());
        cases.push(somrl::svm::Error::Qlearn(somrl::qlearn::Error::InvalidParameter(p)).into());
        cases
    };
    for e in &cases {
        assert_eq!(e.invalid_parameter(), Some(&p), "{e:?}");
        assert_eq!(e.non_finite(), None, "{e:?}");
    }
    // From real calls, too.
    let e: somrl::Error = InverseTime::new(1.0, -1.0).unwrap_err().into();
    assert_eq!(e.invalid_parameter().map(|p| p.name), Some("k"));
    let e: somrl::Error = Trainer::builder()
        .episodes(0)
        .max_steps(1)
        .build()
        .unwrap_err()
        .into();
    assert_eq!(e.invalid_parameter().map(|p| p.name), Some("episodes"));
    let e: somrl::Error = ReplayQLearning::builder()
        .gamma(1.0)
        .build()
        .unwrap_err()
        .into();
    assert_eq!(e.invalid_parameter().map(|p| p.name), Some("gamma"));
    assert!(fail_in("user").unwrap_err().invalid_parameter().is_none());
    assert!(fail_in("save").unwrap_err().invalid_parameter().is_none());
}

#[test]
fn non_finite_is_found_through_every_wrapping() -> somrl::Result<()> {
    let n = NonFinite::at("action value", 2, f64::NAN);
    let found = |e: somrl::Error| e.non_finite().map(|m| (m.what, m.index));
    let want = Some(("action value", Some(2)));
    assert_eq!(found(n.into()), want);
    assert_eq!(found(somrl::traits::Error::NonFinite(n).into()), want);
    assert_eq!(
        found(somrl::qlearn::Error::Traits(somrl::traits::Error::NonFinite(n)).into()),
        want
    );
    for e in [
        somrl::som::Error::NonFinite(n).into(),
        somrl::qlearn::Error::NonFinite(n).into(),
        somrl::vsam::Error::NonFinite(n).into(),
        somrl::vsam::Error::Qlearn(somrl::qlearn::Error::NonFinite(n)).into(),
        #[cfg(feature = "svm")]
        somrl::svm::Error::NonFinite(n).into(),
    ] {
        assert_eq!(found(e), want);
    }
    // From a real call: a NaN sample given to a map.
    let som: Som<f64> = Som::new(
        Lattice::rectangular(2, 2)?,
        2,
        Gaussian::minisom(1.0, 0.5, 10)?.into(),
    )?;
    let e: somrl::Error = som.best_matching_unit(&[f64::NAN, 0.0]).unwrap_err().into();
    assert_eq!(e.non_finite().map(|m| m.what), Some("sample"));
    assert_eq!(found(somrl::Error::other("no")), None);
    Ok(())
}

fn somrl_traits_error(p: InvalidParameter) -> somrl::traits::Error {
    somrl::traits::Error::InvalidParameter(p)
}

/// A user's error that keeps the family error as its source.
#[derive(Debug)]
struct UserError(somrl::som::Error);
impl std::fmt::Display for UserError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("my encoder failed")
    }
}
impl std::error::Error for UserError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.0)
    }
}
