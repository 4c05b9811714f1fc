//! # medialmark
//!
//! Automatic landmarking of 2D shapes from the medial axis, after Xie & Heng, *Shape Modeling Using
//! Automatic Landmarking* (MICCAI 2005).
#![cfg_attr(not(test), warn(clippy::unwrap_used, clippy::expect_used))]

pub mod error;
pub mod geometry;
pub mod mask;
pub mod contour;
pub mod medial;
pub mod lfs;
pub mod sampling;
pub mod synthetic;
pub mod descriptor;
pub mod assign;

pub use error::{Error, Result};
pub use geometry::Point;
