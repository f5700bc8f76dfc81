//! The public types can be sent to and shared between threads: a test, so that a field added
//! later (an `Rc`, a `Cell`, a boxed trait object without `Send`) cannot take that away silently.

use qlearn_svm::{
    BinarySvm, CvChoice, Error, Generalizer, GeneralizerBuilder, GeneralizerParams, KoExperiment,
    KoResult, SensorClassifier, SvmParams, TrainingSet,
};

fn send_sync<T: Send + Sync>() {}

#[test]
fn the_public_types_are_send_and_sync() {
    send_sync::<Generalizer>();
    send_sync::<GeneralizerBuilder>();
    send_sync::<GeneralizerParams>();
    send_sync::<BinarySvm>();
    send_sync::<SensorClassifier>();
    send_sync::<SvmParams>();
    send_sync::<TrainingSet>();
    send_sync::<CvChoice>();
    send_sync::<KoExperiment>();
    send_sync::<KoResult>();
    send_sync::<Error>();
}
