//! Sensors: ultrasonic, tactile (bump switches), infrared range, and scalar fields (light or
//! temperature). All distances in cm, angles in rad relative to the robot's heading.

mod field;
mod infrared;
mod tactile;
mod ultrasonic;

pub use field::ScalarField;
pub use infrared::Infrared;
pub use tactile::Tactile;
pub use ultrasonic::{Ultrasonic, UltrasonicBuilder};
