#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod colour;
mod components;
mod error;
mod font;
mod hits;
mod layout;
mod picture;
mod u_matrix;
mod values;

pub use colour::ColourMap;
pub use error::{Error, Result};
pub use layout::{Layout, MAX_PIXELS, MAX_SIDE};
pub use picture::{Picture, PictureBuilder};
pub use u_matrix::{NeighborDistance, UMatrix};
pub use values::UnitValues;
