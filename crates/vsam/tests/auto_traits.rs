//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use somrl_traits::AnySchedule;
use vsam::{
    DynaOutcome, DynaQ, Error, ExplicitModel, Outcome, PrioritizedSweeping, ReplayQLearning,
    Report, StateActionMap, Table1, Unvisited, ValueIteration,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<StateActionMap>();
    send_sync::<ExplicitModel>();
    send_sync::<Outcome>();
    send_sync::<DynaQ<AnySchedule>>();
    send_sync::<DynaOutcome>();
    send_sync::<ReplayQLearning>();
    send_sync::<PrioritizedSweeping>();
    send_sync::<ValueIteration>();
    send_sync::<Report>();
    send_sync::<Table1>();
    send_sync::<Unvisited>();
    send_sync::<Error>();
    send_sync::<vsam::DynaQPlanner>();
    send_sync::<vsam::PrioritizedSweepingPlanner>();
    send_sync::<vsam::PolicyIteration>();
    send_sync::<vsam::ModifiedPolicyIteration>();
    send_sync::<vsam::DynaSampling>();
}
