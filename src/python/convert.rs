//! Conversions at the numpy boundary, one home for every binding: array-likes in (the dtype
//! checked before anything is converted, then the shape, each with an error naming what was
//! received), arrays out (`into_pyarray`), and count arguments.

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::python::errors::invalid_input;
use crate::Point;

/// A non-negative count argument, with a ValueError naming it (rather than PyO3's OverflowError
/// for a negative Python int).
pub(crate) fn count(name: &str, value: i64) -> PyResult<usize> {
    usize::try_from(value).map_err(|_| {
        invalid_input(format!(
            "invalid parameter `{name}`: must be a non-negative integer, got {value}"
        ))
    })
}

/// The dtype kind (`numpy.dtype.kind`) of an array.
pub(crate) fn dtype_kind(arr: &Bound<'_, PyAny>) -> PyResult<char> {
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    Ok(kind.chars().next().unwrap_or('?'))
}

/// Refuses an object array unless every element is a real number (`numbers.Real`): numpy would
/// turn `"1"` into 1.0, `None` into NaN and drop the imaginary part of a complex.
pub(crate) fn check_object_elements(
    py: Python<'_>,
    arr: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<()> {
    let real = py.import("numbers")?.getattr("Real")?;
    for (i, item) in arr.getattr("flat")?.try_iter()?.enumerate() {
        let item = item?;
        if !item.is_instance(&real)? {
            return Err(PyTypeError::new_err(format!(
                "{what} must hold real numbers, got an object array whose element {i} is {} ({})",
                item.repr()?,
                item.get_type().name()?
            )));
        }
    }
    Ok(())
}

/// Checks that `arr` (an ndarray) holds real numbers before anything is converted: `TypeError`
/// for strings, complex numbers, dates, non-numeric objects (numpy would convert most of them
/// silently, dropping an imaginary part) and for bools (`bool_hint` says what to use instead).
fn check_real(py: Python<'_>, arr: &Bound<'_, PyAny>, what: &str, bool_hint: &str) -> PyResult<()> {
    match dtype_kind(arr)? {
        'i' | 'u' | 'f' => Ok(()),
        'O' => check_object_elements(py, arr, what),
        'b' => {
            let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
            Err(PyTypeError::new_err(format!(
                "{what} must hold real numbers, got a bool array of shape {shape:?}{bool_hint}"
            )))
        }
        _ => Err(PyTypeError::new_err(format!(
            "{what} must hold real numbers (int or float), got an array of dtype {}",
            arr.getattr("dtype")?.str()?
        ))),
    }
}

/// Any array-like as a numpy array checked to hold real numbers ([`check_real`]), and its shape.
fn real_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    what: &str,
    bool_hint: &str,
) -> PyResult<(Bound<'py, PyAny>, Vec<usize>)> {
    let arr = py.import("numpy")?.call_method1("asarray", (obj,))?;
    check_real(py, &arr, what, bool_hint)?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    Ok((arr, shape))
}

