//! The synthetic shape families and the rasteriser, for `medialmark.synthetic`.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::python::convert::{points_from_any, points_to_array};
use crate::python::errors::{guarded, to_pyerr};
use crate::synthetic;
use crate::Error;

/// Refuses a family larger than [`synthetic::MAX_FAMILY`]: the core allocates the whole family
/// at once, and a failed allocation aborts the interpreter.
fn family_count(count: i64) -> PyResult<usize> {
    let count = crate::python::convert::count("count", count)?;
    if count > synthetic::MAX_FAMILY {
        return Err(to_pyerr(Error::param(
            "count",
            format!("must be at most {}, got {count}", synthetic::MAX_FAMILY),
        )));
    }
    Ok(count)
}

/// A seed in `0..2**64`, with an error naming it (rather than PyO3's OverflowError).
fn family_seed(seed: i128) -> PyResult<u64> {
    u64::try_from(seed).map_err(|_| {
        to_pyerr(Error::param(
            "seed",
            format!("must be an integer from 0 to 2**64 - 1, got {seed}"),
        ))
    })
}

/// `count` synthetic hands, deterministic in `seed`.
#[pyfunction]
pub fn synthetic_hands(
    py: Python<'_>,
    count: i64,
    seed: i128,
) -> PyResult<Vec<Bound<'_, PyArray2<f64>>>> {
    Ok(
        synthetic::hand_family(family_count(count)?, family_seed(seed)?)
            .iter()
            .map(|p| points_to_array(py, p))
            .collect(),
    )
}

/// `count` synthetic kidney-like shapes, deterministic in `seed`.
#[pyfunction]
pub fn synthetic_kidneys(
    py: Python<'_>,
    count: i64,
    seed: i128,
) -> PyResult<Vec<Bound<'_, PyArray2<f64>>>> {
    Ok(
        synthetic::kidney_family(family_count(count)?, family_seed(seed)?)
            .iter()
            .map(|p| points_to_array(py, p))
            .collect(),
    )
}

/// Rasterises a polygon into a (height, width) bool array (pixel centres inside).
#[pyfunction]
pub fn rasterize<'py>(
    py: Python<'py>,
    polygon: &Bound<'py, PyAny>,
    width: usize,
    height: usize,
) -> PyResult<Bound<'py, PyArray2<bool>>> {
    let pts = points_from_any(py, polygon, "polygon")?;
    let mask = guarded(py, || synthetic::rasterize(&pts, width, height))?.map_err(to_pyerr)?;
    let arr = Array2::from_shape_vec((height, width), mask.data().to_vec())
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(arr.into_pyarray(py))
}
