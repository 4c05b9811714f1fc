//! `medialmark.Shape` and `medialmark.MedialAxis`.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::python::convert::{
    check_object_elements, count, dtype_kind, indices_to_array, pairs_to_array, points_from_any,
    points_to_array,
};
use crate::python::errors::{guarded, invalid_input, to_pyerr};
use crate::MedialAxis;
use crate::{MaskParams, Pixels};
use crate::{Shape, ShapeParams};

pub(crate) fn shape_params(
    samples: usize,
    smoothing: Option<f64>,
    prune: Option<f64>,
    mask: MaskParams,
) -> ShapeParams {
    let mut params = ShapeParams::default()
        .with_samples(samples)
        .with_smoothing(smoothing)
        .with_mask(mask);
    if let Some(p) = prune {
        params.medial = params.medial.clone().with_prune(p);
    }
    params
}

/// Reads the pixels of a 2-D numpy array of a supported dtype and builds the shape.
fn shape_from_array(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    params: &ShapeParams,
) -> PyResult<Shape> {
    let np = py.import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let arr = arr
        .cast::<PyUntypedArray>()
        .map_err(|_| invalid_input("mask must be a 2-D array, an image path or an os.PathLike"))?;
    if arr.ndim() == 0 {
        // Not an array at all (None, a number, bytes): say what was given.
        let hint = if obj.is_instance_of::<pyo3::types::PyBytes>() {
            "; a path given as bytes? pass a str or a pathlib.Path"
        } else {
            ""
        };
        return Err(invalid_input(format!(
            "mask must be a 2-D array, got {} {} (an array of shape []); give a 2-D array, an \
             image path or an os.PathLike{hint}",
            obj.get_type().name()?,
            obj.repr()?
        )));
    }
    if arr.ndim() != 2 {
        return Err(invalid_input(format!(
            "mask must be a 2-D array, got an array of shape {:?}",
            arr.shape()
        )));
    }
    let (h, w) = (arr.shape()[0], arr.shape()[1]);
    let dtype = arr.dtype();
    macro_rules! run {
        ($t:ty, $variant:ident) => {
            if dtype.is_equiv_to(&numpy::dtype::<$t>(py)) {
                let typed = arr.cast::<PyArray2<$t>>()?.readonly();
                // A C-contiguous array is used in place; anything else (a Fortran-ordered or
                // strided array) is copied once in row-major order. `as_slice` alone is not
                // enough: it also succeeds for a Fortran-contiguous array, whose buffer is in
                // column-major order.
                let copied: Vec<$t>;
                let data: &[$t] = match typed.as_slice() {
                    Ok(slice) if typed.is_c_contiguous() => slice,
                    _ => {
                        copied = typed.as_array().iter().copied().collect();
                        &copied
                    }
                };
                return guarded(py, || {
                    Shape::from_pixels(Pixels::$variant(data), w, h, params)
                })?
                .map_err(to_pyerr);
            }
        };
    }
    run!(bool, Bool);
    run!(u8, U8);
    run!(u16, U16);
    run!(u32, U32);
    run!(i32, I32);
    run!(i64, I64);
    run!(u64, U64);
    run!(f32, F32);
    run!(f64, F64);
    match dtype.kind() as char {
        // A uint64 of the other byte order: to the native one (int64 would wrap values >= 2^63,
        // turning them negative).
        'u' if dtype.itemsize() == 8 => {
            let wide = arr.call_method1("astype", ("uint64",))?;
            shape_from_array(py, &wide, params)
        }
        // Other integer widths: widen to int64, which holds every value exactly.
        'i' | 'u' => {
            let wide = arr.call_method1("astype", ("int64",))?;
            shape_from_array(py, &wide, params)
        }
        // float16 (exact in float64) and longdouble.
        'f' => {
            let wide = arr.call_method1("astype", ("float64",))?;
            shape_from_array(py, &wide, params)
        }
        // Python bools and numbers in an object array: let numpy infer their own dtype again.
        'O' => {
            check_object_elements(py, arr, "mask")?;
            let inferred = np.call_method1("asarray", (arr.call_method0("tolist")?,))?;
            if dtype_kind(&inferred)? == 'O' {
                return Err(PyTypeError::new_err(
                    "mask: an object array of numbers that numpy cannot store as bool, int64 \
                     or float64 (integers beyond int64?)",
                ));
            }
            shape_from_array(py, &inferred, params)
        }
        // Strings, complex numbers, dates, structured records: numpy would convert some of them
        // silently (a complex loses its imaginary part).
        _ => Err(PyTypeError::new_err(format!(
            "mask must hold bool, integer or float values, got an array of dtype {}",
            dtype.str()?
        ))),
    }
}

