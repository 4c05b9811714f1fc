//! The synthetic shape families and the rasteriser, for `medialmark.synthetic`.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::python::convert::{points_from_any, points_to_array};
use crate::python::errors::{guarded, to_pyerr};
use crate::synthetic;

/// `count` synthetic hands, deterministic in `seed`.
#[pyfunction]
pub fn synthetic_hands(py: Python<'_>, count: usize, seed: u64) -> Vec<Bound<'_, PyArray2<f64>>> {
    synthetic::hand_family(count, seed)
        .iter()
        .map(|p| points_to_array(py, p))
        .collect()
}

/// `count` synthetic kidney-like shapes, deterministic in `seed`.
#[pyfunction]
pub fn synthetic_kidneys(py: Python<'_>, count: usize, seed: u64) -> Vec<Bound<'_, PyArray2<f64>>> {
    synthetic::kidney_family(count, seed)
        .iter()
        .map(|p| points_to_array(py, p))
        .collect()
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
