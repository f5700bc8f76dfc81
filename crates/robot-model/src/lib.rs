#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod actions;
mod arena;
mod body;
mod builder;
mod camera;
mod drive;
mod error;
mod geometry;
mod image;
mod pose;
mod preprocess;
mod render;
pub mod sensors;
#[cfg(feature = "serde")]
mod serde_point;
pub mod worlds;

pub use actions::ActionSet;
pub use arena::Arena;
pub use body::Body;
pub use camera::{Camera, CameraBuilder, Scene};
pub use drive::{DiffDrive, DiffDriveBuilder, MotorCommand};
pub use error::{Error, Result};
pub use geometry::{MAX_COORDINATE, Point, Polygon, Segment, Vector, direction};
pub use image::GrayImage;
pub use pose::{Pose, wrap_angle};
pub use preprocess::{BlurCombine, CellDistance, Preprocessor, PreprocessorBuilder};
pub use render::{RgbImage, TopDown};
pub use sensors::{Infrared, ScalarField, Tactile, Ultrasonic, UltrasonicBuilder};
pub use worlds::{
    KoConfig, KoObservation, KoWorld, MotorEncoding, NXT_FULL_SPEED, NXT_MAX_SIDE_SONARS,
    NXT_SPECULAR_LIMIT_DEG, NxtConfig, NxtObservation, NxtWorld, VsamConfig, VsamObservation,
    VsamWorld,
};