/// Any array-like to a row-major float64 matrix `(rows, cols, data)`: real numbers
/// ([`check_real`], `TypeError`), two dimensions (`ValueError` naming what was received).
pub(crate) fn matrix_from_any(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<(usize, usize, Vec<f64>)> {
    let (arr, shape) = real_array(py, obj, what, "")?;
    if shape.len() != 2 {
        return Err(invalid_input(format!(
            "{what} must be a matrix (2-D), got a {}-D array of shape {shape:?}",
            shape.len()
        )));
    }
    let arr = arr.call_method1("astype", ("float64",))?;
    let typed = arr.cast::<PyArray2<f64>>()?.readonly();
    let view = typed.as_array();
    Ok((view.nrows(), view.ncols(), view.iter().copied().collect()))
}

/// Any array-like to a float64 vector: real numbers ([`check_real`], `TypeError`), one
/// dimension (`ValueError` naming what was received).
pub(crate) fn vector_from_any(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<f64>> {
    let (arr, shape) = real_array(py, obj, what, "")?;
    if shape.len() != 1 {
        return Err(invalid_input(format!(
            "{what} must be a vector (1-D), got a {}-D array of shape {shape:?}",
            shape.len()
        )));
    }
    let arr = arr.call_method1("astype", ("float64",))?;
    let typed = arr.cast::<PyArray1<f64>>()?.readonly();
    Ok(typed.as_array().iter().copied().collect())
}

/// Any array-like to an (N, 2) float64 point list. The dtype is checked before the conversion
/// ([`check_real`]: `TypeError` for strings, complex numbers, bools, dates, non-numeric objects),
/// then the shape (`ValueError` naming what was received).
pub(crate) fn points_from_any(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<Point>> {
    let (arr, shape) = real_array(py, obj, what, "; for a mask use Shape.from_mask")?;
    if shape.len() != 2 || shape[1] != 2 {
        let hint = if shape.len() == 1 && shape[0] > 0 && shape[0] % 2 == 0 {
            "; a flat list of x, y values? use .reshape(-1, 2)"
        } else {
            ""
        };
        return Err(invalid_input(format!(
            "{what} must have shape (N, 2), got a {}-D array of shape {shape:?}{hint}",
            shape.len()
        )));
    }
    let arr = arr.call_method1("astype", ("float64",))?;
    let typed = arr.cast::<PyArray2<f64>>()?.readonly();
    Ok(typed
        .as_array()
        .rows()
        .into_iter()
        .map(|r| [r[0], r[1]])
        .collect())
}

pub(crate) fn points_to_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p[0], p[1]]).collect();
    // The shape always matches the data length, so from_shape_vec cannot fail here.
    Array2::from_shape_vec((points.len(), 2), flat)
        .unwrap_or_else(|_| Array2::zeros((0, 2)))
        .into_pyarray(py)
}

pub(crate) fn indices_to_array<'py>(py: Python<'py>, idx: &[usize]) -> Bound<'py, PyArray1<i64>> {
    idx.iter()
        .map(|&i| i as i64)
        .collect::<Vec<_>>()
        .into_pyarray(py)
}

pub(crate) fn pairs_to_array<'py>(
    py: Python<'py>,
    pairs: &[[usize; 2]],
) -> Bound<'py, PyArray2<i64>> {
    let flat: Vec<i64> = pairs
        .iter()
        .flat_map(|p| [p[0] as i64, p[1] as i64])
        .collect();
    Array2::from_shape_vec((pairs.len(), 2), flat)
        .unwrap_or_else(|_| Array2::zeros((0, 2)))
        .into_pyarray(py)
}

/// A row-major `rows × cols` matrix as an array (empty when the sizes do not match).
pub(crate) fn matrix<'py>(
    py: Python<'py>,
    data: &[f64],
    rows: usize,
    cols: usize,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((rows, cols), data.to_vec())
        .unwrap_or_else(|_| Array2::zeros((0, cols)))
        .into_pyarray(py)
}

/// Per-shape point lists of `l` points each as an (S, l, 2) array.
pub(crate) fn points_array<'py>(
    py: Python<'py>,
    points: &[Vec<Point>],
    l: usize,
) -> Bound<'py, PyArray3<f64>> {
    let flat: Vec<f64> = points.iter().flatten().flat_map(|p| [p[0], p[1]]).collect();
    Array3::from_shape_vec((points.len(), l, 2), flat)
        .unwrap_or_else(|_| Array3::zeros((0, 0, 2)))
        .into_pyarray(py)
}

/// Per-shape flags of `l` entries each as an (S, l) bool array.
pub(crate) fn bool_array<'py>(
    py: Python<'py>,
    rows: &[Vec<bool>],
    l: usize,
) -> Bound<'py, PyArray2<bool>> {
    let flat: Vec<bool> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), l), flat)
        .unwrap_or_else(|_| Array2::from_elem((0, 0), false))
        .into_pyarray(py)
}
