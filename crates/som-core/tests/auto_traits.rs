//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use som_core::{
    AnyNeighborhood, BatchAccumulator, Boundary, Bubble, Dataset, Distance, Error, FixedPointScale,
    Gaussian, Lattice, Linear, MexicanHat, Som, Topology, Touzet,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<Som<f32>>();
    send_sync::<Som<f64>>();
    send_sync::<Som<f64, Gaussian>>();
    // Not SomBuilder: it borrows the caller's `&mut dyn Rng` for the initialization, a
    // short-lived value built and used on one thread.
    send_sync::<Dataset<'static, f32>>();
    send_sync::<BatchAccumulator>();
    send_sync::<FixedPointScale>();
    send_sync::<Lattice>();
    send_sync::<Topology>();
    send_sync::<Boundary>();
    send_sync::<Distance>();
    send_sync::<AnyNeighborhood>();
    send_sync::<Gaussian>();
    send_sync::<Linear>();
    send_sync::<Bubble>();
    send_sync::<MexicanHat>();
    send_sync::<Touzet>();
    send_sync::<Error>();
}
