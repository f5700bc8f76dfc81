//! Checked parameters: the one parameter error of the somrl family and the checks that make it.
//!
//! Every crate of the family checks its parameters with these functions and wraps the two
//! error types of this module in its own error (`som_core::Error::InvalidParameter(..)`,
//! `qlearn::Error::InvalidParameter(..)`, ...), so that a parameter out of range reads the same
//! whichever crate found it, and `somrl::Error` can tell a parameter error from any other.
//!
//! Parameters go through linfa's three stages: the parameters a user gives (a builder, a plain
//! struct), [`ParamGuard::check`], and the valid parameters (a type that can no longer hold a
//! bad value), so that hot loops never re-check.
//!
//! ```
//! use somrl_traits::param::{self, InvalidParameter};
//!
//! assert_eq!(param::probability("epsilon", 0.1), Ok(0.1));
//! let err: InvalidParameter = param::probability("epsilon", 1.5).unwrap_err();
//! assert_eq!(err.name, "epsilon");
//! assert_eq!(err.to_string(), "invalid parameter `epsilon` = 1.5: expected a number in [0, 1]");
//! ```

/// A parameter that is NaN, infinite, or outside its allowed range.
///
/// The message names the parameter, the value given and what was expected, so that it can be
/// shown to a user as it is.
///
/// ```
/// use somrl_traits::param::InvalidParameter;
///
/// let err = InvalidParameter::new("gamma", 1.0, "a discount in [0, 1)");
/// assert_eq!(err.to_string(), "invalid parameter `gamma` = 1: expected a discount in [0, 1)");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("invalid parameter `{name}` = {value}: expected {expected}")]
#[non_exhaustive]
pub struct InvalidParameter {
    /// The parameter's name, as in the constructor's signature or the builder's method.
    pub name: &'static str,
    /// The value that was given (a count is given as its `f64` value).
    pub value: f64,
    /// What the parameter must be, in words.
    pub expected: &'static str,
}

impl InvalidParameter {
    /// The error for parameter `name`, given as `value`, where `expected` was expected.
    ///
    /// ```
    /// use somrl_traits::param::InvalidParameter;
    /// let err = InvalidParameter::new("sigma", -1.0, "a finite number > 0");
    /// assert_eq!(err.value, -1.0);
    /// ```
    pub const fn new(name: &'static str, value: f64, expected: &'static str) -> Self {
        Self {
            name,
            value,
            expected,
        }
    }
}

/// An input value (a sample, a reward, a weight, an action value) that is NaN or infinite.
///
/// ```
/// use somrl_traits::param::NonFinite;
///
/// let err = NonFinite::at("sample", 3, f64::NAN);
/// assert_eq!(err.to_string(), "sample holds a non-finite value (NaN) at position 3: expected finite numbers");
/// assert_eq!(NonFinite::new("reward", f64::INFINITY).to_string(), "reward is inf: expected a finite number");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{}", self.message())]
#[non_exhaustive]
pub struct NonFinite {
    /// What the value is: "sample", "reward", "weights", "feature vector".
    pub what: &'static str,
    /// Its position in the input, when the input holds many values.
    pub index: Option<usize>,
    /// The value, NaN or infinite.
    pub value: f64,
}

impl NonFinite {
    /// A single non-finite value, e.g. a reward.
    ///
    /// ```
    /// use somrl_traits::param::NonFinite;
    /// assert_eq!(NonFinite::new("reward", f64::NAN).index, None);
    /// ```
    pub const fn new(what: &'static str, value: f64) -> Self {
        Self {
            what,
            index: None,
            value,
        }
    }

    /// A non-finite value at position `index` of an input.
    ///
    /// ```
    /// use somrl_traits::param::NonFinite;
    /// assert_eq!(NonFinite::at("sample", 2, f64::NAN).index, Some(2));
    /// ```
    pub const fn at(what: &'static str, index: usize, value: f64) -> Self {
        Self {
            what,
            index: Some(index),
            value,
        }
    }

    fn message(&self) -> String {
        match self.index {
            Some(index) => format!(
                "{} holds a non-finite value ({}) at position {index}: expected finite numbers",
                self.what, self.value
            ),
            None => format!("{} is {}: expected a finite number", self.what, self.value),
        }
    }
}

/// Parameters that can be checked into their valid form (linfa's `ParamGuard`).
///
/// A builder or a plain parameter struct implements it; `check` is the only way to the
/// checked type, so a value that passed the check cannot be changed into one that would not.
///
/// ```
/// use somrl_traits::param::{self, InvalidParameter, ParamGuard};
///
/// struct Rates { alpha: f64, gamma: f64 }
/// struct ValidRates { alpha: f64, gamma: f64 }
///
/// impl ParamGuard for Rates {
///     type Checked = ValidRates;
///     type Error = InvalidParameter;
///     fn check(self) -> Result<ValidRates, InvalidParameter> {
///         Ok(ValidRates {
///             alpha: param::probability("alpha", self.alpha)?,
///             gamma: param::discount("gamma", self.gamma)?,
///         })
///     }
/// }
///
/// assert!(Rates { alpha: 0.5, gamma: 0.9 }.check().is_ok());
/// assert_eq!(Rates { alpha: 0.5, gamma: 1.0 }.check().err().unwrap().name, "gamma");
/// ```
pub trait ParamGuard {
    /// The parameters once checked.
    type Checked;
    /// What a failed check returns.
    type Error;