fn warn_dropped(py: Python<'_>, shape: &Shape, source: &str) -> PyResult<()> {
    let dropped = shape.dropped_components();
    if dropped.is_empty() {
        return Ok(());
    }
    let shown: Vec<String> = dropped.iter().take(5).map(|c| c.to_string()).collect();
    let more = if dropped.len() > 5 { ", ..." } else { "" };
    let msg = format!(
        "{source}: kept the largest foreground component and dropped {} smaller one{} of {}{more} pixels",
        dropped.len(),
        if dropped.len() == 1 { "" } else { "s" },
        shown.join(", ")
    );
    let cmsg = std::ffi::CString::new(msg).map_err(|e| PyValueError::new_err(e.to_string()))?;
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &cmsg, 2)
}

/// A closed 2-D shape with its dense contour, pruned medial axis and local feature size.
#[pyclass(name = "Shape", module = "medialmark", frozen)]
pub struct PyShape {
    pub(crate) inner: Arc<Shape>,
    pub(crate) source: Option<String>,
}

impl PyShape {
    /// Another handle on the same shape.
    pub(crate) fn share(&self) -> PyShape {
        PyShape {
            inner: Arc::clone(&self.inner),
            source: self.source.clone(),
        }
    }
}

#[pymethods]
impl PyShape {
    /// Builds a shape from a closed (N, 2) outline, x = column, y = row.
    #[staticmethod]
    #[pyo3(signature = (points, *, samples = 1024, smoothing = None, prune = None))]
    fn from_points(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        samples: i64,
        smoothing: Option<f64>,
        prune: Option<f64>,
    ) -> PyResult<PyShape> {
        let pts = points_from_any(py, points, "points")?;
        let params = shape_params(
            count("samples", samples)?,
            smoothing,
            prune,
            MaskParams::default(),
        );
        let shape = guarded(py, || Shape::from_points(&pts, &params))?.map_err(to_pyerr)?;
        Ok(PyShape {
            inner: Arc::new(shape),
            source: None,
        })
    }

    /// Builds a shape from a binary or grey-scale mask (2-D array) or an image file path.
    #[staticmethod]
    #[pyo3(signature = (mask, *, threshold = None, label = None, invert = false, samples = 1024, smoothing = None, prune = None))]
    #[allow(clippy::too_many_arguments)]
    fn from_mask(
        py: Python<'_>,
        mask: &Bound<'_, PyAny>,
        threshold: Option<f64>,
        label: Option<i128>,
        invert: bool,
        samples: i64,
        smoothing: Option<f64>,
        prune: Option<f64>,
    ) -> PyResult<PyShape> {
        let samples = count("samples", samples)?;
        let mut mp = MaskParams::default().with_invert(invert);
        if let Some(t) = threshold {
            mp = mp.with_threshold(t);
        }
        if let Some(l) = label {
            let l = i64::try_from(l).map_err(|_| {
                invalid_input(format!(
                    "invalid parameter `label`: must be a 64-bit signed integer (-2**63 to \
                     2**63 - 1), got {l}; for a larger uint64 label pass the mask `image == label`"
                ))
            })?;
            mp = mp.with_label(l);
        }
        let params = shape_params(samples, smoothing, prune, mp);
        let is_path =
            mask.is_instance_of::<PyString>() || mask.hasattr("__fspath__").unwrap_or(false);
        let (shape, source) = if is_path {
            let path: PathBuf = mask.extract()?;
            let shape = guarded(py, || Shape::open(&path, &params))?.map_err(to_pyerr)?;
            (shape, Some(path.display().to_string()))
        } else {
            (shape_from_array(py, mask, &params)?, None)
        };
        warn_dropped(py, &shape, source.as_deref().unwrap_or("mask"))?;
        Ok(PyShape {
            inner: Arc::new(shape),
            source,
        })
    }

