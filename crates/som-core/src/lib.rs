#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod batch;
mod builder;
mod codebook;
mod dataset;
mod distance;
mod error;
mod float;
mod gemm_winners;
mod init;
mod kernels;
mod lattice;
mod layers;
mod missing;
pub mod neighborhood;
mod quality;
mod quantizer;
#[cfg(feature = "serde")]
mod serde_impl;
mod som;

pub use batch::{BatchAccumulator, FixedPointScale};
pub use builder::SomBuilder;
pub use dataset::Dataset;
pub use distance::Distance;
pub use error::{Error, Result};
pub use float::Float;
pub use lattice::{Boundary, Lattice, Topology};
pub use layers::{BlockDistance, Layer, Layers, UnitDistance};
pub use missing::{MaskedDataset, MaskedSample};
pub use neighborhood::{
    AnyNeighborhood, Bubble, Cutoff, Gaussian, Linear, MexicanHat, Neighborhood, Touzet,
};
pub use quality::Adjacency;
pub use som::Som;
