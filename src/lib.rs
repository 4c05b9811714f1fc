//! # medialmark
//!
//! Automatic landmarking of 2D shapes from the medial axis, after Xie & Heng, *Shape Modeling Using
//! Automatic Landmarking* (MICCAI 2005).
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used))]

pub mod assign;
pub mod contour;
pub mod descriptor;
pub mod error;
pub mod geometry;
mod graph;
pub mod groupwise;
pub mod lfs;
pub mod mask;
pub mod matching;
pub mod medial;
#[cfg(feature = "python")]
mod python;
pub mod rng;
pub mod sampling;
pub mod shape;
pub mod synthetic;
#[cfg(test)]
pub(crate) mod testutil;

pub use error::{Error, Result};
pub use geometry::Point;
pub use shape::{Shape, ShapeParams};