    /// The dense contour, (N, 2) float64, positive shoelace area, canonical start.
    #[getter]
    fn contour<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to_array(py, self.inner.contour())
    }

    /// Local feature size at each contour point, (N,) float64.
    #[getter]
    fn lfs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.lfs().to_vec().into_pyarray(py)
    }

    /// The pruned interior medial axis.
    #[getter]
    fn medial_axis(&self) -> PyMedialAxis {
        PyMedialAxis {
            shape: Arc::clone(&self.inner),
            exterior: false,
        }
    }

    /// The pruned exterior medial axis (inside the convex hull, outside the shape).
    #[getter]
    fn exterior_axis(&self) -> PyMedialAxis {
        PyMedialAxis {
            shape: Arc::clone(&self.inner),
            exterior: true,
        }
    }

    /// Length of the contour.
    #[getter]
    fn perimeter(&self) -> f64 {
        self.inner.perimeter()
    }

    /// Area enclosed by the contour.
    #[getter]
    fn area(&self) -> f64 {
        self.inner.area()
    }

    /// The file the shape was read from, or None.
    #[getter]
    fn source(&self) -> Option<String> {
        self.source.clone()
    }

    /// Pixel counts of the dropped smaller mask components, largest first.
    #[getter]
    fn dropped_components(&self) -> Vec<usize> {
        self.inner.dropped_components().to_vec()
    }

    /// γ-samples: indices into `contour`, increasing along the curve.
    #[pyo3(signature = (gamma = 1.0 / 3.0))]
    fn gamma_samples<'py>(
        &self,
        py: Python<'py>,
        gamma: f64,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let s = guarded(py, || self.inner.gamma_samples(gamma))?.map_err(to_pyerr)?;
        Ok(indices_to_array(py, &s))
    }

    /// `n` samples evenly spaced in arc length.
    fn even_samples<'py>(&self, py: Python<'py>, n: i64) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let s = self.inner.even_samples(count("n", n)?).map_err(to_pyerr)?;
        Ok(indices_to_array(py, &s))
    }

    /// `n` samples at curvature maxima.
    fn curvature_samples<'py>(
        &self,
        py: Python<'py>,
        n: usize,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let s = self.inner.curvature_samples(n).map_err(to_pyerr)?;
        Ok(indices_to_array(py, &s))
    }

    fn __len__(&self) -> usize {
        self.inner.contour().len()
    }

    /// Pickle support: the dense contour, the pruning and the source; unpickling recomputes the
    /// medial axis and LFS from them (about a millisecond), which gives back this shape exactly.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        let rebuild = py
            .import("medialmark._core")?
            .getattr("_shape_from_state")?;
        let s = &self.inner;
        let m = s.medial_params();
        let args = (
            points_to_array(py, s.contour()),
            s.perimeter(),
            s.area(),
            m.prune,
            m.protrusion,
            s.dropped_components().to_vec(),
            s.holes_filled(),
            self.source.clone(),
        )
            .into_pyobject(py)?;
        Ok((rebuild, args))
    }

    fn __repr__(&self) -> String {
        let ax = self.inner.medial_axis();
        format!(
            "Shape(points={}, area={:.1}, perimeter={:.1}, endings={}{})",
            self.inner.contour().len(),
            self.inner.area(),
            self.inner.perimeter(),
            ax.endings.len(),
            self.source
                .as_ref()
                .map(|s| format!(", source={s:?}"))
                .unwrap_or_default()
        )
    }
}

