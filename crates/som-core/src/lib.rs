#![doc = include_str!("../README.md")]
#![cfg_attr(docsrs, feature(doc_cfg))]

mod activation;
mod batch;
mod builder;
mod codebook;
mod dataset;
mod distance;
mod distance_map;
mod error;
mod float;
mod gemm_winners;
mod groups;
mod init;
mod kernels;
mod labels;
mod lattice;
mod layers;
mod missing;
pub mod neighborhood;
mod product;
mod quality;
mod quantizer;
#[cfg(feature = "serde")]
mod serde_impl;
mod smoothing;
mod soft;
mod som;
mod summary;

pub use batch::{BatchAccumulator, FixedPointScale};
pub use builder::SomBuilder;
pub use dataset::Dataset;
pub use distance::Distance;
pub use distance_map::DistanceMapScaling;
pub use error::{Error, Result};
pub use float::Float;
pub use groups::InputGroups;
pub use labels::{LabelMap, Vote};
pub use lattice::{Boundary, Lattice, Topology};
pub use layers::{BlockDistance, Layer, Layers, UnitDistance};
pub use missing::{MaskedDataset, MaskedSample};
pub use neighborhood::{
    AnyNeighborhood, Bubble, Cutoff, Gaussian, Linear, MexicanHat, Neighborhood, Touzet,
};
pub use quality::Adjacency;
pub use soft::{Membership, SoftSom};
pub use som::Som;
