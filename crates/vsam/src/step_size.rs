//! The planners' step sizes, checked when a planner is built.

use crate::error::{Error, Result};
use qlearn::StepSize;
use somrl_traits::Schedule;

/// Checks a step size once, at build time, with qlearn's own check ([`StepSize::check`]: a
/// visit-count exponent in (0, 1], a global schedule whose bounds lie within (0, 1]; a schedule
/// that declares no bounds is still checked at each update), its parameter error reported as
/// this crate's [`Error::InvalidParameter`].
pub(crate) fn check<S: Schedule>(step_size: &StepSize<S>) -> Result<()> {
    step_size.check().map_err(|e| match e {
        qlearn::Error::InvalidParameter(p) => Error::InvalidParameter(p),
        other => Error::Qlearn(other),
    })
}