/// One side of a shape's pruned medial axis.
#[pyclass(name = "MedialAxis", module = "medialmark", frozen)]
pub struct PyMedialAxis {
    shape: Arc<Shape>,
    exterior: bool,
}

impl PyMedialAxis {
    fn axis(&self) -> &MedialAxis {
        if self.exterior {
            self.shape.exterior_axis()
        } else {
            self.shape.medial_axis()
        }
    }
}

#[pymethods]
impl PyMedialAxis {
    /// Voronoi vertices (circumcentres), (V, 2).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        points_to_array(py, &self.axis().vertices)
    }
    /// Medial radius (circumradius) of each vertex, (V,).
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.axis().radii.clone().into_pyarray(py)
    }
    /// Medial edges as vertex index pairs, (E, 2) int64.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.axis().edges)
    }
    /// The two generating contour indices of each edge, (E, 2) int64.
    #[getter]
    fn generators<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.axis().generators)
    }
    /// Endings (degree-1 vertices), (K,) int64 into `vertices`.
    #[getter]
    fn endings<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices_to_array(py, &self.axis().endings)
    }
    /// Junctions (degree >= 3 vertices), (J,) int64 into `vertices`.
    #[getter]
    fn junctions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        indices_to_array(py, &self.axis().junctions)
    }
    /// Branches: vertex paths between endings and junctions.
    #[getter]
    fn branches(&self) -> Vec<Vec<usize>> {
        self.axis().branches.clone()
    }
    /// The two boundary contact points of each ending's maximal disc, (K, 2, 2).
    #[getter]
    fn tangents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let c = self.shape.contour();
        let ax = self.axis();
        let flat: Vec<f64> = ax
            .tangents
            .iter()
            .flat_map(|t| {
                let (p, q) = (c[t[0]], c[t[1]]);
                [p[0], p[1], q[0], q[1]]
            })
            .collect();
        numpy::ndarray::Array3::from_shape_vec((ax.tangents.len(), 2, 2), flat)
            .unwrap_or_else(|_| numpy::ndarray::Array3::zeros((0, 2, 2)))
            .into_pyarray(py)
    }
    /// Contour indices of the tangent points, (K, 2) int64.
    #[getter]
    fn tangent_indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        pairs_to_array(py, &self.axis().tangents)
    }

    /// Pickle support: the axis is rebuilt as the same side of its (pickled) shape.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (PyShape, &'static str))> {
        let getattr = py.import("builtins")?.getattr("getattr")?;
        let side = if self.exterior {
            "exterior_axis"
        } else {
            "medial_axis"
        };
        let shape = PyShape {
            inner: Arc::clone(&self.shape),
            source: None,
        };
        Ok((getattr, (shape, side)))
    }

    fn __repr__(&self) -> String {
        let ax = self.axis();
        format!(
            "MedialAxis({}, vertices={}, edges={}, endings={}, junctions={})",
            if self.exterior {
                "exterior"
            } else {
                "interior"
            },
            ax.vertices.len(),
            ax.edges.len(),
            ax.endings.len(),
            ax.junctions.len()
        )
    }
}

/// Rebuilds a pickled `Shape` (see `Shape.__reduce__`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
pub fn _shape_from_state(
    py: Python<'_>,
    contour: &Bound<'_, PyAny>,
    perimeter: f64,
    area: f64,
    prune: f64,
    protrusion: f64,
    dropped: Vec<usize>,
    holes_filled: usize,
    source: Option<String>,
) -> PyResult<PyShape> {
    let pts = points_from_any(py, contour, "contour")?;
    let medial = crate::MedialParams { prune, protrusion };
    let shape = guarded(py, || {
        Shape::from_contour(pts, perimeter, area, &medial, dropped, holes_filled)
    })?
    .map_err(to_pyerr)?;
    Ok(PyShape {
        inner: Arc::new(shape),
        source,
    })
}
