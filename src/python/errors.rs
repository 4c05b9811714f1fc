//! The one place where [`crate::Error`] becomes a Python exception.
//!
//! ```text
//! Exception
//!  └── MedialmarkError                          medialmark's own errors
//!       ├── InvalidInputError (also ValueError)  bad argument or unusable value
//!       │    ├── DegenerateShapeError            a shape without a usable inside
//!       │    └── ImageReadError                  a file that is not a readable image
//!       └── InfeasibleError                      valid input, but the problem has no solution
//! ```
//!
//! - `InvalidParameter`, `InvalidInput` -> `InvalidInputError`
//! - `EmptyMask`, `FullMask`, `Degenerate`, `SelfIntersecting` -> `DegenerateShapeError`
//! - `Image`, `ColourImage` -> `ImageReadError`
//! - `Infeasible` -> `InfeasibleError`
//! - `Io` -> `OSError` (`FileNotFoundError`, ... by errno), with the path
//! - anything else (`Cancelled`, `Runner`) -> `MedialmarkError`
//!
//! `InShape` and `InFile` keep the kind of their inner error; the message names the shape or file.
//!
//! Invalid-input errors are `ValueError`s as numpy's `AxisError` is, so `except ValueError` works;
//! `create_exception!` takes a single base, so the classes with two bases (and their subclasses)
//! are built once per interpreter with `type(name, bases, dict)`.

use pyo3::exceptions::{PyException, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

use crate::Error;

pyo3::create_exception!(
    medialmark,
    MedialmarkError,
    PyException,
    "Base class of medialmark's own errors."
);
pyo3::create_exception!(
    medialmark,
    InfeasibleError,
    MedialmarkError,
    "The input is valid but the problem has no solution: no finite assignment of a cost matrix, no \
     pose candidate that can be matched, too few reference samples matched in every shape."
);

/// The exception classes with more than one base, or a base built at run time.
#[derive(Clone, Copy)]
enum Dynamic {
    InvalidInput,
    DegenerateShape,
    ImageRead,
}

static INVALID_INPUT: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static DEGENERATE_SHAPE: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static IMAGE_READ: PyOnceLock<Py<PyType>> = PyOnceLock::new();

impl Dynamic {
    const ALL: [Dynamic; 3] = [
        Dynamic::InvalidInput,
        Dynamic::DegenerateShape,
        Dynamic::ImageRead,
    ];

    fn name(self) -> &'static str {
        match self {
            Dynamic::InvalidInput => "InvalidInputError",
            Dynamic::DegenerateShape => "DegenerateShapeError",
            Dynamic::ImageRead => "ImageReadError",
        }
    }

    fn doc(self) -> &'static str {
        match self {
            Dynamic::InvalidInput => {
                "A bad argument or an unusable value (out-of-range parameter, NaN point, too few \
                 points, ...). Also a ValueError."
            }
            Dynamic::DegenerateShape => {
                "The shape has no usable inside: empty or full mask, zero area, self-intersecting \
                 outline, too thin."
            }
            Dynamic::ImageRead => "A file could not be decoded as an image.",
        }
    }

    fn cell(self) -> &'static PyOnceLock<Py<PyType>> {
        match self {
            Dynamic::InvalidInput => &INVALID_INPUT,
            Dynamic::DegenerateShape => &DEGENERATE_SHAPE,
            Dynamic::ImageRead => &IMAGE_READ,
        }
    }

    /// The class, built on first use.
    fn get<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyType>> {
        let ty = self.cell().get_or_try_init(py, || {
            let bases = match self {
                Dynamic::InvalidInput => PyTuple::new(
                    py,
                    [
                        py.get_type::<MedialmarkError>(),
                        py.get_type::<PyValueError>(),
                    ],
                )?,
                Dynamic::DegenerateShape | Dynamic::ImageRead => {
                    PyTuple::new(py, [Dynamic::InvalidInput.get(py)?])?
                }
            };
            let dict = PyDict::new(py);
            dict.set_item("__module__", "medialmark")?;
            dict.set_item("__doc__", self.doc())?;
            let ty = py
                .get_type::<PyType>()
                .call1((self.name(), bases, dict))?
                .cast_into::<PyType>()?;
            PyResult::Ok(ty.unbind())
        })?;
        Ok(ty.bind(py).clone())
    }

    fn new_err(self, message: String) -> PyErr {
        Python::attach(|py| match self.get(py) {
            Ok(ty) => PyErr::from_type(ty, message),
            // Building a class with `type()` does not fail; should it, keep the message.
            Err(_) => PyValueError::new_err(message),
        })
    }
}

/// Adds the exception classes built at run time to the module.
pub fn add_dynamic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    for class in Dynamic::ALL {
        m.add(class.name(), class.get(m.py())?)?;
    }
    Ok(())
}

/// An `InvalidInputError` (a `ValueError`) for argument checks done in the bindings.
pub fn invalid_input(message: impl Into<String>) -> PyErr {
    Dynamic::InvalidInput.new_err(message.into())
}

/// Runs `f` with the GIL released (`py.detach`). A panic in it — a bug: the core reports bad
/// input as an [`Error`], it does not panic — becomes a `MedialmarkError` that says so and asks
/// for a report, instead of PyO3's `PanicException`, which derives from `BaseException` and so
/// escapes `except Exception` (the panic message is still printed on stderr by Rust's hook).
pub fn guarded<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)))
        .map_err(|payload| {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            MedialmarkError::new_err(format!(
                "internal error (a bug in medialmark, please report it with the input): {what}"
            ))
        })
}

/// Converts a core error into the Python exception of its kind.
pub fn to_pyerr(err: Error) -> PyErr {
    let message = err.to_string();
    match err.root() {
        Error::InvalidParameter { .. } | Error::InvalidInput(_) => {
            Dynamic::InvalidInput.new_err(message)
        }
        Error::Infeasible(_) => InfeasibleError::new_err(message),
        Error::EmptyMask
        | Error::FullMask
        | Error::Degenerate(_)
        | Error::SelfIntersecting { .. } => Dynamic::DegenerateShape.new_err(message),
        Error::Image { .. } | Error::ColourImage { .. } => Dynamic::ImageRead.new_err(message),
        Error::Io { path, source } => {
            let errno = source.raw_os_error().unwrap_or(0);
            let path = path.display().to_string();
            // OSError(errno, strerror, filename) picks the subclass (FileNotFoundError, ...).
            PyOSError::new_err((errno, message, path))
        }
        _ => MedialmarkError::new_err(message),
    }
}
