//! # medialmark
//!
//! Automatic landmarking of 2D shapes from the medial axis, after Xie & Heng, *Shape Modeling Using
//! Automatic Landmarking* (MICCAI 2005).
//!
//! The pipeline, one module per stage, in the order the data flows:
//!
//! 1. [`mask`]: an image or pixel array to a binary mask (its largest component, holes filled);
//! 2. [`contour`]: the traced outline (or a given polygon) validated, smoothed and resampled at
//!    uniform arc length;
//! 3. [`medial`]: the medial axis from the constrained Delaunay triangulation (`spade`), pruned,
//!    with its endings and their two ending tangents;
//! 4. [`lfs`]: the local feature size of every contour point;
//! 5. [`sampling`]: γ-sampling (every point within γ·LFS of a sample);
//! 6. [`descriptor`]: shape contexts and the χ² cost;
//! 7. [`matching`]: the correspondence of two shapes in any pose (endings aligned in cyclic order,
//!    the consecutive assignment inside each segment pair, elastic refinement), built on
//!    [`assign`] (Jonker–Volgenant);
//! 8. [`groupwise`]: all pairs, the reference of least total cost, its landmarks carried to every
//!    shape.
//!
//! [`Shape`] runs stages 1–5 once and holds the results; [`synthetic`] makes test shapes;
//! [`geometry`] and [`rng`] are the small shared helpers. Every fallible function returns
//! [`Result`] with the one [`Error`] enum.
//!
//! ```
//! use medialmark::{landmark, match_shapes, synthetic, GroupwiseParams, MatchParams, Shape, ShapeParams};
//!
//! // Shapes: stages 1-5 (contour, medial axis, LFS) from outline polygons.
//! let shapes = synthetic::hand_family(4, 7)
//!     .iter()
//!     .map(|outline| Shape::from_points(outline, &ShapeParams::default()))
//!     .collect::<medialmark::Result<Vec<_>>>()?;
//! let samples = shapes[0].gamma_samples(1.0 / 3.0)?;
//!
//! // Two shapes: a's γ-samples matched to b (4 candidates per sample), in any pose.
//! let (a, _b, m) = match_shapes(&shapes[0], &shapes[1], 1.0 / 3.0, None, 4, &MatchParams::default())?;
//! assert_eq!(a.samples, samples);
//! assert_eq!(m.positions_b.len(), m.pairs.len());
//!
//! // A group: corresponding landmarks on every shape.
//! let lm = landmark(&shapes, &GroupwiseParams::default(), None)?;
//! assert_eq!(lm.points.len(), shapes.len());
//! assert!(lm.points.iter().all(|p| p.len() == lm.points[0].len()));
//! # Ok::<(), medialmark::Error>(())
//! ```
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
pub use groupwise::{landmark, GroupwiseParams, Landmarks};
pub use matching::{match_shapes, Correspondence, MatchParams, Method, Pose};
pub use shape::{Shape, ShapeParams};

// The README's Rust quick start is compiled and run as a doctest (its other code blocks are
// marked as bash, python or text, which rustdoc does not run).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
