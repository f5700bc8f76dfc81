//! The planners' step sizes, checked when a planner is built.

use crate::error::Result;
use qlearn::StepSize;
use somrl_traits::{Schedule, param};

/// Checks a step size once, at build time: a visit-count exponent in (0, 1], a global schedule
/// whose bounds lie within (0, 1]. A schedule that declares no bounds is still checked at each
/// update (by [`StepSize::alpha`]).
pub(crate) fn check<S: Schedule>(step_size: &StepSize<S>) -> Result<()> {
    match step_size {
        StepSize::VisitCount { exponent } => {
            let e = *exponent;
            param::check("exponent", e, e > 0.0 && e <= 1.0, "an exponent in (0, 1]")?;
        }
        StepSize::Global(schedule) => {
            if let Some((low, high)) = schedule.bounds() {
                let expected = "a step-size schedule within (0, 1]";
                param::check("step_size", low, low > 0.0, expected)?;
                param::check("step_size", high, high <= 1.0, expected)?;
            }
        }
    }
    Ok(())
}

/// `step_size` borrowed, for the positional wrappers of the builders (no `Clone` needed).
pub(crate) fn borrowed<S>(step_size: &StepSize<S>) -> StepSize<&S> {
    match step_size {
        StepSize::Global(schedule) => StepSize::Global(schedule),
        StepSize::VisitCount { exponent } => StepSize::VisitCount {
            exponent: *exponent,
        },
    }
}
