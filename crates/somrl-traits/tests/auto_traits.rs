//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use somrl_traits::{
    ActionId, AnySchedule, Constant, Error, Exponential, InvalidParameter, InverseTime,
    LinearDecay, NonFinite, Scaled, StateId, Step, Transition,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<Error>();
    send_sync::<InvalidParameter>();
    send_sync::<NonFinite>();
    send_sync::<StateId>();
    send_sync::<ActionId>();
    send_sync::<Transition>();
    send_sync::<Step<Vec<f64>>>();
    send_sync::<AnySchedule>();
    send_sync::<Constant>();
    send_sync::<Exponential>();
    send_sync::<InverseTime>();
    send_sync::<LinearDecay>();
    send_sync::<Scaled<AnySchedule>>();
}