    /// Checks every parameter and returns the valid form.
    ///
    /// # Errors
    ///
    /// `Self::Error` naming the first parameter that is out of range.
    fn check(self) -> Result<Self::Checked, Self::Error>;
}

/// Checks that `value` is finite.
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::finite("reward_scale", -2.0), Ok(-2.0));
/// assert!(param::finite("reward_scale", f64::NAN).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is NaN or infinite.
pub fn finite(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
    check(name, value, value.is_finite(), "a finite number")
}

/// Checks that `value` is finite and strictly positive.
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::positive("sigma", 1.5), Ok(1.5));
/// assert!(param::positive("sigma", 0.0).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is NaN, infinite, zero or negative.
pub fn positive(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
    check(
        name,
        value,
        value.is_finite() && value > 0.0,
        "a finite number > 0",
    )
}

/// Checks that `value` is finite and at least zero.
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::non_negative("noise", 0.0), Ok(0.0));
/// assert!(param::non_negative("noise", -1e-9).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is NaN, infinite or negative.
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
    check(
        name,
        value,
        value.is_finite() && value >= 0.0,
        "a finite number >= 0",
    )
}

/// Checks that `value` is a probability-like number in [0, 1] (an exploration rate, a step
/// size, a learning rate).
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::probability("epsilon", 1.0), Ok(1.0));
/// assert!(param::probability("epsilon", 1.5).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is NaN or outside [0, 1].
pub fn probability(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
    check(
        name,
        value,
        (0.0..=1.0).contains(&value),
        "a number in [0, 1]",
    )
}

/// Checks that `value` is a discount in [0, 1), the range in which discounted values of bounded
/// rewards are bounded (value iteration and offline replay need it).
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::discount("gamma", 0.9), Ok(0.9));
/// assert!(param::discount("gamma", 1.0).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is NaN or outside [0, 1).
pub fn discount(name: &'static str, value: f64) -> Result<f64, InvalidParameter> {
    check(
        name,
        value,
        (0.0..1.0).contains(&value),
        "a discount in [0, 1)",
    )
}

/// Checks that a count is at least 1 (a number of units, of actions, of episodes).
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::nonzero("episodes", 3), Ok(3));
/// assert!(param::nonzero("episodes", 0).is_err());
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` is 0.
pub fn nonzero(name: &'static str, value: usize) -> Result<usize, InvalidParameter> {
    if value > 0 {
        Ok(value)
    } else {
        Err(InvalidParameter::new(name, 0.0, "at least 1"))
    }
}

/// Checks that a count is at most `max` (`expected` says the limit in words, e.g.
/// "at most 1024 rays"): the bound that keeps a call's cost within what its docs state.
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::at_most("rays", 10, 1024, "at most 1024 rays"), Ok(10));
/// assert_eq!(param::at_most("rays", 5000, 1024, "at most 1024 rays").unwrap_err().value, 5000.0);
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `value` exceeds `max`.
pub fn at_most(
    name: &'static str,
    value: usize,
    max: usize,
    expected: &'static str,
) -> Result<usize, InvalidParameter> {
    if value <= max {
        Ok(value)
    } else {
        // A count above 2^53 loses precision as f64; the message only needs its magnitude.
        Err(InvalidParameter::new(name, value as f64, expected))
    }
}

/// Checks `value` against a condition already evaluated: `ok`, or [`InvalidParameter`] with
/// `expected`. The building block of the checks above, for a range of a crate's own.
///
/// ```
/// use somrl_traits::param;
/// let v = 45.0;
/// assert_eq!(param::check("angle", v, (0.0..=90.0).contains(&v), "degrees in [0, 90]"), Ok(45.0));
/// ```
///
/// # Errors
///
/// [`InvalidParameter`] naming `name` when `ok` is false.
pub fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, InvalidParameter> {
    if ok {
        Ok(value)
    } else {
        Err(InvalidParameter::new(name, value, expected))
    }
}

/// Checks that every value of `values` is finite: the first that is not is returned as
/// [`NonFinite`] at its position.
///
/// ```
/// use somrl_traits::param;
/// assert!(param::all_finite("sample", &[1.0, 2.0]).is_ok());
/// assert_eq!(param::all_finite("sample", &[1.0, f64::NAN]).unwrap_err().index, Some(1));
/// ```
///
/// # Errors
///
/// [`NonFinite`] naming `what` and the position of the first NaN or infinite value.
pub fn all_finite(what: &'static str, values: &[f64]) -> Result<(), NonFinite> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(NonFinite::at(what, i, values[i])),
    }
}

/// Checks that a single input value (a reward, an observation) is finite.
///
/// ```
/// use somrl_traits::param;
/// assert_eq!(param::finite_value("reward", 1.0), Ok(1.0));
/// assert!(param::finite_value("reward", f64::INFINITY).is_err());
/// ```
///
/// # Errors
///
/// [`NonFinite`] naming `what` when `value` is NaN or infinite.
pub fn finite_value(what: &'static str, value: f64) -> Result<f64, NonFinite> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(NonFinite::new(what, value))
    }
}
