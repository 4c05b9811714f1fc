//! The one place where [`crate::Error`] becomes a Python exception.
//!
//! - bad arguments and unusable values (`InvalidParameter`, `InvalidInput`) -> `ValueError`
//! - a missing or unreadable file (`Io`) -> `OSError` (`FileNotFoundError`, ... by errno), with the path
//! - a file that is not a readable image (`Image`) -> `ImageReadError`
//! - a shape without a usable inside (`EmptyMask`, `FullMask`, `Degenerate`, `SelfIntersecting`)
//!   -> `DegenerateShapeError`
//! - anything else -> `MedialmarkError`, the base of the two above.
//!
//! `InShape` keeps the kind of its inner error; its message names the shape.

use pyo3::exceptions::{PyException, PyOSError, PyValueError};
use pyo3::prelude::*;

use crate::Error;

pyo3::create_exception!(
    medialmark,
    MedialmarkError,
    PyException,
    "Base class of medialmark's own errors."
);
pyo3::create_exception!(
    medialmark,
    DegenerateShapeError,
    MedialmarkError,
    "The shape has no usable inside: empty or full mask, zero area, self-intersecting outline, too thin."
);
pyo3::create_exception!(
    medialmark,
    ImageReadError,
    MedialmarkError,
    "A file could not be decoded as an image."
);

/// Converts a core error into the Python exception of its kind.
pub fn to_pyerr(err: Error) -> PyErr {
    let message = err.to_string();
    match err.root() {
        Error::InvalidParameter { .. } | Error::InvalidInput(_) => PyValueError::new_err(message),
        Error::EmptyMask
        | Error::FullMask
        | Error::Degenerate(_)
        | Error::SelfIntersecting { .. } => DegenerateShapeError::new_err(message),
        Error::Image { .. } => ImageReadError::new_err(message),
        Error::Io { path, source } => {
            let errno = source.raw_os_error().unwrap_or(0);
            let path = path.display().to_string();
            // OSError(errno, strerror, filename) picks the subclass (FileNotFoundError, ...).
            PyOSError::new_err((errno, message, path))
        }
        _ => MedialmarkError::new_err(message),
    }
}
