#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod builder;
mod classifier;
mod cv;
mod error;
mod generalizer;
pub mod ko;
mod labels;
mod params;
mod scaling;
#[cfg(feature = "serde")]
mod serde_impl;
mod svm;
mod training;

pub use builder::{GeneralizerBuilder, GeneralizerParams};
pub use classifier::SensorClassifier;
pub use cv::{CvChoice, Selection};
pub use error::{Error, Result};
pub use generalizer::Generalizer;
pub use ko::{KoExperiment, KoProtocol, KoResult, run_ko, run_ko_checkpoints};
pub use labels::LabelRule;
pub use params::{Kernel, SvmParams};
pub use scaling::Scaling;
pub use svm::BinarySvm;
pub use training::TrainingSet;
