//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use robot_model::{
    Arena, Body, Camera, DiffDrive, Error, GrayImage, KoConfig, KoObservation, KoWorld, NxtConfig,
    NxtObservation, NxtWorld, Preprocessor, RgbImage, TopDown, Ultrasonic, VsamConfig,
    VsamObservation, VsamWorld,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<KoWorld>();
    send_sync::<NxtWorld>();
    send_sync::<VsamWorld>();
    send_sync::<KoConfig>();
    send_sync::<NxtConfig>();
    send_sync::<VsamConfig>();
    send_sync::<KoObservation>();
    send_sync::<NxtObservation>();
    send_sync::<VsamObservation>();
    send_sync::<Arena>();
    send_sync::<Body>();
    send_sync::<Camera>();
    send_sync::<DiffDrive>();
    send_sync::<Ultrasonic>();
    send_sync::<Preprocessor>();
    send_sync::<GrayImage>();
    send_sync::<RgbImage>();
    send_sync::<TopDown>();
    send_sync::<Error>();
}
