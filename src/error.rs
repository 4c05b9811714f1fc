//! The one error type of the crate.
//!
//! What a user needs to know is on [`Error`] (the stage is used through the crate root).

use std::path::PathBuf;

/// Everything that can go wrong in medialmark.
///
/// The one error type of the crate.
///
/// Messages are short, lowercase and say what is wrong and where ("mask has no foreground pixels",
/// "point 12 is not finite"). Callers that process many shapes add the shape's name or index around
/// them (see [`Error::in_shape`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is out of its documented range (for example `gamma <= 0`).
    #[error("invalid parameter `{name}`: {reason}")]
    InvalidParameter {
        /// The parameter's name, as in the `*Params` struct.
        name: &'static str,
        /// What is wrong with the value that was given.
        reason: String,
    },
    /// Input data has the wrong shape or holds unusable values (NaN, inf, too few points, ...).
    #[error("invalid input: {0}")]
    InvalidInput(String),
    /// A mask has no foreground pixels after thresholding.
    #[error("mask has no foreground pixels")]
    EmptyMask,
    /// A mask is foreground everywhere, so it has no boundary.
    #[error("mask is foreground everywhere: no background to trace a boundary against")]
    FullMask,
    /// The shape is too small, too thin or otherwise has no usable interior.
    #[error("degenerate shape: {0}")]
    Degenerate(String),
    /// A polygon crosses itself, so it has no well-defined inside.
    #[error("polygon is self-intersecting: edge {first} crosses edge {second}")]
    SelfIntersecting {
        /// Index of the first crossing edge (edge i joins point i and point i + 1).
        first: usize,
        /// Index of the second crossing edge.
        second: usize,
    },
    /// An image file could not be read or decoded.
    #[error("{path}: not a readable image: {source}")]
    Image {
        /// The file that was being read.
        path: PathBuf,
        /// The decoder's error.
        #[source]
        source: image::ImageError,
    },
    /// An image file holds colour (pixels whose channels differ) with no transparent pixel, and no
    /// threshold was given: a photograph, not a mask ([`read_mask`](crate::mask::read_mask)).
    #[error(
        "a colour image ({kind}): a mask must be grey or binary; make one first (threshold or \
         segment the image), or give a threshold to read the image as grey levels"
    )]
    ColourImage {
        /// The pixel type, for the message ("RGB", "RGBA, every pixel opaque", ...).
        kind: &'static str,
    },
    /// A file could not be opened.
    #[error("cannot open {path}: {source}")]
    Io {
        /// The file that was being opened.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The input is valid but the problem has no solution: a cost matrix with no assignment that
    /// avoids its `+inf` entries, a match with no pose candidate that can be matched, fewer than 3
    /// reference samples matched in every shape with [`Unmatched::Drop`](crate::groupwise::Unmatched).
    #[error("{0}")]
    Infeasible(String),
    /// A long run was cancelled through its progress handle (for example by Ctrl-C in Python).
    #[error("cancelled")]
    Cancelled,
    /// A [`Runner`](crate::groupwise::Runner) that computes blocks of matches elsewhere (a process
    /// pool, a cluster) failed: what failed and why.
    #[error("runner: {0}")]
    Runner(String),
    /// An error about the contents of a file that was read successfully (for example an image
    /// with no foreground): the file and what was wrong with it.
    #[error("{}: {source}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with its contents.
        #[source]
        source: Box<Error>,
    },
    /// An error while working on one shape of a batch: the shape's index and, when known, its name.
    #[error("shape {index}{}: {source}", name.as_ref().map(|n| format!(" ({n})")).unwrap_or_default())]
    InShape {
        /// Position of the shape in the batch.
        index: usize,
        /// The shape's source (usually a file name), when known.
        name: Option<String>,
        /// What went wrong.
        #[source]
        source: Box<Error>,
    },
}

impl Error {
    /// Wraps this error with the index (and optionally the name) of the shape it happened on.
    pub fn in_shape(self, index: usize, name: Option<String>) -> Error {
        Error::InShape {
            index,
            name,
            source: Box::new(self),
        }
    }

    /// The innermost error, with [`Error::InShape`] layers removed.
    pub fn root(&self) -> &Error {
        match self {
            Error::InShape { source, .. } | Error::InFile { source, .. } => source.root(),
            other => other,
        }
    }

    pub(crate) fn param(name: &'static str, reason: impl Into<String>) -> Error {
        Error::InvalidParameter {
            name,
            reason: reason.into(),
        }
    }

    /// `Ok` when the count `value` of parameter `name` is in `1..=max`, else the error naming it.
    pub(crate) fn check_count(name: &'static str, value: usize, max: usize) -> Result<()> {
        if value == 0 {
            Err(Error::param(name, "must be at least 1"))
        } else if value > max {
            Err(Error::param(
                name,
                format!("must be at most {max}, got {value}"),
            ))
        } else {
            Ok(())
        }
    }
}

/// `Result` with medialmark's [`Error`] as the default error type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
